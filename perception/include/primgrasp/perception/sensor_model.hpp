#pragma once
/// The sensor model of the particle filter (docs/design.md 3.7, thesis 4.3.2): a particle (a
/// bounded primitive) weighs as many points of the current view as lie within inlier_distance of
/// its surface with a normal that deviates less than alpha from the surface's.
#include <Eigen/Geometry>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/perception/shape_extraction.hpp>
#include <vector>

namespace primgrasp::perception {

/// Thresholds of the support test (the same meaning as PerceptionRequest's).
struct SupportThresholds {
  double inlier_distance = 0.005;  ///< m, |distance to the surface| below this
  double alpha = 0.44;             ///< rad (25 deg), angle between the normals below this
};

/// How a supporting point counts in a particle's score.
enum class SupportKernel {
  Count,      ///< 1 per supporting point: the thesis's count (eq. 4.48)
  Quadratic,  ///< 1 - (d / inlier_distance)^2 per supporting point at distance d: the same points,
              ///< but the score peaks where the surface runs through them instead of being
              ///< flat wherever they all lie within inlier_distance, so the best particle is
              ///< accurate to a fraction of inlier_distance
};

/// Whether the point p with unit normal n (NaN: none, never supports) supports the particle.
/// The surfaces are the thesis's (eq. 4.42-4.54) bounded by the primitive's extent: a sphere
/// whole; a cylinder's or cone's lateral surface between its caps (caps are not counted: the
/// table or a neighbouring primitive covers them); a plane patch within its rectangle; a box
/// (not in the thesis) on all six faces. Normals of either sign count (PCA normals have no
/// reliable side), as in supports().
bool supports_particle(const Primitive& particle, const Eigen::Vector3d& p,
                       const Eigen::Vector3d& n, double inlier_distance, double cos_alpha);

/// A box that holds every point that can support the particle: its bounding box grown by
/// inlier_distance (by inlier_distance / cos(half-angle) for a cone).
Eigen::AlignedBox3d support_bounds(const Primitive& particle, double inlier_distance);

/// The number of points among `candidates` (indices into `view`) that support the particle.
/// Points outside the particle's bounding box grown by inlier_distance are skipped before any test.
int count_support(const Primitive& particle, const OrientedPoints& view,
                  const std::vector<int>& candidates, const SupportThresholds& thresholds);

/// The particle's score over `candidates` with the kernel (Count: count_support()).
double support_score(const Primitive& particle, const OrientedPoints& view,
                     const std::vector<int>& candidates, const SupportThresholds& thresholds,
                     SupportKernel kernel);

/// Those supporting points themselves (indices into `view`, in the order of `candidates`).
std::vector<int> supporting_indices(const Primitive& particle, const OrientedPoints& view,
                                    const std::vector<int>& candidates,
                                    const SupportThresholds& thresholds);

}  // namespace primgrasp::perception
