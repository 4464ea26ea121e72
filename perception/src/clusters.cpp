#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <primgrasp/perception/clusters.hpp>

namespace primgrasp::perception {

std::vector<std::vector<int>> euclidean_clusters(const Cloud& cloud,
                                                 const std::vector<int>& indices, double tolerance,
                                                 int min_size, int max_size) {
  std::vector<std::vector<int>> clusters;
  if (indices.empty()) return clusters;
  // A compact copy of the points: the kd-tree is built over them only.
  auto points = std::make_shared<Cloud>();
  points->reserve(indices.size());
  for (int index : indices) points->push_back(cloud[static_cast<std::size_t>(index)]);
  auto tree = std::make_shared<pcl::search::KdTree<CloudPoint>>(false);
  tree->setInputCloud(points);
  pcl::EuclideanClusterExtraction<CloudPoint> extraction;
  extraction.setClusterTolerance(tolerance);
  extraction.setMinClusterSize(static_cast<pcl::uindex_t>(min_size));
  extraction.setMaxClusterSize(static_cast<pcl::uindex_t>(max_size));
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(points);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  for (const auto& cluster : found) {
    std::vector<int> members;
    members.reserve(cluster.indices.size());
    for (auto local : cluster.indices) members.push_back(indices[static_cast<std::size_t>(local)]);
    std::sort(members.begin(), members.end());
    clusters.push_back(std::move(members));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace primgrasp::perception
