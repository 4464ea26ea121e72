#pragma once
/// Surface normals (docs/design.md 3.1, thesis eq. 4.1-4.3): PCA over the k nearest neighbours,
/// oriented to the viewpoint, with pcl::NormalEstimationOMP.
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <primgrasp/perception/cloud.hpp>

namespace primgrasp::perception {

/// Normals of every point of `points` (all finite), neighbours searched among the same points.
/// Each normal n_i satisfies n_i . (viewpoint - p_i) >= 0. A point whose neighbourhood is
/// degenerate gets a NaN normal. `threads` >= 1.
pcl::PointCloud<pcl::Normal> estimate_normals(const Cloud& points, int neighbours,
                                              const Eigen::Vector3d& viewpoint, int threads);

}  // namespace primgrasp::perception
