#pragma once
/// PCL's search interface over a nanoflann k-d tree, for the k-nearest-neighbour normals.
///
/// pcl::search::KdTree (FLANN behind PCL's wrapper) spends most of its time per query on the
/// wrapper's conversions and FLANN's run-time-dimension tree; nanoflann's tree is the same
/// algorithm with the dimension fixed at compile time. On the mOSD learn clouds' object points
/// the k = 25 queries take about 0.7 of the time, and the normals are most of perception's
/// time. Neighbour sets equal pcl::search::KdTree's up to ties in distance (a test holds it).
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <memory>

namespace primgrasp::perception {

class NanoflannSearch : public pcl::search::Search<pcl::PointXYZ> {
 public:
  NanoflannSearch();
  ~NanoflannSearch() override;

  /// Builds the tree over the cloud's points (all of them, or `indices`).
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override;

  /// The k nearest points (indices into the input cloud), nearest first.
  int nearestKSearch(const pcl::PointXYZ& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override;

  /// The points within `radius`, nearest first, at most max_nn of them when max_nn > 0.
  int radiusSearch(const pcl::PointXYZ& point, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn = 0) const override;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace primgrasp::perception
