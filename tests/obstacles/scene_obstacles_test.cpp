// A scene file's "obstacles" entry (bodies and cloud files) through the primgrasp command: no
// returned grasp puts the hand into an obstacle, counted on the obstacle's own volume and
// points (hand_penetration.hpp), and bad entries get one-line errors with exit status 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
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
using ::testing::HasSubstr;

const std::filesystem::path kExample =
    primgrasp::testing::source_dir() / "examples" / "obstacles" / "bottle_under_a_shelf.json";

/// Every force-closure grasp the planner finds (--top-k 200: the bottle has 63 without
/// obstacles), so that the tests see the approaches the obstacles take away.
nlohmann::json plan_json(const std::filesystem::path& scene) {
  const auto run = run_cli("plan '" + scene.string() + "' --json --top-k 200");
  EXPECT_EQ(run.status, 0) << run.err;
  return run.status == 0 ? nlohmann::json::parse(run.out) : nlohmann::json();
}

/// The example's scene JSON with its "obstacles" entry replaced by `obstacles` (removed when
/// null), written to the scratch folder beside a copy of the wall's cloud.
std::filesystem::path example_with(const std::string& name, const nlohmann::json& obstacles) {
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(kExample));
  if (obstacles.is_null())
    scene.erase("obstacles");
  else
    scene["obstacles"] = obstacles;
  const std::filesystem::path dir = primgrasp::testing::scratch_dir("scene_obstacles");
  std::filesystem::copy_file(kExample.parent_path() / "back_wall.pcd", dir / "back_wall.pcd",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / name) << scene.dump(2);
  return dir / name;
}

/// The shelf board's volume (box centre (0, 0, 0.23), size 0.4 x 0.3 x 0.02) on a 2 mm grid.
std::vector<Eigen::Vector3d> board_volume() {
  std::vector<Eigen::Vector3d> points;
  for (double x = -0.2; x <= 0.2 + 1e-9; x += 0.002)
    for (double y = -0.15; y <= 0.15 + 1e-9; y += 0.002)
      for (double z = 0.22; z <= 0.24 + 1e-9; z += 0.002) points.emplace_back(x, y, z);
  return points;
}

/// The back wall's points (y = 0.12, x -0.2..0.2, z 0..0.22), as back_wall.pcd holds them.
std::vector<Eigen::Vector3d> wall_points() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 80; ++i)
    for (int k = 0; k <= 44; ++k) points.emplace_back(-0.2 + 0.005 * i, 0.12, 0.005 * k);
  return points;
}

/// Per returned bottle grasp, how many of `points` lie inside the hand.
std::vector<int> inside_per_grasp(const nlohmann::json& result,
                                  const std::vector<Eigen::Vector3d>& points) {
  const HandModel hand = HandModel::barrett();
  std::vector<int> counts;
  for (const auto& grasp : result["objects"][0]["grasps"])
    counts.push_back(
        points_inside_hand(hand, grasp_pose(grasp), grasp_joints(grasp, hand), points, 0.0));
  return counts;
}

int most(const std::vector<int>& counts) {
  int m = 0;
  for (int c : counts) m = std::max(m, c);
  return m;
}

/// How many of the bottle's grasps come from behind the wall (the hand moving along -y) and
/// from above the board (moving down).
std::pair<int, int> from_behind_and_from_above(const nlohmann::json& result) {
  std::pair<int, int> counts{0, 0};
  for (const auto& grasp : result["objects"][0]["grasps"]) {
    counts.first += grasp["approach"][1].get<double>() < -0.5;
    counts.second += grasp["approach"][2].get<double>() < -0.5;
  }
  return counts;
}

TEST(SceneObstacles, NoBottleGraspOfTheExampleComesThroughTheShelfBoardOrTheWallCloud) {
  const nlohmann::json result = plan_json(kExample);
  ASSERT_EQ(result["objects"].size(), 1u) << "obstacles are not objects: nothing plans them";
  ASSERT_FALSE(result["objects"][0]["grasps"].empty()) << "the bottle is still grasped";
  // The hand's way in (start pose 8 cm off the bottle, then the approach) crosses the wall
  // from behind and the board from above: none of those is returned.
  EXPECT_EQ(from_behind_and_from_above(result), std::make_pair(0, 0));
  EXPECT_EQ(most(inside_per_grasp(result, board_volume())), 0);
  EXPECT_EQ(most(inside_per_grasp(result, wall_points())), 0);
  for (const auto& grasp : result["objects"][0]["grasps"])
    EXPECT_TRUE(grasp.contains("clearance_m")) << "grasps planned against obstacles report it";
}

TEST(SceneObstacles, WithoutTheEntryTheBottleIsGraspedFromBehindTheWallAndFromAbove) {
  // What the entry is for: the same scene without it (19 and 32 of 63 grasps when measured).
  const nlohmann::json result = plan_json(example_with("no_obstacles.json", nullptr));
  const auto [behind, above] = from_behind_and_from_above(result);
  EXPECT_GT(behind, 0);
  EXPECT_GT(above, 0);
  for (const auto& grasp : result["objects"][0]["grasps"])
    EXPECT_FALSE(grasp.contains("clearance_m")) << "nothing to avoid: the JSON is unchanged";
}

TEST(SceneObstacles, WithoutTheEntryThePlanIsTheSceneWithoutObstaclesExactly) {
  const std::filesystem::path bottle =
      primgrasp::testing::source_dir() / "examples" / "scenes" / "bottle.json";
  const auto a = run_cli("plan '" + bottle.string() + "' --json");
  const auto b = run_cli("plan '" + example_with("bottle.json", nullptr).string() + "' --json");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  nlohmann::json ja = nlohmann::json::parse(a.out)["objects"];
  nlohmann::json jb = nlohmann::json::parse(b.out)["objects"];
  for (auto* j : {&ja, &jb})
    for (auto& o : *j) o.erase("planning_ms");  // wall-clock time, never compared
  EXPECT_TRUE(ja == jb) << "the grasps of the same scene differ";
}

/// The one-line error of planning the example with `obstacles` as its entry.
std::string error_of(const std::string& name, const nlohmann::json& obstacles) {
  const auto run = run_cli("plan '" + example_with(name, obstacles).string() + "' --json");
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_TRUE(run.out.empty()) << "no half-written output";
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  return run.err;
}

TEST(SceneObstacles, AMissingCloudFileIsAOneLineErrorNamingTheEntry) {
  const std::string err =
      error_of("missing_cloud.json", nlohmann::json::parse(R"([{ "cloud": "nowhere.pcd" }])"));
  EXPECT_THAT(err, HasSubstr("obstacles[0].cloud: "));
  EXPECT_THAT(err, HasSubstr("nowhere.pcd: no such file"));
}

TEST(SceneObstacles, AnEntryOfNoKnownKindIsAOneLineErrorSayingWhatItNeeds) {
  const std::string err = error_of(
      "unknown_kind.json",
      nlohmann::json::parse(R"([{ "type": "box", "center": [0, 0, 1], "size": [1, 1, 1] }])"));
  EXPECT_THAT(err, HasSubstr("obstacles[0]: needs a cloud file, primitives or a mesh"));
}

TEST(SceneObstacles, ACloudAndABodyInOneEntryAreRefused) {
  const std::string err =
      error_of("both.json", nlohmann::json::parse(R"([{ "name": "x", "cloud": "back_wall.pcd",
        "primitives": [ { "type": "sphere", "center": [0, 0, 1], "radius": 0.1 } ] }])"));
  EXPECT_THAT(err, HasSubstr("obstacles[0]: a cloud or a body (primitives, mesh), not both"));
}

TEST(SceneObstacles, ABadBodyFieldIsReportedWithItsPathInTheEntry) {
  const std::string err =
      error_of("bad_radius.json", nlohmann::json::parse(R"([{ "name": "ball", "primitives": [
        { "type": "sphere", "center": [0, 0, 1], "radius": -0.1 } ] }])"));
  EXPECT_THAT(err, HasSubstr("obstacles[0].primitives[0].radius: must be positive"));
}

TEST(SceneObstacles, ObstaclesThatAreNotAnArrayAreRefused) {
  const std::string err = error_of("not_array.json", nlohmann::json::parse(R"({ "cloud": "a" })"));
  EXPECT_THAT(err, HasSubstr("obstacles: must be an array of obstacles"));
}

}  // namespace
