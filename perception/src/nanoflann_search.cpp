#include "nanoflann_search.hpp"

#include <nanoflann.hpp>

namespace primgrasp::perception {

namespace {

// nanoflann's view of the searched points: the input cloud, or its `indices` subset.
struct SearchedPoints {
  pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud;
  pcl::IndicesConstPtr indices;

  std::size_t kdtree_get_point_count() const { return indices ? indices->size() : cloud->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*cloud)[indices ? static_cast<std::size_t>((*indices)[i]) : i].data[dim];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;  // nanoflann computes it
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, SearchedPoints>,
                                        SearchedPoints, 3, std::uint32_t>;

// FLANN's leaf size in pcl::KdTreeFLANN; nanoflann's default of 10 is no faster here.
constexpr std::size_t kLeafSize = 15;

}  // namespace

struct NanoflannSearch::Tree {
  explicit Tree(SearchedPoints searched)
      : points(std::move(searched)),
        index(3, points, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {
    index.buildIndex();
  }
  // Maps a tree position to the input cloud's index.
  pcl::index_t cloud_index(std::uint32_t position) const {
    return points.indices ? (*points.indices)[position] : static_cast<pcl::index_t>(position);
  }
  SearchedPoints points;
  KdTree index;
};

NanoflannSearch::NanoflannSearch() : pcl::search::Search<pcl::PointXYZ>("NanoflannSearch", true) {}

NanoflannSearch::~NanoflannSearch() = default;

void NanoflannSearch::setInputCloud(const PointCloudConstPtr& cloud,
                                    const IndicesConstPtr& indices) {
  input_ = cloud;
  indices_ = indices;
  tree_ = std::make_unique<Tree>(SearchedPoints{cloud, indices});
}

int NanoflannSearch::nearestKSearch(const pcl::PointXYZ& point, int k, pcl::Indices& k_indices,
                                    std::vector<float>& k_sqr_distances) const {
  const std::size_t wanted = std::min<std::size_t>(
      static_cast<std::size_t>(std::max(k, 0)), tree_ ? tree_->points.kdtree_get_point_count() : 0);
  std::vector<std::uint32_t> positions(wanted);
  k_sqr_distances.resize(wanted);
  std::size_t found = 0;
  if (wanted > 0) {
    nanoflann::KNNResultSet<float, std::uint32_t> result(wanted);
    result.init(positions.data(), k_sqr_distances.data());
    tree_->index.findNeighbors(result, point.data, nanoflann::SearchParams());
    found = result.size();
  }
  k_indices.resize(found);
  k_sqr_distances.resize(found);
  for (std::size_t i = 0; i < found; ++i) k_indices[i] = tree_->cloud_index(positions[i]);
  return static_cast<int>(found);
}

int NanoflannSearch::radiusSearch(const pcl::PointXYZ& point, double radius,
                                  pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                                  unsigned int max_nn) const {
  k_indices.clear();
  k_sqr_distances.clear();
  if (!tree_) return 0;
  std::vector<std::pair<std::uint32_t, float>> matches;
  tree_->index.radiusSearch(point.data, static_cast<float>(radius * radius), matches,
                            nanoflann::SearchParams(32, 0.0f, true));
  if (max_nn > 0 && matches.size() > max_nn) matches.resize(max_nn);
  for (const auto& [position, distance] : matches) {
    k_indices.push_back(tree_->cloud_index(position));
    k_sqr_distances.push_back(distance);
  }
  return static_cast<int>(k_indices.size());
}

}  // namespace primgrasp::perception
