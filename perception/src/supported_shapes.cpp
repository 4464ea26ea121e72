#include "supported_shapes.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace primgrasp::perception {

namespace {

// The points' extents along the principal directions of their projection on the plane across
// `axis` (a zero axis: in 3-D); the axis itself has extent 0.
Eigen::Vector3d principal_extents(const std::vector<Eigen::Vector3d>& points,
                                  const Eigen::Vector3d& axis) {
  if (points.empty()) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d a = axis.norm() > 0.0 ? axis.normalized() : Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d q = (p - mean) - (p - mean).dot(a) * a;
    covariance += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d extents;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d direction = solver.eigenvectors().col(k);
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const auto& p : points) {
      const double t = direction.dot(p);
      low = std::min(low, t);
      high = std::max(high, t);
    }
    extents(k) = high - low;
  }
  return extents;
}

}  // namespace

bool is_phantom(const Primitive& primitive, const std::vector<Eigen::Vector3d>& object_points,
                double margin) {
  constexpr double kSeenFraction = 1.05;
  const Eigen::Vector3d none = Eigen::Vector3d::Zero();
  const double diagonal = principal_extents(object_points, none).norm() + margin;
  const auto across = [&](const Eigen::Vector3d& axis) {
    return kSeenFraction * principal_extents(object_points, axis).maxCoeff() + margin;
  };
  if (const auto* s = std::get_if<Sphere>(&primitive)) return 2.0 * s->radius > diagonal;
  if (const auto* c = std::get_if<Cylinder>(&primitive)) {
    return 2.0 * c->radius > across(c->axis) || c->height > diagonal;
  }
  if (const auto* c = std::get_if<Cone>(&primitive)) {
    const double far_radius = (c->offset + c->height) * std::tan(c->half_angle);
    return 2.0 * far_radius > across(c->axis) || c->height > diagonal;
  }
  if (const auto* p = std::get_if<PlanePatch>(&primitive)) {
    return std::max(p->width, p->height) > diagonal;
  }
  return false;
}

std::optional<Box> box_of_face(const PlanePatch& face,
                               const std::vector<Eigen::Vector3d>& object_points,
                               const Table& table, double standing_angle, double max_table_gap) {
  if (object_points.empty()) return std::nullopt;
  const Eigen::Vector3d up = table.normal.normalized();
  const double c = std::abs(face.normal.normalized().dot(up));
  const bool top = c > std::cos(standing_angle);
  if (!top && c > std::sin(standing_angle)) return std::nullopt;
  Eigen::Matrix3d axes;  // columns: across, along (horizontal), up
  if (top) {
    axes.col(0) = (face.x_axis - face.x_axis.dot(up) * up).normalized();
  } else {
    axes.col(0) = (face.normal - face.normal.dot(up) * up).normalized();
  }
  axes.col(2) = up;
  axes.col(1) = up.cross(axes.col(0));
  Eigen::Vector3d low, high;
  std::vector<double> along(object_points.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < along.size(); ++i) along[i] = axes.col(k).dot(object_points[i]);
    std::sort(along.begin(), along.end());
    const double n = static_cast<double>(along.size() - 1);
    low(k) = along[static_cast<std::size_t>(0.005 * n)];
    high(k) = along[static_cast<std::size_t>(0.995 * n)];
  }
  // The seen face bounds the box on its side; the table (where the object reaches it) below.
  const double face_position = axes.col(top ? 2 : 0).dot(face.center);
  (top ? high(2) : high(0)) = face_position;
  const double table_position = -table.offset;  // up . x on the table
  if (top || low(2) - table_position < max_table_gap) low(2) = table_position;
  if ((high - low).minCoeff() <= 0.0) return std::nullopt;
  Box box;
  box.center = axes * (0.5 * (low + high));
  box.size = high - low;
  box.orientation = Eigen::Quaterniond(axes).normalized();
  return box;
}

}  // namespace primgrasp::perception
