// Issue 22's acceptance, end to end through the primgrasp command: no returned grasp drives
// the hand through the points the camera saw (a real stereo cloud of a mug with a handle, a
// rendered cloud of two cans 2 cm apart) or through a neighbouring object of a scene file.
// Points are counted inside the hand's own link boxes shrunk by a depth, posed from the JSON
// (hand_penetration.hpp), independently of the planner's octree.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <string>
#include <vector>

#include "hand_penetration.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace {

using primgrasp::HandModel;
using primgrasp::testing::grasp_joints;
using primgrasp::testing::grasp_pose;
using primgrasp::testing::points_inside_hand;
using primgrasp::testing::run_cli;

/// The finite points of a PCD file more than `above` over the table plane of a result JSON:
/// the objects as the camera saw them (the table is an obstacle of its own).
std::vector<Eigen::Vector3d> object_points(const std::string& pcd, const nlohmann::json& result,
                                           double above) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  EXPECT_EQ(pcl::io::loadPCDFile(pcd, cloud), 0) << pcd;
  const auto& t = result["table"];
  const Eigen::Vector3d n(t["normal"][0].get<double>(), t["normal"][1].get<double>(),
                          t["normal"][2].get<double>());
  const double d = t["offset"].get<double>();
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : cloud.points) {
    const Eigen::Vector3d x(p.x, p.y, p.z);
    if (x.allFinite() && n.dot(x) + d > above) points.push_back(x);
  }
  return points;
}

nlohmann::json plan_json(const std::string& args) {
  const auto run = run_cli("plan " + args + " --json");
  EXPECT_EQ(run.status, 0) << run.err;
  return run.status == 0 ? nlohmann::json::parse(run.out) : nlohmann::json();
}

/// Per grasp of every object, the points deeper than `depth` inside the hand.
std::vector<int> inside_per_grasp(const nlohmann::json& result,
                                  const std::vector<Eigen::Vector3d>& points, double depth) {
  const HandModel hand = HandModel::barrett();
  std::vector<int> counts;
  for (const auto& object : result["objects"])
    for (const auto& grasp : object["grasps"])
      counts.push_back(
          points_inside_hand(hand, grasp_pose(grasp), grasp_joints(grasp, hand), points, depth));
  return counts;
}

int most(const std::vector<int>& counts) {
  int m = 0;
  for (int c : counts) m = std::max(m, c);
  return m;
}

// The sensor's noise is about 1 cm on the mug: 5 mm deep and 20 points are beyond it.
constexpr double kDepth = 0.005;
constexpr int kMostInside = 20;

TEST(ObstacleAcceptance, NoRealMugGraspHasMoreThan20CloudPointsInsideTheHand) {
  const auto data = primgrasp::testing::data_dir();
  if (!data) GTEST_SKIP() << "PRIMGRASP_DATA is not set: the real mug cloud is third-party data";
  const std::string mug = (*data / "real" / "table_scene_mug_stereo_textured.pcd").string();
  const nlohmann::json result = plan_json("'" + mug + "'");
  ASSERT_FALSE(result["objects"].empty());
  std::size_t grasps = 0;
  for (const auto& object : result["objects"]) grasps += object["grasps"].size();
  EXPECT_GT(grasps, 0u) << "the obstacle must leave grasps of the mug";
  const std::vector<Eigen::Vector3d> points = object_points(mug, result, 0.01);
  const std::vector<int> inside = inside_per_grasp(result, points, kDepth);
  std::cerr << "[ mug      ] " << inside.size() << " grasps, at most " << most(inside)
            << " points deeper than 5 mm in the hand\n";
  EXPECT_LE(most(inside), kMostInside);
  for (const auto& object : result["objects"])
    for (const auto& grasp : object["grasps"]) {
      ASSERT_TRUE(grasp.contains("clearance_m")) << "a cloud's grasps report their clearance";
      EXPECT_GE(grasp["clearance_m"].get<double>(), 0.0);
    }
}

TEST(ObstacleAcceptance, WithoutCloudObstaclesTheRealMugsBestGraspGoesThroughItsPoints) {
  const auto data = primgrasp::testing::data_dir();
  if (!data) GTEST_SKIP() << "PRIMGRASP_DATA is not set: the real mug cloud is third-party data";
  const std::string mug = (*data / "real" / "table_scene_mug_stereo_textured.pcd").string();
  const nlohmann::json result = plan_json("'" + mug + "' --no-cloud-obstacles --top-k 1");
  const std::vector<int> inside =
      inside_per_grasp(result, object_points(mug, result, 0.01), kDepth);
  ASSERT_FALSE(inside.empty());
  std::cerr << "[ mug      ] without the obstacle the best grasp has " << most(inside)
            << " points deeper than 5 mm in the hand\n";
  // What the obstacle is for: planned against the cylinder alone the hand takes the handle.
  EXPECT_GT(most(inside), 10 * kMostInside);
  for (const auto& object : result["objects"])
    for (const auto& grasp : object["grasps"]) EXPECT_FALSE(grasp.contains("clearance_m"));
}

/// The mOSD learn cloud of a can (r 41 mm) standing on a wide tin (r 98 mm, 71 mm tall).
std::string can_on_a_tin(const std::filesystem::path& data) {
  return (data / "mosd_learn" / "learn42.pcd").string();
}

/// The object of `result` whose first primitive has the smaller (or larger) radius.
const nlohmann::json& by_radius(const nlohmann::json& result, bool smaller) {
  const auto& objects = result["objects"];
  const auto radius = [](const nlohmann::json& o) {
    return o["primitives"][0]["radius"].get<double>();
  };
  return (radius(objects[0]) < radius(objects[1])) == smaller ? objects[0] : objects[1];
}

TEST(ObstacleAcceptance, TheCanOnATinIsGraspedInForceClosureWithoutCloudPointsInsideTheHand) {
  const auto data = primgrasp::testing::data_dir();
  if (!data) GTEST_SKIP() << "PRIMGRASP_DATA is not set: the mOSD cloud is third-party data";
  const std::string cloud = can_on_a_tin(*data);
  const nlohmann::json result = plan_json("'" + cloud + "'");
  ASSERT_EQ(result["objects"].size(), 2u) << "the can and the tin";
  const auto& can = by_radius(result, true);
  bool force_closure = false;
  for (const auto& grasp : can["grasps"])
    force_closure |= grasp["quality"]["force_closure"].get<bool>();
  EXPECT_TRUE(force_closure) << "the can stays graspable with the tin's points as an obstacle";
  const std::vector<int> inside =
      inside_per_grasp(result, object_points(cloud, result, 0.01), kDepth);
  std::cerr << "[ can, tin ] " << inside.size() << " grasps, at most " << most(inside)
            << " points deeper than 5 mm in the hand\n";
  EXPECT_LE(most(inside), kMostInside);
}

TEST(ObstacleAcceptance, EveryTinGraspWithoutTheObstacleGoesThroughTheCanStandingOnIt) {
  // Why the tin has no grasp with the obstacle: its only free approaches are from above,
  // where the can stands; its side candidates start with the palm below the table (the tin
  // is 71 mm tall, the palm's centre at half that height). The obstacle refuses them rightly.
  const auto data = primgrasp::testing::data_dir();
  if (!data) GTEST_SKIP() << "PRIMGRASP_DATA is not set: the mOSD cloud is third-party data";
  const std::string cloud = can_on_a_tin(*data);
  const nlohmann::json without = plan_json("'" + cloud + "' --no-cloud-obstacles");
  ASSERT_EQ(without["objects"].size(), 2u);
  const auto& tin = by_radius(without, false);
  ASSERT_FALSE(tin["grasps"].empty()) << "against its primitives alone the tin is grasped";
  const std::vector<Eigen::Vector3d> points = object_points(cloud, without, 0.01);
  const HandModel hand = HandModel::barrett();
  for (const auto& grasp : tin["grasps"])
    EXPECT_GT(
        points_inside_hand(hand, grasp_pose(grasp), grasp_joints(grasp, hand), points, kDepth),
        10 * kMostInside)
        << "tin grasp " << grasp["rank"] << " should go through the can";

  const nlohmann::json with = plan_json("'" + cloud + "'");
  ASSERT_EQ(with["objects"].size(), 2u);
  const auto& refused = by_radius(with, false);
  EXPECT_TRUE(refused["grasps"].empty());
  EXPECT_NE(refused.value("no_grasp_reason", "").find("colliding at the start"), std::string::npos)
      << refused.value("no_grasp_reason", "");
}

/// Writes `text` to a file of the test's scratch folder and returns its path.
std::string scratch_file(const std::string& name, const std::string& text) {
  const std::filesystem::path file = primgrasp::testing::scratch_dir("obstacles") / name;
  std::ofstream(file) << text;
  return file.string();
}

TEST(ObstacleAcceptance, TwoCans2cmApartGraspedWithoutAFingerThroughTheOther) {
  // Two cans (r 33 mm) with a 2 cm gap between their sides, rendered as examples/clouds are.
  const std::string scene = scratch_file("two_cans.json", R"({
    "frame": "table", "table": { "normal": [0, 0, 1], "offset": 0.0 },
    "objects": [
      { "name": "left", "mass": 0.35, "material": "metal", "primitives": [
        { "type": "cylinder", "center": [-0.043, 0, 0.0615], "axis": [0, 0, 1],
          "radius": 0.033, "height": 0.123 } ] },
      { "name": "right", "mass": 0.35, "material": "metal", "primitives": [
        { "type": "cylinder", "center": [0.043, 0, 0.0615], "axis": [0, 0, 1],
          "radius": 0.033, "height": 0.123 } ] } ] })");
  const std::string cloud =
      (primgrasp::testing::scratch_dir("obstacles") / "two_cans.pcd").string();
  const auto rendered = run_cli("render '" + scene +
                                "' --camera 0.1,-0.75,0.55 --look-at 0,0,0.05 --width 320 "
                                "--height 240 --fx 262.5 --fy 262.5 --cx 159.5 --cy 119.5 "
                                "--seed 2 -o '" +
                                cloud + "'");
  ASSERT_EQ(rendered.status, 0) << rendered.err;
  const nlohmann::json result = plan_json("'" + cloud + "'");
  ASSERT_EQ(result["objects"].size(), 2u) << "perception finds both cans";
  const std::vector<Eigen::Vector3d> points = object_points(cloud, result, 0.01);
  for (const auto& object : result["objects"]) {
    bool force_closure = false;
    for (const auto& grasp : object["grasps"])
      force_closure |= grasp["quality"]["force_closure"].get<bool>();
    EXPECT_TRUE(force_closure) << object["name"] << ": still grasped in force closure";
  }
  // The rendered noise is millimetres: no point of either can 5 mm deep in the hand.
  const std::vector<int> inside = inside_per_grasp(result, points, kDepth);
  std::cerr << "[ two cans ] " << inside.size() << " grasps, at most " << most(inside)
            << " points deeper than 5 mm in the hand\n";
  EXPECT_EQ(most(inside), 0);
}

TEST(ObstacleAcceptance, NoBottleGraspPenetratesTheBoxBesideIt) {
  // examples/scenes/bottle.json with a box 1 cm beside the bottle's side.
  const std::string scene = scratch_file("bottle_and_box.json", R"({
    "frame": "table", "table": { "normal": [0, 0, 1], "offset": 0.0 },
    "objects": [
      { "name": "bottle", "mass": 0.4, "primitives": [
        { "type": "cylinder", "center": [0, 0, 0.075], "axis": [0, 0, 1], "radius": 0.035,
          "height": 0.15 },
        { "type": "sphere", "center": [0, 0, 0.17], "radius": 0.03 } ] },
      { "name": "box", "mass": 0.3, "primitives": [
        { "type": "box", "center": [0.075, 0, 0.06], "size": [0.06, 0.12, 0.12] } ] } ] })");
  const nlohmann::json result = plan_json("'" + scene + "'");
  ASSERT_EQ(result["objects"].size(), 2u);
  const auto& bottle = result["objects"][0];
  ASSERT_FALSE(bottle["grasps"].empty()) << "the bottle is still grasped";
  // The box's volume on a 2 mm grid.
  std::vector<Eigen::Vector3d> box;
  for (double x = 0.045; x <= 0.105 + 1e-9; x += 0.002)
    for (double y = -0.06; y <= 0.06 + 1e-9; y += 0.002)
      for (double z = 0.0; z <= 0.12 + 1e-9; z += 0.002) box.emplace_back(x, y, z);
  const HandModel hand = HandModel::barrett();
  for (const auto& grasp : bottle["grasps"])
    EXPECT_EQ(points_inside_hand(hand, grasp_pose(grasp), grasp_joints(grasp, hand), box, 0.0), 0)
        << "grasp " << grasp["rank"];
}

/// The points of a views manifest's clouds in its world frame, registered here by the poses
/// the manifest gives (T_world_camera), more than `above` over the plane of `result`'s table.
std::vector<Eigen::Vector3d> view_points(const std::filesystem::path& manifest,
                                         const nlohmann::json& result, double above) {
  const nlohmann::json views = nlohmann::json::parse(std::ifstream(manifest))["views"];
  const auto& t = result["table"];
  const Eigen::Vector3d n(t["normal"][0].get<double>(), t["normal"][1].get<double>(),
                          t["normal"][2].get<double>());
  const double d = t["offset"].get<double>();
  std::vector<Eigen::Vector3d> points;
  for (const auto& view : views) {
    const auto& pose = view["pose"];
    const auto& q = pose["orientation"];
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                    q[2].get<double>())
                     .normalized()
                     .toRotationMatrix();
    for (int i = 0; i < 3; ++i) T.translation()[i] = pose["position"][i].get<double>();
    pcl::PointCloud<pcl::PointXYZ> cloud;
    EXPECT_EQ(pcl::io::loadPCDFile(
                  (manifest.parent_path() / view["file"].get<std::string>()).string(), cloud),
              0);
    for (const auto& p : cloud.points) {
      const Eigen::Vector3d x = T * Eigen::Vector3d(p.x, p.y, p.z);
      if (x.allFinite() && n.dot(x) + d > above) points.push_back(x);
    }
  }
  return points;
}

TEST(ObstacleAcceptance, PlansFromViewsAvoidTheViewsPointsAndReportTheirClearance) {
  const std::filesystem::path manifest = std::filesystem::path(PRIMGRASP_TEST_SOURCE_DIR) /
                                         "examples" / "clouds" / "two_objects_views" / "views.json";
  const nlohmann::json result = plan_json("--views '" + manifest.string() + "'");
  ASSERT_EQ(result["objects"].size(), 2u) << "the can and the ball of the three views";
  std::size_t grasps = 0;
  for (const auto& object : result["objects"])
    for (const auto& grasp : object["grasps"]) {
      ++grasps;
      ASSERT_TRUE(grasp.contains("clearance_m")) << "the views' points are an obstacle";
      EXPECT_GE(grasp["clearance_m"].get<double>(), 0.0);
    }
  EXPECT_GT(grasps, 0u);
  const std::vector<int> inside =
      inside_per_grasp(result, view_points(manifest, result, 0.01), kDepth);
  std::cerr << "[ views    ] " << inside.size() << " grasps, at most " << most(inside)
            << " points deeper than 5 mm in the hand\n";
  EXPECT_EQ(most(inside), 0) << "rendered views: millimetre noise";

  const nlohmann::json without =
      plan_json("--views '" + manifest.string() + "' --no-cloud-obstacles");
  for (const auto& object : without["objects"])
    for (const auto& grasp : object["grasps"]) EXPECT_FALSE(grasp.contains("clearance_m"));
}

TEST(ObstacleAcceptance, AnExampleSceneWithoutNeighboursReportsNoClearance) {
  const nlohmann::json result =
      plan_json("'" + std::string(PRIMGRASP_TEST_SOURCE_DIR) + "/examples/scenes/bottle.json'");
  ASSERT_FALSE(result["objects"][0]["grasps"].empty());
  for (const auto& grasp : result["objects"][0]["grasps"])
    EXPECT_FALSE(grasp.contains("clearance_m")) << "nothing to avoid: the JSON is unchanged";
}

}  // namespace
