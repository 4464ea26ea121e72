#pragma once
/// Distance from the origin to the boundary of a 6-D convex hull without building the whole
/// hull: the expanding polytope method (EPA, as in collision detection). A polytope inside
/// the hull grows towards the origin's nearest boundary until its nearest facet supports the
/// hull.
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
/// lower_bound): the origin is then inside the hull by more than stop_above.
std::optional<NearestFacet> nearest_hull_facet(
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& points,
    double stop_above = std::numeric_limits<double>::infinity());

}  // namespace primgrasp::detail
