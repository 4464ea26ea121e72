#include "occluded_parts.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "line_of_sight.hpp"

namespace primgrasp::perception {

namespace {

constexpr double kAxisAngle = 10.0 * M_PI / 180.0;
constexpr double kFaceDistance = 0.015;  // m, about three times the Kinect's depth noise at 1 m

Eigen::Vector3d at(const Cloud& cloud, int index) {
  return cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>();
}

// The interval a box covers along the unit direction `u`.
std::pair<double, double> extent_along(const Box& box, const Eigen::Vector3d& u) {
  const Eigen::Matrix3d axes = box.orientation.toRotationMatrix();
  double half = 0.0;
  for (int k = 0; k < 3; ++k) half += 0.5 * box.size[k] * std::abs(axes.col(k).dot(u));
  const double middle = box.center.dot(u);
  return {middle - half, middle + half};
}

bool one_box(const Box& a, const Box& b, const Table& table) {
  const Eigen::Matrix3d axes_a = a.orientation.toRotationMatrix();
  const Eigen::Matrix3d axes_b = b.orientation.toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    double best = 0.0;
    for (int j = 0; j < 3; ++j) best = std::max(best, std::abs(axes_a.col(i).dot(axes_b.col(j))));
    if (best < std::cos(kAxisAngle)) return false;
  }
  if (std::abs(extent_along(a, table.normal).second - extent_along(b, table.normal).second) >
      kFaceDistance)
    return false;
  // A shared vertical face: along a horizontal axis of `a`, one end of both boxes in one plane.
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d u = axes_a.col(i);
    if (std::abs(u.dot(table.normal)) > std::sin(kAxisAngle)) continue;
    const auto ea = extent_along(a, u), eb = extent_along(b, u);
    if (std::abs(ea.first - eb.first) < kFaceDistance ||
        std::abs(ea.second - eb.second) < kFaceDistance)
      return true;
  }
  return false;
}

bool one_cylinder(const Cylinder& a, const Cylinder& b) {
  const Eigen::Vector3d axis = a.axis.normalized();
  if (std::abs(axis.dot(b.axis.normalized())) < std::cos(kAxisAngle)) return false;
  if (std::abs(a.radius - b.radius) > 0.01) return false;
  const Eigen::Vector3d d = b.center - a.center;
  return (d - d.dot(axis) * axis).norm() < std::max(kFaceDistance, 0.5 * a.radius);
}

// The point of `indices` nearest `p`.
Eigen::Vector3d nearest_point(const Cloud& cloud, const std::vector<int>& indices,
                              const Eigen::Vector3d& p) {
  Eigen::Vector3d nearest = p;
  double best = std::numeric_limits<double>::infinity();
  for (int i : indices) {
    const double d = (at(cloud, i) - p).squaredNorm();
    if (d < best) best = d, nearest = at(cloud, i);
  }
  return nearest;
}

Eigen::Vector3d centroid(const Cloud& cloud, const std::vector<int>& indices) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i : indices) sum += at(cloud, i);
  return sum / static_cast<double>(std::max<std::size_t>(1, indices.size()));
}

// Whether the gap between objects a and b is hidden from the viewpoint by the other objects.
bool gap_hidden(const Cloud& cloud, const std::vector<DetectedObject>& objects, std::size_t a,
                std::size_t b, const Eigen::Vector3d& viewpoint) {
  const Eigen::Vector3d pa =
      nearest_point(cloud, objects[a].indices, centroid(cloud, objects[b].indices));
  const Eigen::Vector3d pb = nearest_point(cloud, objects[b].indices, pa);
  constexpr int kSamples = 5;  // at 0.2, 0.35, ..., 0.8 of the gap
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Vector3d target = pa + (0.2 + 0.15 * s) * (pb - pa);
    bool hidden = false;
    for (std::size_t o = 0; o < objects.size() && !hidden; ++o) {
      hidden = o != a && o != b && hidden_by(cloud, objects[o].indices, viewpoint, target);
    }
    if (!hidden) return false;
  }
  return true;
}

}  // namespace

bool one_body(const Primitive& a, const Primitive& b, const Table& table) {
  if (const auto* box_a = std::get_if<Box>(&a)) {
    const auto* box_b = std::get_if<Box>(&b);
    return box_b && one_box(*box_a, *box_b, table);
  }
  if (const auto* cylinder_a = std::get_if<Cylinder>(&a)) {
    const auto* cylinder_b = std::get_if<Cylinder>(&b);
    return cylinder_b && one_cylinder(*cylinder_a, *cylinder_b);
  }
  return false;
}

std::optional<std::pair<std::size_t, std::size_t>> occluded_parts(
    const Cloud& cloud, const std::vector<DetectedObject>& objects, const Table& table,
    const Eigen::Vector3d& viewpoint) {
  if (objects.size() < 3) return std::nullopt;  // the parts and what hides them
  for (std::size_t a = 0; a < objects.size(); ++a) {
    if (objects[a].primitives.empty()) continue;
    for (std::size_t b = a + 1; b < objects.size(); ++b) {
      if (objects[b].primitives.empty() ||
          !one_body(objects[a].primitives[0].primitive, objects[b].primitives[0].primitive, table))
        continue;
      if (gap_hidden(cloud, objects, a, b, viewpoint)) return std::make_pair(a, b);
    }
  }
  return std::nullopt;
}

}  // namespace primgrasp::perception
