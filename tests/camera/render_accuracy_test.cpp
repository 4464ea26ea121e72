// Noise-free renders put every point on the analytic surface it was cast onto.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <random>

#include "scenes.hpp"

namespace primgrasp {
namespace {

using testing::ball_on_table;

RenderRequest noise_free(const Eigen::Vector3d& camera, const Eigen::Vector3d& target) {
  RenderRequest request;
  request.noise = false;
  request.T_scene_camera = look_at(camera, target);
  return request;
}

// 1e-6 m is the acceptance bound; the points are stored as float (about 1e-7 m at 1 m).
constexpr double kOnSurface = 1e-6;

TEST(RenderAccuracy, NoiseFreeSphereAndTablePointsLieOnTheirSurfaces) {
  const double r = 0.05;
  const Scene scene = ball_on_table(r);
  RenderRequest request = noise_free({0.6, -0.4, 0.5}, {0, 0, r});
  request.frame = CloudFrame::Scene;
  const RenderedCloud rendered = render(scene, request);
  const Primitive table = testing::table_top_box(*objects_center(scene));
  ASSERT_EQ(rendered.cloud.width, 640u);
  ASSERT_EQ(rendered.cloud.height, 480u);
  ASSERT_FALSE(rendered.cloud.is_dense);
  int on_ball = 0, on_table = 0;
  for (std::size_t i = 0; i < rendered.cloud.size(); ++i) {
    const auto& point = rendered.cloud.points[i];
    const Eigen::Vector3d p = point.getVector3fMap().cast<double>();
    if (rendered.hit_object[i] == kHitNone) {
      EXPECT_TRUE(std::isnan(point.x)) << "pixel " << i;
      continue;
    }
    ASSERT_TRUE(p.allFinite()) << "pixel " << i;
    if (rendered.hit_object[i] == 0) {
      ++on_ball;
      EXPECT_NEAR((p - Eigen::Vector3d(0, 0, r)).norm(), r, kOnSurface) << "pixel " << i;
    } else {
      ASSERT_EQ(rendered.hit_object[i], kHitTable);
      ++on_table;
      EXPECT_NEAR(signed_distance(table, p), 0.0, kOnSurface) << "pixel " << i;
    }
  }
  EXPECT_GT(on_ball, 2000);
  EXPECT_GT(on_table, 100000);
}

TEST(RenderAccuracy, CameraFramePointsAreTheSceneFramePointsMovedIntoTheCamera) {
  const Scene scene = ball_on_table();
  RenderRequest request = noise_free({0.5, 0.3, 0.4}, {0, 0, 0.05});
  request.intrinsics = scaled(request.intrinsics, 0.25);
  const RenderedCloud in_camera = render(scene, request);
  request.frame = CloudFrame::Scene;
  const RenderedCloud in_scene = render(scene, request);
  EXPECT_TRUE(in_camera.cloud.sensor_origin_.isZero());
  EXPECT_NEAR(in_scene.cloud.sensor_origin_.x(), 0.5, 1e-6);
  ASSERT_EQ(in_camera.cloud.size(), in_scene.cloud.size());
  int compared = 0;
  for (std::size_t i = 0; i < in_camera.cloud.size(); ++i) {
    ASSERT_EQ(in_camera.hit_object[i], in_scene.hit_object[i]);
    if (in_camera.hit_object[i] == kHitNone) continue;
    const Eigen::Vector3d p_camera = in_camera.cloud.points[i].getVector3fMap().cast<double>();
    const Eigen::Vector3d p_scene = in_scene.cloud.points[i].getVector3fMap().cast<double>();
    EXPECT_LT((request.T_scene_camera * p_camera - p_scene).norm(), 1e-6);
    // The depth is the camera-frame z.
    EXPECT_NEAR(p_camera.z(), in_camera.true_depth[i], 1e-6);
    ++compared;
  }
  EXPECT_GT(compared, 1000);
}

// Many seeded random viewpoints and primitive types: the analytic surface every time.
TEST(RenderAccuracy, RandomViewpointsOfCylinderBoxAndSphereStayOnTheSurface) {
  Scene scene;
  scene.table = Table{};
  scene.objects.push_back(testing::object_of(
      "can", Cylinder{Eigen::Vector3d(0.1, 0, 0.06), Eigen::Vector3d::UnitZ(), 0.033, 0.12}));
  Box box;
  box.center = Eigen::Vector3d(-0.1, 0.05, 0.04);
  box.size = Eigen::Vector3d(0.06, 0.1, 0.08);
  box.orientation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  scene.objects.push_back(testing::object_of("box", box));
  scene.objects.push_back(
      testing::object_of("ball", Sphere{Eigen::Vector3d(0, -0.12, 0.04), 0.04}));

  const Primitive table = testing::table_top_box(*objects_center(scene));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> azimuth(-M_PI, M_PI), elevation(0.2, 1.3),
      distance(0.5, 1.5);
  for (int sample = 0; sample < 12; ++sample) {
    const double a = azimuth(rng), e = elevation(rng), d = distance(rng);
    const Eigen::Vector3d camera =
        d * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    RenderRequest request = noise_free(camera, {0, 0, 0.05});
    request.intrinsics = scaled(request.intrinsics, 0.25);
    request.frame = CloudFrame::Scene;
    const RenderedCloud rendered = render(scene, request);
    int on_objects = 0;
    for (std::size_t i = 0; i < rendered.cloud.size(); ++i) {
      const int label = rendered.hit_object[i];
      if (label == kHitNone) continue;
      const Eigen::Vector3d p = rendered.cloud.points[i].getVector3fMap().cast<double>();
      if (label == kHitTable) {
        EXPECT_NEAR(signed_distance(table, p), 0.0, kOnSurface)
            << "sample " << sample << " pixel " << i;
        continue;
      }
      ++on_objects;
      EXPECT_NEAR(signed_distance(scene.objects[label].primitives[0], p), 0.0, kOnSurface)
          << "sample " << sample << " pixel " << i << " object " << label;
    }
    EXPECT_GT(on_objects, 50) << "sample " << sample;
  }
}

}  // namespace
}  // namespace primgrasp
