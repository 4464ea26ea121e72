#pragma once
/// The sphere of the shape search (thesis 4.2.5).
#include <Eigen/Core>
#include <optional>

namespace primgrasp::perception {

struct SphereModel {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< m
};

/// Thesis eq. 4.16-4.17: centre = midpoint of the shortest segment between the normal lines
/// p_i + t n_i, radius = mean distance of p0, p1 to it. nullopt when the normals are (nearly)
/// parallel or the lines miss each other by more than the radius (no common centre).
std::optional<SphereModel> sphere_from_pairs(const Eigen::Vector3d& p0, const Eigen::Vector3d& n0,
                                             const Eigen::Vector3d& p1, const Eigen::Vector3d& n1);

/// Signed distance to the surface, negative inside.
inline double signed_distance(const SphereModel& sphere, const Eigen::Vector3d& p) {
  return (p - sphere.center).norm() - sphere.radius;
}

Eigen::Vector3d surface_normal(const SphereModel& sphere, const Eigen::Vector3d& p);

}  // namespace primgrasp::perception
