#pragma once
/// The infinite cylinder of the shape search (thesis 4.2.3).
#include <Eigen/Core>
#include <optional>

namespace primgrasp::perception {

struct CylinderModel {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< a point on the axis
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit
  double radius = 0.0;                              ///< m
};

/// Thesis eq. 4.10-4.13: axis = n0 x n1; the two normal lines, projected along the axis onto
/// one plane, meet on the axis; radius = mean distance of p0, p1 to the axis. nullopt when the
/// normals are (nearly) parallel.
std::optional<CylinderModel> cylinder_from_pairs(const Eigen::Vector3d& p0,
                                                 const Eigen::Vector3d& n0,
                                                 const Eigen::Vector3d& p1,
                                                 const Eigen::Vector3d& n1);

/// Distance of p from the axis line.
inline double axis_distance(const CylinderModel& cylinder, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v = p - cylinder.point;
  return (v - v.dot(cylinder.axis) * cylinder.axis).norm();
}

/// Signed distance to the surface, negative inside.
inline double signed_distance(const CylinderModel& cylinder, const Eigen::Vector3d& p) {
  return axis_distance(cylinder, p) - cylinder.radius;
}

Eigen::Vector3d surface_normal(const CylinderModel& cylinder, const Eigen::Vector3d& p);

}  // namespace primgrasp::perception
