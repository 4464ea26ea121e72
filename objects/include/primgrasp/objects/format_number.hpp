#pragma once
/// Numbers in messages (InputError, the CLI's lines on stderr): the one way every module prints
/// them, the shortest text that reads back to the same double (0.1 as "0.1", 1/3 as
/// "0.3333333333333333").
#include <Eigen/Core>
#include <charconv>
#include <string>

namespace primgrasp {

inline std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// A vector as [x, y, z] with format_number().
inline std::string format_vector(const Eigen::Vector3d& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

}  // namespace primgrasp
