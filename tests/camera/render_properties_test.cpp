// Organized output, empty scenes, seeded determinism at any thread count, occlusion.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>

#include "scenes.hpp"

namespace primgrasp {
namespace {

bool same_points(const pcl::PointCloud<pcl::PointXYZ>& a, const pcl::PointCloud<pcl::PointXYZ>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(a.points[i].data, b.points[i].data, 3 * sizeof(float)) != 0) return false;
  return true;
}

TEST(RenderProperties, EmptySceneGivesAnOrganizedCloudOfNaN) {
  const Scene empty;  // no objects, no table
  RenderRequest request;
  request.T_scene_camera = look_at({1, 0, 1}, {0, 0, 0});
  const RenderedCloud rendered = render(empty, request);
  EXPECT_EQ(rendered.cloud.width, 640u);
  EXPECT_EQ(rendered.cloud.height, 480u);
  EXPECT_TRUE(rendered.cloud.isOrganized());
  EXPECT_FALSE(rendered.cloud.is_dense);
  ASSERT_EQ(rendered.cloud.size(), 640u * 480u);
  for (std::size_t i = 0; i < rendered.cloud.size(); ++i) {
    const auto& p = rendered.cloud.points[i];
    ASSERT_TRUE(std::isnan(p.x) && std::isnan(p.y) && std::isnan(p.z)) << "pixel " << i;
    ASSERT_EQ(rendered.hit_object[i], kHitNone);
  }
}

TEST(RenderProperties, SameSeedSameCloudAtOneAndTwoThreads) {
  const Scene scene = testing::ball_on_table();
  RenderRequest request;
  request.intrinsics = scaled(request.intrinsics, 0.5);
  request.T_scene_camera = look_at({0.6, 0.4, 0.5}, {0, 0, 0.05});
  request.seed = 12345;
  request.threads = 1;
  const RenderedCloud one = render(scene, request);
  const RenderedCloud again = render(scene, request);
  request.threads = 2;
  const RenderedCloud two = render(scene, request);
  EXPECT_TRUE(same_points(one.cloud, again.cloud));
  EXPECT_TRUE(same_points(one.cloud, two.cloud));
  EXPECT_EQ(one.hit_object, two.hit_object);
  request.seed = 12346;
  const RenderedCloud other_seed = render(scene, request);
  EXPECT_FALSE(same_points(one.cloud, other_seed.cloud));
  EXPECT_EQ(one.hit_object, other_seed.hit_object);  // noise moves depths, not what is seen
}

TEST(RenderProperties, ObjectBehindAnotherIsOccluded) {
  // A big ball in front hides a small one straight behind it; swapping their order in the
  // scene changes nothing.
  Scene scene;
  scene.table = Table{};
  scene.objects.push_back(
      testing::object_of("hidden", Sphere{Eigen::Vector3d(-0.3, 0, 0.04), 0.04}));
  scene.objects.push_back(testing::object_of("front", Sphere{Eigen::Vector3d(0.1, 0, 0.08), 0.08}));
  RenderRequest request;
  request.intrinsics = scaled(request.intrinsics, 0.5);
  request.noise = false;
  request.T_scene_camera = look_at({0.8, 0, 0.08}, {0.1, 0, 0.08});
  const RenderedCloud rendered = render(scene, request);
  int front = 0, hidden = 0;
  for (const int label : rendered.hit_object) {
    front += label == 1;
    hidden += label == 0;
  }
  EXPECT_GT(front, 1000);
  EXPECT_EQ(hidden, 0);
  // The centre pixel sees the front ball's near pole: 0.8 - 0.1 - 0.08 = 0.62 m away.
  const auto& centre = rendered.cloud.at(160, 120);
  EXPECT_EQ(rendered.hit_object[120 * 320 + 160], 1);
  EXPECT_NEAR(centre.getVector3fMap().norm(), 0.62, 1e-4);  // pixel 160 is 0.25 px off axis

  // Without the front ball the hidden one shows.
  scene.objects.pop_back();
  const RenderedCloud unblocked = render(scene, request);
  int seen = 0;
  for (const int label : unblocked.hit_object) seen += label == 0;
  EXPECT_GT(seen, 100);
}

TEST(RenderProperties, DepthRangeCutsNearAndFarSurfaces) {
  Scene scene;
  scene.table = Table{};
  RenderRequest request;
  request.intrinsics = scaled(request.intrinsics, 0.25);
  request.noise = false;
  request.table.length = request.table.width = 10.0;
  request.T_scene_camera = look_at({0, 0, 1.0}, {0, 0, 0});
  request.max_depth = 0.9;  // the table is 1 m away
  const RenderedCloud far = render(scene, request);
  for (const int label : far.hit_object) ASSERT_EQ(label, kHitNone);
  request.max_depth = 5.0;
  request.min_depth = 1.1;
  const RenderedCloud near = render(scene, request);
  for (const int label : near.hit_object) ASSERT_EQ(label, kHitNone);
  request.min_depth = 0.3;
  const RenderedCloud seen = render(scene, request);
  for (const int label : seen.hit_object) ASSERT_EQ(label, kHitTable);
}

TEST(RenderProperties, RigidMotionOfSceneAndCameraTogetherKeepsTheCameraFrameCloud) {
  Scene scene = testing::ball_on_table();
  scene.table.reset();  // the table top follows the scene x axis; the ball alone is symmetric
  RenderRequest request;
  request.intrinsics = scaled(request.intrinsics, 0.25);
  request.noise = false;
  request.T_scene_camera = look_at({0.5, 0.2, 0.3}, {0, 0, 0.05});
  const RenderedCloud before = render(scene, request);
  const Eigen::Isometry3d motion = Eigen::Translation3d(0.3, -1.0, 0.7) *
                                   Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized());
  Scene moved = scene;
  moved.objects[0].primitives[0] = transformed(scene.objects[0].primitives[0], motion);
  request.T_scene_camera = motion * request.T_scene_camera;
  const RenderedCloud after = render(moved, request);
  int compared = 0;
  for (std::size_t i = 0; i < before.cloud.size(); ++i) {
    if (before.hit_object[i] != after.hit_object[i]) continue;  // a silhouette pixel may flip
    if (before.hit_object[i] == kHitNone) continue;
    EXPECT_LT(
        (before.cloud.points[i].getVector3fMap() - after.cloud.points[i].getVector3fMap()).norm(),
        1e-5f);
    ++compared;
  }
  EXPECT_GT(compared, 300);
}

}  // namespace
}  // namespace primgrasp
