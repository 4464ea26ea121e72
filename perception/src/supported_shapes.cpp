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

// The points' extents along each column of `axes`: robust 0.5-99.5 % percentiles (noise would
// widen min/max).
void robust_extents(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes,
                    Eigen::Vector3d& low, Eigen::Vector3d& high) {
  std::vector<double> along(points.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < along.size(); ++i) along[i] = axes.col(k).dot(points[i]);
    std::sort(along.begin(), along.end());
    const double n = static_cast<double>(along.size() - 1);
    low(k) = along[static_cast<std::size_t>(0.005 * n)];
    high(k) = along[static_cast<std::size_t>(0.995 * n)];
  }
}

// The box spanning [low, high] along the columns of the rotation `axes`; nullopt when empty.
std::optional<Box> box_spanning(const Eigen::Matrix3d& axes, const Eigen::Vector3d& low,
                                const Eigen::Vector3d& high) {
  if ((high - low).minCoeff() <= 0.0) return std::nullopt;
  Box box;
  box.center = axes * (0.5 * (low + high));
  box.size = high - low;
  box.orientation = Eigen::Quaterniond(axes).normalized();
  return box;
}

// The box behind a face seen at a slant (a box leaning on another): the face's own frame, the
// face its front, the points' extents elsewhere. nullopt when it is empty.
std::optional<Box> box_behind_face(const PlanePatch& face,
                                   const std::vector<Eigen::Vector3d>& points) {
  Eigen::Matrix3d axes;
  axes.col(0) = face.x_axis.normalized();
  axes.col(2) = face.normal.normalized();
  axes.col(1) = axes.col(2).cross(axes.col(0));
  Eigen::Vector3d low, high;
  robust_extents(points, axes, low, high);
  high(2) = axes.col(2).dot(face.center);
  return box_spanning(axes, low, high);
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
  if (!top && c > std::sin(standing_angle)) return box_behind_face(face, object_points);
  const Eigen::Vector3d across = top ? face.x_axis : face.normal;
  // The seen face bounds the box on its side (its top, or its front).
  const Eigen::Vector3d toward = top ? up : (across - across.dot(up) * up).normalized();
  return standing_box(object_points, table, across, toward.dot(face.center), top, max_table_gap);
}

std::optional<Box> standing_box(const std::vector<Eigen::Vector3d>& points, const Table& table,
                                const Eigen::Vector3d& across, std::optional<double> bound,
                                bool bound_is_top, double max_table_gap) {
  if (points.empty()) return std::nullopt;
  const Eigen::Vector3d up = table.normal.normalized();
  Eigen::Matrix3d axes;  // columns: across, along (horizontal), up
  axes.col(0) = across - across.dot(up) * up;
  if (axes.col(0).norm() < 1e-9) axes.col(0) = up.unitOrthogonal();
  axes.col(0).normalize();
  axes.col(2) = up;
  axes.col(1) = up.cross(axes.col(0));
  Eigen::Vector3d low, high;
  robust_extents(points, axes, low, high);
  if (bound) (bound_is_top ? high(2) : high(0)) = *bound;
  const double table_position = -table.offset;  // up . x on the table
  if (bound_is_top || low(2) - table_position < max_table_gap) low(2) = table_position;
  return box_spanning(axes, low, high);
}

Box widened_over_low_points(const Box& box, const std::vector<Eigen::Vector3d>& low_points,
                            const Table& table, double standing_angle, double max_table_gap) {
  if (low_points.empty()) return box;
  const Eigen::Vector3d up = table.normal.normalized();
  Eigen::Matrix3d axes = box.orientation.normalized().toRotationMatrix();
  Eigen::Index vertical = 0;
  const double tilt = (axes.transpose() * up).cwiseAbs().maxCoeff(&vertical);
  if (tilt < std::cos(standing_angle)) return box;
  const Eigen::Vector3d center = axes.transpose() * box.center;
  Eigen::Vector3d low = center - 0.5 * box.size, high = center + 0.5 * box.size;
  const double bottom_height = up.dot(box.center) + table.offset - 0.5 * box.size(vertical) * tilt;
  if (std::abs(bottom_height) > max_table_gap) return box;
  Eigen::Vector3d points_low, points_high;
  robust_extents(low_points, axes, points_low, points_high);
  // The low points of a box's own sides spread a millimetre or two past its faces with the
  // noise: only a side they overhang by more is moved.
  constexpr double kMinOverhang = 0.003;  // m
  bool moved = false;
  for (int k = 0; k < 3; ++k) {
    if (k == vertical) continue;
    if (points_low(k) < low(k) - kMinOverhang) {
      low(k) = points_low(k);
      moved = true;
    }
    if (points_high(k) > high(k) + kMinOverhang) {
      high(k) = points_high(k);
      moved = true;
    }
  }
  // Unmoved, the box itself: rebuilt from its axes it would differ in the last bits.
  if (!moved) return box;
  return box_spanning(axes, low, high).value_or(box);
}

double depth_below_table(const Primitive& primitive, const Table& table) {
  const Eigen::Vector3d up = table.normal.normalized();
  const auto height = [&](const Eigen::Vector3d& p) { return up.dot(p) + table.offset; };
  // The lowest point of a disc of radius r about `centre` across `axis`.
  const auto disc_low = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double r) {
    const double tilt = axis.normalized().dot(up);
    return height(centre) - r * std::sqrt(std::max(0.0, 1.0 - tilt * tilt));
  };
  double lowest = std::numeric_limits<double>::infinity();
  if (const auto* s = std::get_if<Sphere>(&primitive)) {
    lowest = height(s->center) - s->radius;
  } else if (const auto* c = std::get_if<Cylinder>(&primitive)) {
    for (const double side : {-0.5, 0.5})
      lowest =
          std::min(lowest, disc_low(c->center + side * c->height * c->axis, c->axis, c->radius));
  } else if (const auto* c = std::get_if<Cone>(&primitive)) {
    for (const double d : {c->offset, c->offset + c->height})
      lowest =
          std::min(lowest, disc_low(c->apex + d * c->axis, c->axis, d * std::tan(c->half_angle)));
  } else if (const auto* b = std::get_if<Box>(&primitive)) {
    const Eigen::Matrix3d R = b->orientation.toRotationMatrix();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d sign((corner & 1) ? 0.5 : -0.5, (corner & 2) ? 0.5 : -0.5,
                                 (corner & 4) ? 0.5 : -0.5);
      lowest = std::min(lowest, height(b->center + R * sign.cwiseProduct(b->size)));
    }
  } else {
    const auto& p = std::get<PlanePatch>(primitive);
    const Eigen::Vector3d y_axis = p.normal.cross(p.x_axis);
    for (const double sx : {-0.5, 0.5})
      for (const double sy : {-0.5, 0.5})
        lowest =
            std::min(lowest, height(p.center + sx * p.width * p.x_axis + sy * p.height * y_axis));
  }
  return -lowest;
}

bool within_footprint(const PlanePatch& face, const std::vector<Eigen::Vector3d>& points,
                      double margin, double fraction) {
  if (points.empty()) return true;
  const Eigen::Vector3d y_axis = face.normal.cross(face.x_axis);
  std::size_t inside = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d q = p - face.center;
    if (std::abs(q.dot(face.x_axis)) <= 0.5 * face.width + margin &&
        std::abs(q.dot(y_axis)) <= 0.5 * face.height + margin && q.dot(face.normal) <= margin)
      ++inside;
  }
  return static_cast<double>(inside) >= fraction * static_cast<double>(points.size());
}

}  // namespace primgrasp::perception
