// The normals' neighbour search (NanoflannSearch) against PCL's own k-d tree, the reference:
// the same k nearest distances for every query, on random clouds and on a real organized
// Kinect cloud (whose quantized depths make many equal distances), and the same radius sets.
#include "nanoflann_search.hpp"

#include <gtest/gtest.h>
#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <random>

#include "support/test_data.hpp"

namespace primgrasp::perception {
namespace {

using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

PointCloud random_surface_cloud(std::mt19937_64& rng, int size) {
  // Points near a few planes and a sphere, as on object surfaces, plus scattered ones.
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  PointCloud cloud;
  for (int i = 0; i < size; ++i) {
    pcl::PointXYZ p;
    switch (i % 4) {
      case 0:
        p = {u(rng), u(rng), 0.5f + noise(rng)};
        break;
      case 1:
        p = {0.1f + noise(rng), u(rng), 0.5f + u(rng)};
        break;
      case 2: {
        Eigen::Vector3f d(noise(rng), noise(rng), noise(rng));
        d = 0.05f * d.normalized();
        p = {d.x(), d.y(), 0.6f + d.z()};
        break;
      }
      default:
        p = {u(rng), u(rng), 0.5f + u(rng)};
    }
    cloud.push_back(p);
  }
  return cloud;
}

// Every query's k nearest squared distances, ascending, from both searches; and the indices
// name points at those distances.
void expect_same_nearest(const PointCloud::ConstPtr& cloud, const pcl::IndicesConstPtr& indices,
                         int k, int stride) {
  pcl::search::KdTree<pcl::PointXYZ> reference(true);
  reference.setInputCloud(cloud, indices);
  NanoflannSearch search;
  search.setInputCloud(cloud, indices);
  pcl::Indices ref_indices, got_indices;
  std::vector<float> ref_distances, got_distances;
  int compared = 0;
  for (std::size_t q = 0; q < cloud->size(); q += static_cast<std::size_t>(stride)) {
    const pcl::PointXYZ& query = (*cloud)[q];
    const int expected = reference.nearestKSearch(query, k, ref_indices, ref_distances);
    ASSERT_EQ(search.nearestKSearch(query, k, got_indices, got_distances), expected) << q;
    ASSERT_EQ(got_indices.size(), got_distances.size());
    std::sort(ref_distances.begin(), ref_distances.end());
    ASSERT_TRUE(std::is_sorted(got_distances.begin(), got_distances.end())) << q;
    ASSERT_EQ(got_distances, ref_distances) << "query " << q;
    for (std::size_t j = 0; j < got_indices.size(); ++j) {
      const auto d = (*cloud)[static_cast<std::size_t>(got_indices[j])].getVector3fMap() -
                     query.getVector3fMap();
      ASSERT_NEAR(d.squaredNorm(), got_distances[j], 1e-9f);
      if (indices) {
        ASSERT_TRUE(std::find(indices->begin(), indices->end(), got_indices[j]) != indices->end());
      }
    }
    ++compared;
  }
  EXPECT_GT(compared, 0);
}

TEST(NanoflannSearch, KNearestDistancesEqualPclKdTreesOnRandomClouds) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    auto cloud = std::make_shared<PointCloud>(random_surface_cloud(rng, 3000 + 700 * trial));
    expect_same_nearest(cloud, nullptr, 25, 1);
  }
}

TEST(NanoflannSearch, AnIndexSubsetIsSearchedAloneAndReportedInCloudIndices) {
  std::mt19937_64 rng(6);
  auto cloud = std::make_shared<PointCloud>(random_surface_cloud(rng, 4000));
  auto indices = std::make_shared<pcl::Indices>();
  for (int i = 0; i < 4000; i += 3) indices->push_back(i);
  expect_same_nearest(cloud, indices, 25, 1);
}

TEST(NanoflannSearch, MoreNeighboursThanPointsReturnsEveryPoint) {
  auto cloud = std::make_shared<PointCloud>();
  for (int i = 0; i < 7; ++i) cloud->push_back({0.01f * static_cast<float>(i), 0.0f, 1.0f});
  NanoflannSearch search;
  search.setInputCloud(cloud);
  pcl::Indices found;
  std::vector<float> distances;
  EXPECT_EQ(search.nearestKSearch((*cloud)[3], 25, found, distances), 7);
  EXPECT_EQ(found.front(), 3);
  EXPECT_EQ(distances.front(), 0.0f);
}

TEST(NanoflannSearch, RadiusSetsEqualPclKdTreesSortedNearestFirst) {
  std::mt19937_64 rng(7);
  auto cloud = std::make_shared<PointCloud>(random_surface_cloud(rng, 5000));
  pcl::search::KdTree<pcl::PointXYZ> reference(true);
  reference.setInputCloud(cloud);
  NanoflannSearch search;
  search.setInputCloud(cloud);
  pcl::Indices ref_indices, got_indices;
  std::vector<float> ref_distances, got_distances;
  for (std::size_t q = 0; q < cloud->size(); q += 7) {
    for (double radius : {0.002, 0.01}) {
      reference.radiusSearch((*cloud)[q], radius, ref_indices, ref_distances);
      search.radiusSearch((*cloud)[q], radius, got_indices, got_distances);
      std::sort(ref_indices.begin(), ref_indices.end());
      ASSERT_TRUE(std::is_sorted(got_distances.begin(), got_distances.end()));
      std::sort(got_indices.begin(), got_indices.end());
      ASSERT_EQ(got_indices, ref_indices) << "query " << q << " radius " << radius;
    }
  }
  search.radiusSearch((*cloud)[0], 0.05, got_indices, got_distances, 5);
  EXPECT_EQ(got_indices.size(), 5u);
}

TEST(NanoflannSearch, KNearestDistancesEqualPclKdTreesOnARealKinectCloud) {
  PRIMGRASP_REQUIRE_DATA(data);
  pcl::PointCloud<pcl::PointXYZ> raw;
  ASSERT_EQ(pcl::io::loadPCDFile((data / "mosd_learn" / "learn17.pcd").string(), raw), 0);
  auto cloud = std::make_shared<PointCloud>();
  for (const auto& p : raw) {
    if (pcl::isFinite(p) && p.z < 1.0f) cloud->push_back(p);
  }
  ASSERT_GT(cloud->size(), 20000u);
  expect_same_nearest(cloud, nullptr, 25, 13);
}

}  // namespace
}  // namespace primgrasp::perception
