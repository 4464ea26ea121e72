#pragma once
/// The infinite (one-sheeted) cone of the shape search (thesis 4.2.2).
#include <Eigen/Core>
#include <optional>

namespace primgrasp::perception {

struct ConeModel {
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, from the apex into the cone
  double half_angle = 0.0;                          ///< rad, in (0, pi/2)
};

/// Thesis eq. 4.4-4.9: apex = intersection of the three tangent planes; axis = normal of the
/// plane through apex + (p_i - apex)/|p_i - apex|, pointing into the cone; half-angle = mean
/// angle between the axis and apex -> p_i. nullopt when the tangent planes do not meet in one
/// point, a point is at the apex, or the points lie on different nappes.
std::optional<ConeModel> cone_from_pairs(const Eigen::Vector3d& p0, const Eigen::Vector3d& n0,
                                         const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                         const Eigen::Vector3d& p2, const Eigen::Vector3d& n2);

/// Signed distance to the cone's surface (negative inside), exact: to the generator line in
/// the point's meridian half-plane, or to the apex behind it.
double signed_distance(const ConeModel& cone, const Eigen::Vector3d& p);

/// Outward unit normal of the surface point nearest to p.
Eigen::Vector3d surface_normal(const ConeModel& cone, const Eigen::Vector3d& p);

}  // namespace primgrasp::perception
