#pragma once
/// Object clusters (docs/design.md 3.4, thesis 4.1.3): Euclidean flood fill over a kd-tree.
#include <primgrasp/perception/cloud.hpp>
#include <vector>

namespace primgrasp::perception {

/// Clusters of the points `indices` of `cloud` (pcl::EuclideanClusterExtraction): two points
/// join when closer than `tolerance` (m). Clusters outside [min_size, max_size] are dropped.
/// Each cluster lists cloud indices in ascending order; clusters are sorted largest first.
std::vector<std::vector<int>> euclidean_clusters(const Cloud& cloud,
                                                 const std::vector<int>& indices, double tolerance,
                                                 int min_size, int max_size);

}  // namespace primgrasp::perception
