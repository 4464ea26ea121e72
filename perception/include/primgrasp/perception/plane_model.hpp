#pragma once
/// The infinite plane of the shape search (thesis 4.2.4): n . x + d = 0.
#include <Eigen/Core>
#include <optional>

namespace primgrasp::perception {

struct PlaneModel {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit
  double offset = 0.0;                                ///< d of n . x + d = 0, m
};

/// Thesis eq. 4.14-4.15: the plane through three points; nullopt when they are (nearly)
/// collinear. Normals only confirm a plane candidate: see supports().
std::optional<PlaneModel> plane_from_points(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                            const Eigen::Vector3d& p2);

/// Signed distance, positive on the normal's side.
inline double signed_distance(const PlaneModel& plane, const Eigen::Vector3d& p) {
  return plane.normal.dot(p) + plane.offset;
}

inline Eigen::Vector3d surface_normal(const PlaneModel& plane, const Eigen::Vector3d& /*p*/) {
  return plane.normal;
}

}  // namespace primgrasp::perception
