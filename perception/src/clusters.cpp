#include "clusters.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <limits>

namespace primgrasp::perception {

std::vector<std::vector<int>> euclidean_clusters(const Cloud& cloud,
                                                 const std::vector<int>& indices, double tolerance,
                                                 int min_size, int max_size) {
  std::vector<std::vector<int>> clusters;
  if (indices.empty()) return clusters;
  // A compact copy of the points, then (for dense clouds) their voxel-grid centroids with a
  // leaf of half the tolerance: the flood fill's radius searches then return a few dozen
  // neighbours instead of hundreds, and points in adjacent voxels still join.
  auto points = std::make_shared<Cloud>();
  points->reserve(indices.size());
  for (int index : indices) points->push_back(cloud[static_cast<std::size_t>(index)]);
  auto centroids = std::make_shared<Cloud>();
  pcl::VoxelGrid<CloudPoint> grid;
  const float leaf = static_cast<float>(0.5 * tolerance);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setSaveLeafLayout(true);
  grid.setInputCloud(points);
  grid.filter(*centroids);
  auto tree = std::make_shared<pcl::search::KdTree<CloudPoint>>(false);
  tree->setInputCloud(centroids);
  pcl::EuclideanClusterExtraction<CloudPoint> extraction;
  extraction.setClusterTolerance(tolerance);
  extraction.setMinClusterSize(1);  // sizes are checked on the points below
  extraction.setMaxClusterSize(std::numeric_limits<pcl::uindex_t>::max());
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(centroids);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<int> cluster_of_centroid(centroids->size(), -1);
  for (std::size_t c = 0; c < found.size(); ++c) {
    for (auto i : found[c].indices)
      cluster_of_centroid[static_cast<std::size_t>(i)] = static_cast<int>(c);
  }
  std::vector<std::vector<int>> members(found.size());
  for (std::size_t i = 0; i < points->size(); ++i) {
    const int centroid = grid.getCentroidIndex((*points)[i]);
    if (centroid < 0) continue;
    const int c = cluster_of_centroid[static_cast<std::size_t>(centroid)];
    if (c >= 0) members[static_cast<std::size_t>(c)].push_back(indices[i]);
  }
  for (auto& cluster : members) {
    const auto size = static_cast<int>(cluster.size());
    if (size < min_size || size > max_size) continue;
    std::sort(cluster.begin(), cluster.end());
    clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace primgrasp::perception
