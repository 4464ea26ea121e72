#pragma once
/// The point of a convex hull nearest to the origin (Wolfe 1976, "Finding the nearest point in
/// a polytope"): an active-set method over affinely independent subsets, no hull needed.
#include <Eigen/Core>

namespace primgrasp::detail {

/// Distance from the origin to the convex hull of the columns of `points` (0 when the origin
/// lies in it, up to roundoff of about 1e-12 of the largest column); infinity for no points.
double min_norm_distance(const Eigen::Matrix<double, 6, Eigen::Dynamic>& points);

/// min_norm_distance(points) > threshold, the same answer, but the search stops as soon as one
/// of its iterates x proves it: every point beyond max(threshold, 1e-6 of the largest point)
/// along x / |x| (a lower bound of the distance). Far sets, e.g. most grasps without force
/// closure, then take a few of the iterations.
bool min_norm_distance_above(const Eigen::Matrix<double, 6, Eigen::Dynamic>& points,
                             double threshold);

}  // namespace primgrasp::detail
