// PCL's own plane fixture (../shared/data/real/sac_plane_test.pcd, with its normals) through our
// plane model and Algorithm 4.1: the checks of PCL's test_sample_consensus_plane_models.cpp.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <primgrasp/perception/shape_extraction.hpp>
#include <random>

#include "support/test_data.hpp"

namespace primgrasp::perception {
namespace {

TEST(SacPlaneFixture, OurPlaneModelPassesPclsPlaneTest) {
  PRIMGRASP_REQUIRE_DATA(data);
  pcl::PointCloud<pcl::PointNormal> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile((data / "real" / "sac_plane_test.pcd").string(), cloud), 0);
  ASSERT_EQ(cloud.size(), 3283u);

  OrientedPoints points;
  for (const auto& p : cloud) {
    points.points.emplace_back(p.x, p.y, p.z);
    points.normals.push_back(Eigen::Vector3d(p.normal_x, p.normal_y, p.normal_z).normalized());
  }
  // PCL's test: threshold 0.03 m. Its NORMAL_PLANE variant weighs normals lightly (0.01), so
  // the normal only confirms here (a wide alpha); take the first shape, as PCL takes one model.
  PerceptionRequest request;
  request.inlier_distance = 0.03;
  request.alpha = 60.0 * M_PI / 180.0;
  request.th2 = 0.1;
  std::mt19937_64 rng(1);
  const std::vector<ExtractedShape> shapes = extract_shapes(points, request, rng);
  ASSERT_FALSE(shapes.empty());
  const auto* plane = std::get_if<PlaneModel>(&shapes.front().model);
  ASSERT_NE(plane, nullptr) << "the best shape of PCL's plane fixture is not a plane";
  EXPECT_GT(shapes.front().inliers.size(), 2000u);
  // PCL asserts (a/d, b/d, c/d) = (-0.8964, -0.5868, -1.208) within 0.1.
  const Eigen::Vector3d scaled = plane->normal / plane->offset;
  EXPECT_NEAR(scaled.x(), -0.8964, 0.1);
  EXPECT_NEAR(scaled.y(), -0.5868, 0.1);
  EXPECT_NEAR(scaled.z(), -1.208, 0.1);
}

}  // namespace
}  // namespace primgrasp::perception
