#include "grasp_text.hpp"

#include <cmath>
#include <cstdio>

namespace primgrasp::cli {

std::string epsilon_text(double epsilon) {
  if (epsilon == 0.0) return "0";
  if (epsilon > 0.0 && epsilon < 1e-4) return "< 1e-4";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", epsilon);
  return text;
}

std::string volume_text(double volume) {
  if (volume == 0.0) return "0";
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", volume);
  return text;
}

double roll_degrees(const Eigen::Isometry3d& palm_pose, const std::optional<Table>& table) {
  const Eigen::Vector3d approach = palm_pose.linear().col(2).normalized();
  const Eigen::Vector3d up = table ? table->normal.normalized() : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d reference = up - up.dot(approach) * approach;
  // Within ~6 deg of vertical the projected "up" is too short to be a stable reference.
  if (reference.norm() < 0.1) {
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    reference = x - x.dot(approach) * approach;
  }
  reference.normalize();
  const Eigen::Vector3d palm_x = palm_pose.linear().col(0);
  const double degrees =
      std::atan2(reference.cross(palm_x).dot(approach), reference.dot(palm_x)) * 180.0 / M_PI;
  return degrees <= -180.0 ? 180.0 : degrees;
}

std::string roll_text(const Eigen::Isometry3d& palm_pose, const std::optional<Table>& table) {
  const double degrees = roll_degrees(palm_pose, table);
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", std::abs(degrees) < 0.05 ? 0.0 : degrees);
  return text;
}

}  // namespace primgrasp::cli
