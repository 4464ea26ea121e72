#pragma once
// Number formatting for InputError messages (private to the camera module).
#include <Eigen/Core>
#include <sstream>
#include <string>

namespace primgrasp::camera_detail {

inline std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

inline std::string vector3(const Eigen::Vector3d& v) {
  return "[" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + "]";
}

}  // namespace primgrasp::camera_detail
