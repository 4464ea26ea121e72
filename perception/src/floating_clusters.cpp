#include "floating_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "line_of_sight.hpp"

namespace primgrasp::perception {

namespace {

Eigen::Vector3d at(const Cloud& cloud, int index) {
  return cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>();
}

double height(const Table& table, const Eigen::Vector3d& p) {
  return table.normal.dot(p) + table.offset;
}

// The point on the table below the mean of the cluster's lowest 5 % of points.
Eigen::Vector3d foot(const Cloud& cloud, const Table& table, const std::vector<int>& cluster) {
  std::vector<std::pair<double, int>> by_height;
  by_height.reserve(cluster.size());
  for (int i : cluster) by_height.emplace_back(height(table, at(cloud, i)), i);
  const std::size_t lowest = std::max<std::size_t>(1, by_height.size() / 20);
  std::partial_sort(by_height.begin(), by_height.begin() + static_cast<long>(lowest),
                    by_height.end());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < lowest; ++k) mean += at(cloud, by_height[k].second);
  mean /= static_cast<double>(lowest);
  return mean - height(table, mean) * table.normal;
}

}  // namespace

void remove_floating_clusters(const Cloud& cloud, const Table& table,
                              const Eigen::Vector3d& viewpoint, double max_float_height,
                              std::vector<std::vector<int>>& clusters) {
  if (max_float_height <= 0.0) return;
  std::vector<char> keep(clusters.size(), 1);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    double lowest = std::numeric_limits<double>::infinity();
    for (int i : clusters[c]) lowest = std::min(lowest, height(table, at(cloud, i)));
    if (lowest <= max_float_height) continue;
    const Eigen::Vector3d target = foot(cloud, table, clusters[c]);
    bool occluded = false;
    for (std::size_t o = 0; o < clusters.size() && !occluded; ++o) {
      occluded = o != c && hidden_by(cloud, clusters[o], viewpoint, target);
    }
    keep[c] = occluded;
  }
  std::vector<std::vector<int>> kept;
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    if (keep[c]) kept.push_back(std::move(clusters[c]));
  }
  clusters = std::move(kept);
}

}  // namespace primgrasp::perception
