#include "touching_objects.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "convex_segments.hpp"

namespace primgrasp::perception {

namespace {

Eigen::Vector3d centroid(const Cloud& cloud, const std::vector<int>& indices) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i : indices) sum += cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
  return sum / static_cast<double>(std::max<std::size_t>(1, indices.size()));
}

// The cluster's pieces: the large ones, then every small piece (and every point no supervoxel
// held) added to the large piece whose centroid is nearest.
std::vector<std::vector<int>> objects_of_cluster(const Cloud& cloud,
                                                 const std::vector<int>& cluster,
                                                 const ConvexSegmentsOptions& options,
                                                 const PerceptionRequest& request) {
  auto pieces = convex_segments(cloud, cluster, options);
  const double min_size =
      std::max<double>(request.min_cluster_size, request.split_min_fraction * cluster.size());
  std::vector<std::vector<int>> large;
  for (auto& piece : pieces) {
    if (static_cast<double>(piece.size()) >= min_size) large.push_back(std::move(piece));
  }
  if (large.size() < 2) return {cluster};
  std::vector<Eigen::Vector3d> centres;
  for (const auto& piece : large) centres.push_back(centroid(cloud, piece));
  std::vector<char> taken(cloud.size(), 0);
  for (const auto& piece : large) {
    for (int i : piece) taken[static_cast<std::size_t>(i)] = 1;
  }
  for (int i : cluster) {
    if (taken[static_cast<std::size_t>(i)]) continue;
    const Eigen::Vector3d p = cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const double d = (centres[k] - p).squaredNorm();
      if (d < best) best = d, nearest = k;
    }
    large[nearest].push_back(i);
  }
  for (auto& piece : large) std::sort(piece.begin(), piece.end());
  return large;
}

}  // namespace

std::vector<std::vector<int>> split_touching_objects(const Cloud& cloud,
                                                     std::vector<std::vector<int>> clusters,
                                                     const PerceptionRequest& request) {
  if (!request.split_touching) return clusters;
  ConvexSegmentsOptions options;
  options.voxel_resolution = static_cast<float>(request.split_voxel);
  options.seed_resolution = static_cast<float>(request.split_seed);
  options.concavity_tolerance = static_cast<float>(request.split_concavity * 180.0 / M_PI);
  std::vector<std::vector<int>> objects;
  for (const auto& cluster : clusters) {
    for (auto& object : objects_of_cluster(cloud, cluster, options, request))
      objects.push_back(std::move(object));
  }
  std::stable_sort(objects.begin(), objects.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return objects;
}

}  // namespace primgrasp::perception
