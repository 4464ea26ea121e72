#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/perception/cone_model.hpp>

#include "cone_surface.hpp"

namespace primgrasp::perception {

std::optional<ConeModel> cone_from_pairs(const Eigen::Vector3d& p0, const Eigen::Vector3d& n0,
                                         const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                         const Eigen::Vector3d& p2, const Eigen::Vector3d& n2) {
  // thesis eq. 4.5-4.7: the three tangent planes n_i . x = d_i meet in one point (the apex)
  // unless their normals are coplanar.
  const double triple = n0.dot(n1.cross(n2));
  if (!(std::abs(triple) > 1e-4)) return std::nullopt;
  const double d0 = n0.dot(p0), d1 = n1.dot(p1), d2 = n2.dot(p2);
  ConeModel cone;
  cone.apex = (d0 * n1.cross(n2) + d1 * n2.cross(n0) + d2 * n0.cross(n1)) / triple;  // eq. 4.6
  // eq. 4.8: the unit vectors apex -> p_i end on a plane whose normal is the axis.
  Eigen::Vector3d u[3] = {p0 - cone.apex, p1 - cone.apex, p2 - cone.apex};
  for (auto& v : u) {
    const double norm = v.norm();
    if (!(norm > 1e-9)) return std::nullopt;
    v /= norm;
  }
  Eigen::Vector3d axis = (u[1] - u[0]).cross(u[2] - u[0]);
  const double norm = axis.norm();
  if (!(norm > 1e-9)) return std::nullopt;
  axis /= norm;
  if (axis.dot(u[0] + u[1] + u[2]) < 0.0) axis = -axis;  // from the apex into the cone
  double angle_sum = 0.0;
  for (const auto& v : u) {
    const double c = v.dot(axis);
    if (!(c > 0.0)) return std::nullopt;  // a point on the other nappe
    angle_sum += std::acos(std::min(1.0, c));
  }
  cone.axis = axis;
  cone.half_angle = angle_sum / 3.0;  // eq. 4.9
  if (!(cone.half_angle > 0.0 && cone.half_angle < 0.5 * M_PI)) return std::nullopt;
  return cone;
}

double signed_distance(const ConeModel& cone, const Eigen::Vector3d& p) {
  return ConeSurface(cone).signed_distance(p);
}

Eigen::Vector3d surface_normal(const ConeModel& cone, const Eigen::Vector3d& p) {
  return ConeSurface(cone).surface_normal(p);
}

}  // namespace primgrasp::perception
