#include <cmath>
#include <limits>
#include <primgrasp/perception/box_from_planes.hpp>

namespace primgrasp::perception {

std::optional<Box> box_from_planes(const std::vector<PlanePatch>& faces,
                                   const std::vector<Eigen::Vector3d>& points,
                                   double angle_tolerance, const std::optional<Table>& table,
                                   double max_table_gap) {
  if (faces.size() < 2 || points.empty()) return std::nullopt;
  const double sin_tolerance = std::sin(angle_tolerance);
  // The first face (the caller passes the largest first) and the first face perpendicular to it.
  const Eigen::Vector3d e0 = faces[0].normal.normalized();
  std::optional<Eigen::Vector3d> e1;
  for (std::size_t i = 1; i < faces.size() && !e1; ++i) {
    if (std::abs(faces[i].normal.dot(e0)) < sin_tolerance) {
      e1 = (faces[i].normal - faces[i].normal.dot(e0) * e0).normalized();
    }
  }
  if (!e1) return std::nullopt;
  Eigen::Matrix3d axes;
  axes.col(0) = e0;
  axes.col(1) = *e1;
  axes.col(2) = e0.cross(*e1);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (const auto& p : points) {
    const Eigen::Vector3d q = axes.transpose() * p;
    low = low.cwiseMin(q);
    high = high.cwiseMax(q);
  }
  if (table) {
    // The axis closest to the table normal: a box standing on the table reaches down to it.
    Eigen::Index k = 0;
    (axes.transpose() * table->normal).cwiseAbs().maxCoeff(&k);
    const double along = axes.col(k).dot(table->normal);
    if (std::abs(along) > std::cos(angle_tolerance)) {
      // Box coordinate q_k where the table is, at the box's centre line.
      const Eigen::Vector3d center = axes * (0.5 * (low + high));
      const double center_height = table->normal.dot(center) + table->offset;
      const double q_table = 0.5 * (low(k) + high(k)) - center_height / along;
      const double lower = along > 0.0 ? low(k) : high(k);
      const double gap = (lower - q_table) * (along > 0.0 ? 1.0 : -1.0) * std::abs(along);
      if (gap > 0.0 && gap < max_table_gap) {
        if (along > 0.0)
          low(k) = q_table;
        else
          high(k) = q_table;
      }
    }
  }
  Box box;
  box.center = axes * (0.5 * (low + high));
  box.size = (high - low).cwiseMax(Eigen::Vector3d::Constant(1e-4));
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  box.orientation = Eigen::Quaterniond(axes).normalized();
  return box;
}

}  // namespace primgrasp::perception
