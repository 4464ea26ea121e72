#pragma once
/// The point of a convex hull nearest to the origin (Wolfe 1976, "Finding the nearest point in
/// a polytope"): an active-set method over affinely independent subsets, no hull needed.
#include <Eigen/Core>

namespace primgrasp::detail {

/// Distance from the origin to the convex hull of the columns of `points` (0 when the origin
/// lies in it, up to roundoff of about 1e-12 of the largest column); infinity for no points.
double min_norm_distance(const Eigen::Matrix<double, 6, Eigen::Dynamic>& points);

}  // namespace primgrasp::detail
