#include "shape_sizes.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace primgrasp::perception {

namespace {

struct Extent {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double t) {
    min = std::min(min, t);
    max = std::max(max, t);
  }
};

// Height above the table of a point; +inf without a table.
double table_height(const std::optional<Table>& table, const Eigen::Vector3d& p) {
  if (!table) return std::numeric_limits<double>::infinity();
  return table->normal.dot(p) + table->offset;
}

// The axis parameter t where point + t axis meets the table, if the axis stands on it.
std::optional<double> table_crossing(const std::optional<Table>& table,
                                     const Eigen::Vector3d& point, const Eigen::Vector3d& axis,
                                     const SizeOptions& options) {
  if (!table) return std::nullopt;
  const double along = table->normal.dot(axis);
  if (std::abs(along) < std::cos(options.standing_angle)) return std::nullopt;
  return -(table->normal.dot(point) + table->offset) / along;
}

PlanePatch plane_patch(const PlaneModel& plane, const std::vector<Eigen::Vector3d>& inliers,
                       const SizeOptions& options) {
  PlanePatch patch;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : inliers) mean += p;
  mean /= static_cast<double>(std::max<std::size_t>(1, inliers.size()));
  patch.normal = plane.normal;
  if (patch.normal.dot(options.viewpoint - mean) < 0.0) patch.normal = -patch.normal;
  // x_axis: the main direction of the inliers in the plane (so width >= height).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : inliers) {
    const Eigen::Vector3d q = (p - mean) - (p - mean).dot(patch.normal) * patch.normal;
    covariance += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d x_axis = solver.eigenvectors().col(2);
  x_axis = (x_axis - x_axis.dot(patch.normal) * patch.normal);
  if (x_axis.norm() < 1e-9) x_axis = patch.normal.unitOrthogonal();
  patch.x_axis = x_axis.normalized();
  const Eigen::Vector3d y_axis = patch.normal.cross(patch.x_axis);
  Extent ex, ey;
  for (const auto& p : inliers) {
    ex.add((p - mean).dot(patch.x_axis));
    ey.add((p - mean).dot(y_axis));
  }
  // thesis eq. 4.21-4.37 reduce to: the centre is the midpoint of min and max.
  const Eigen::Vector3d on_plane = mean - signed_distance(plane, mean) * plane.normal;
  patch.center =
      on_plane + 0.5 * (ex.min + ex.max) * patch.x_axis + 0.5 * (ey.min + ey.max) * y_axis;
  patch.width = std::max(ex.max - ex.min, 1e-4);
  patch.height = std::max(ey.max - ey.min, 1e-4);
  return patch;
}

Cylinder cylinder(const CylinderModel& model, const std::vector<Eigen::Vector3d>& inliers,
                  const SizeOptions& options) {
  Cylinder out;
  out.radius = model.radius;
  Eigen::Vector3d axis = model.axis;
  if (options.table) {
    if (axis.dot(options.table->normal) < 0.0) axis = -axis;  // away from the table
  } else if (axis.dot(options.viewpoint - model.point) < 0.0) {
    axis = -axis;
  }
  out.axis = axis;
  Extent extent;  // thesis eq. 4.20
  for (const auto& p : inliers) extent.add((p - model.point).dot(axis));
  if (auto t = table_crossing(options.table, model.point, axis, options)) {
    const double gap = table_height(options.table, model.point + extent.min * axis);
    if (gap > 0.0 && gap < options.max_table_gap && *t < extent.min) extent.min = *t;
  }
  out.center = model.point + 0.5 * (extent.min + extent.max) * axis;
  out.height = std::max(extent.max - extent.min, 1e-4);
  return out;
}

Cone cone(const ConeModel& model, const std::vector<Eigen::Vector3d>& inliers,
          const SizeOptions& options) {
  Cone out;
  out.apex = model.apex;
  out.axis = model.axis;
  out.half_angle = model.half_angle;
  Extent extent;  // thesis eq. 4.18-4.19, along the axis from the apex
  for (const auto& p : inliers) extent.add((p - model.apex).dot(model.axis));
  extent.min = std::max(0.0, extent.min);
  // A cone standing on its base (axis pointing down to the table) reaches the table.
  if (options.table && model.axis.dot(options.table->normal) < 0.0) {
    if (auto t = table_crossing(options.table, model.apex, model.axis, options)) {
      const double gap = table_height(options.table, model.apex + extent.max * model.axis);
      if (gap > 0.0 && gap<options.max_table_gap&& * t> extent.max) extent.max = *t;
    }
  }
  out.offset = extent.min;
  out.height = std::max(extent.max - extent.min, 1e-4);
  return out;
}

}  // namespace

Primitive bounded_primitive(const ShapeModel& shape, const std::vector<Eigen::Vector3d>& inliers,
                            const SizeOptions& options) {
  if (const auto* plane = std::get_if<PlaneModel>(&shape)) {
    return plane_patch(*plane, inliers, options);
  }
  if (const auto* sphere = std::get_if<SphereModel>(&shape)) {
    return Sphere{sphere->center, sphere->radius};
  }
  if (const auto* model = std::get_if<CylinderModel>(&shape)) {
    return cylinder(*model, inliers, options);
  }
  return cone(std::get<ConeModel>(shape), inliers, options);
}

}  // namespace primgrasp::perception
