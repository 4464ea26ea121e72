#pragma once
/// Distance from the origin to the boundary of a 6-D convex hull without building the whole
/// hull: the expanding polytope method (EPA, as in collision detection). A polytope inside
/// the hull grows towards the origin's nearest boundary until its nearest facet supports the
/// hull. The same polytope grown until no point lies beyond it is the whole hull (for the
/// volume).
#include <Eigen/Core>
#include <limits>
#include <optional>

namespace primgrasp::detail {

struct NearestFacet {
  double offset = 0.0;  ///< signed distance of the facet plane from the origin: > 0 inside
  Eigen::Matrix<double, 6, 1> normal = Eigen::Matrix<double, 6, 1>::Zero();  ///< unit, out
  /// True when the search stopped early (`stop_above`): the polytope's nearest facet, whose
  /// offset is a lower bound of the hull's (the polytope lies inside the hull).
  bool lower_bound = false;
};

/// The boundary facet of conv(points) nearest the origin (for an origin inside: epsilon and
/// its facet); empty when the points are flat, more than 65535, or the expansion breaks down
/// numerically (the caller then asks qhull). With a finite `stop_above`, the search stops as
/// soon as the polytope's nearest facet is farther than that from the origin (NearestFacet::
/// lower_bound): the origin is then inside the hull by more than stop_above. Thread-safe:
/// each thread grows its own polytope (kept between calls for its memory).
std::optional<NearestFacet> nearest_hull_facet(
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& points,
    double stop_above = std::numeric_limits<double>::infinity());

/// The whole hull of the points from the same polytope, grown until no point lies beyond any
/// facet by more than 1e-12 of the largest point (quickhull's outside sets; points within
/// that of a facet plane count as on it, so coplanar points, as on the cone edges of one
/// contact, never split a facet).
struct WholeHull {
  /// The facet with the smallest offset (plane from its own vertices): for an origin inside,
  /// epsilon and its facet; outside, the facet separating it most (negative offset).
  NearestFacet nearest;
  double volume = 0.0;  ///< sum of the cones from an interior point over the facets
  int facets = 0;       ///< simplicial facets
  int created = 0;      ///< facets made on the way, the final ones included (cost)
};

/// The whole hull of conv(points); empty as nearest_hull_facet() (flat, too many points,
/// numerical breakdown: the caller then asks qhull), and also when a ridge of the result is
/// not convex beyond 1e3 times that tolerance, the surface folds, or a point that is no vertex
/// lies beyond a facet by more than 1e2 times it (a point lost). Each facet's cone volume is
/// carried from the facet it replaced by a ratio of two heights (a determinant where those are
/// below 1e-4 of the largest point or a bound on the error carried would pass 1e-10 relative:
/// about 1e-13 relative in the sum on random grasps). Thread-safe as nearest_hull_facet().
std::optional<WholeHull> whole_hull(const Eigen::Matrix<double, 6, Eigen::Dynamic>& points);

}  // namespace primgrasp::detail
