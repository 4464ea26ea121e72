#pragma once
/// Distance from the origin to the boundary of a 6-D convex hull without building the whole
/// hull: the expanding polytope method (EPA, as in collision detection). A polytope inside
/// the hull grows towards the origin's nearest boundary until its nearest facet supports the
/// hull.
#include <Eigen/Core>
#include <optional>

namespace primgrasp::detail {

struct NearestFacet {
  double offset = 0.0;  ///< signed distance of the facet plane from the origin: > 0 inside
  Eigen::Matrix<double, 6, 1> normal = Eigen::Matrix<double, 6, 1>::Zero();  ///< unit, out
};

/// The boundary facet of conv(points) nearest the origin (for an origin inside: epsilon and
/// its facet); empty when the points are flat, more than 65535, or the expansion breaks down
/// numerically (the caller then asks qhull).
std::optional<NearestFacet> nearest_hull_facet(
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& points);

}  // namespace primgrasp::detail
