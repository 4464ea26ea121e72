// Perception and tracking results as scenes: which detected object each scene object came
// from, and a tracked scene saved and read back in its world frame.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/perception/primitive_tracker.hpp>
#include <variant>

#include "support/test_data.hpp"

namespace primgrasp::perception {
namespace {

namespace fs = std::filesystem;

DetectedObject detected_with(std::vector<Primitive> primitives) {
  DetectedObject object;
  for (Primitive& primitive : primitives) object.primitives.push_back({primitive, 100, {}});
  return object;
}

TEST(PerceivedScene, NamesEachObjectsDetectedObjectSkippingThoseWithoutPrimitives) {
  PerceptionResult result;
  result.table = Table{Eigen::Vector3d(0, -1, 0), 0.8};
  result.objects.push_back(detected_with({Sphere{Eigen::Vector3d(0, 0, 1), 0.04}}));
  result.objects.push_back(detected_with({}));  // a cluster without primitives
  result.objects.push_back(
      detected_with({Cylinder{Eigen::Vector3d(0.1, 0, 1), Eigen::Vector3d::UnitY(), 0.03, 0.1}}));
  const PerceivedScene perceived = to_scene(result);
  EXPECT_EQ(perceived.scene.frame, "camera");
  ASSERT_EQ(perceived.scene.objects.size(), 2u);
  EXPECT_EQ(perceived.detected_object, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(perceived.scene.objects[0].name, "object_0");
  EXPECT_EQ(perceived.scene.objects[1].name, "object_2");
  EXPECT_TRUE(std::holds_alternative<Cylinder>(perceived.scene.objects[1].primitives[0]));
}

TrackingResult tracked_ball_and_can(const std::string& frame) {
  TrackingResult result;
  result.frame = frame;
  result.table = Table{};
  TrackedObject ball;
  ball.id = 0;
  ball.primitives.push_back({Sphere{Eigen::Vector3d(0.1, 0.05, 0.04), 0.04}, 1.0});
  TrackedObject can;
  can.id = 1;
  can.primitives.push_back(
      {Cylinder{Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d::UnitZ(), 0.033, 0.1}, 0.9});
  can.primitives.push_back({Sphere{Eigen::Vector3d(0, 0, 0.05), 0.05}, 0.1});
  result.objects = {ball, can};
  return result;
}

TEST(TrackedScene, SavedAndLoadedBackInTheWorldFrame) {
  // to_scene(TrackingResult) writes the tracked world frame; load_scene reads it back, with
  // the same objects and primitives, bit for bit.
  const Scene scene = to_scene(tracked_ball_and_can("world"));
  ASSERT_EQ(scene.frame, "world");
  const fs::path file = testing::scratch_dir("to_scene") / "tracked.json";
  save_scene(scene, file);
  const Scene back = load_scene(file);
  EXPECT_EQ(back.frame, "world");
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.objects[1].name, "object_1");
  EXPECT_EQ(scene_to_json(back), scene_to_json(scene));
}

TEST(TrackedScene, AWorldFrameNamedOutsideTheSceneFramesBecomesWorld) {
  EXPECT_EQ(to_scene(tracked_ball_and_can("table")).frame, "table");
  const Scene scene = to_scene(tracked_ball_and_can("lab"));
  EXPECT_EQ(scene.frame, "world");
  const fs::path file = testing::scratch_dir("to_scene") / "tracked_lab.json";
  save_scene(scene, file);
  EXPECT_EQ(load_scene(file).frame, "world");
}

}  // namespace
}  // namespace primgrasp::perception
