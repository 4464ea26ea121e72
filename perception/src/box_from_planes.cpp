#include "box_from_planes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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
  // Extent along each axis: robust percentiles of the points (noise would widen min/max),
  // then, on a side where a face was fitted, that face's plane itself.
  Eigen::Vector3d low, high;
  std::vector<double> along(points.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < points.size(); ++i) along[i] = axes.col(k).dot(points[i]);
    std::sort(along.begin(), along.end());
    const std::size_t n = along.size();
    low(k) = along[static_cast<std::size_t>(0.005 * static_cast<double>(n - 1))];
    high(k) = along[static_cast<std::size_t>(0.995 * static_cast<double>(n - 1))];
    for (const auto& face : faces) {
      const double c = face.normal.dot(axes.col(k));
      if (std::abs(c) < std::cos(angle_tolerance)) continue;
      const double q = axes.col(k).dot(face.center);
      if (c > 0.0)
        high(k) = q;
      else
        low(k) = q;
    }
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
