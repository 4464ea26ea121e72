// PCD files: VIEWPOINT, organization and NaNs survive PCL's writer and reader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <filesystem>
#include <primgrasp/camera/cloud_io.hpp>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/objects/error.hpp>

#include "scenes.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

RenderedCloud small_render(CloudFrame frame) {
  RenderRequest request;
  request.intrinsics = scaled(request.intrinsics, 0.25);
  request.T_scene_camera = look_at({0.6, -0.3, 0.45}, {0, 0, 0.05});
  request.frame = frame;
  return render(testing::ball_on_table(), request);
}

TEST(CloudIo, ViewpointRoundTripsThroughPclsPcdReader) {
  for (const PcdEncoding encoding : {PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    const RenderedCloud rendered = small_render(CloudFrame::Scene);
    const fs::path file = fs::path(::testing::TempDir()) / "camera_viewpoint.pcd";
    save_cloud(rendered.cloud, file, encoding);
    pcl::PointCloud<pcl::PointXYZ> read;
    ASSERT_EQ(pcl::io::loadPCDFile(file.string(), read), 0);
    EXPECT_EQ(read.width, 160u);
    EXPECT_EQ(read.height, 120u);
    EXPECT_FALSE(read.is_dense);
    const Eigen::Isometry3d& T = rendered.T_scene_camera;
    EXPECT_TRUE(read.sensor_origin_.head<3>().isApprox(T.translation().cast<float>(), 1e-6f));
    const Eigen::Quaternionf q(T.linear().cast<float>());
    EXPECT_NEAR(std::abs(read.sensor_orientation_.dot(q)), 1.0, 1e-6);
    std::size_t same = 0;
    for (std::size_t i = 0; i < read.size(); ++i) {
      const auto& a = read.points[i];
      const auto& b = rendered.cloud.points[i];
      if (std::isnan(b.x) ? std::isnan(a.x) : (a.x == b.x && a.y == b.y && a.z == b.z)) ++same;
    }
    EXPECT_EQ(same, read.size());
    fs::remove(file);
  }
}

TEST(CloudIo, CameraFrameCloudHasTheIdentityViewpoint) {
  const RenderedCloud rendered = small_render(CloudFrame::Camera);
  const fs::path file = fs::path(::testing::TempDir()) / "camera_identity.pcd";
  save_cloud(rendered.cloud, file);
  const pcl::PointCloud<pcl::PointXYZ> read = load_cloud(file);
  EXPECT_TRUE(read.sensor_origin_.isZero());
  EXPECT_TRUE(read.sensor_orientation_.coeffs().isApprox(Eigen::Quaternionf::Identity().coeffs()));
  fs::remove(file);
}

TEST(CloudIo, UnwritableAndMissingFilesAreNamed) {
  const RenderedCloud rendered = small_render(CloudFrame::Camera);
  EXPECT_THROW(
      {
        try {
          save_cloud(rendered.cloud, "/nonexistent-folder/cloud.pcd");
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(),
                      ::testing::HasSubstr("/nonexistent-folder/cloud.pcd: cannot write"));
          throw;
        }
      },
      InputError);
  EXPECT_THROW(
      {
        try {
          load_cloud("/nonexistent-folder/cloud.pcd");
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), ::testing::HasSubstr("no such file"));
          throw;
        }
      },
      InputError);
  EXPECT_FALSE(fs::exists("/nonexistent-folder"));
}

}  // namespace
}  // namespace primgrasp
