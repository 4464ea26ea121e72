#pragma once
// Numbers in error messages and the CLI: the shortest text that reads back to the same double.
#include <Eigen/Core>
#include <charconv>
#include <string>

namespace primgrasp::detail {

inline std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

inline std::string format_vector(const Eigen::Vector3d& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

}  // namespace primgrasp::detail
