#pragma once
/// Least-squares refinement of an accepted shape on its inliers (docs/design.md 3.5): the plane by
/// PCA, the others by Levenberg-Marquardt on the geometric distances.
#include <primgrasp/perception/shape_model.hpp>
#include <vector>

namespace primgrasp::perception {

/// The shape of the same type minimising sum(signed_distance(shape, p)^2) over `points`,
/// starting from `initial`; `initial` itself when there are too few points or no improvement.
ShapeModel refine_shape(const ShapeModel& initial, const std::vector<Eigen::Vector3d>& points,
                        int max_iterations);

}  // namespace primgrasp::perception
