// The tables of `primgrasp plan` and `compare` for people: each grasp's roll beside its
// approach, epsilon without rounding noise, and a reason in words when an object has no grasp
// (in the table and in the JSON).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_cli.hpp"

namespace {

using primgrasp::testing::run_cli;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSource = PRIMGRASP_TEST_SOURCE_DIR;

/// The rows of the grasp table (lines starting with a rank).
std::vector<std::string> grasp_rows(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream lines(text);
  std::string line;
  const std::regex row("^ *[0-9]+  (planner|heuristic) .*");
  while (std::getline(lines, line))
    if (std::regex_match(line, row)) rows.push_back(line);
  return rows;
}

/// A scene whose one object (a 1 m ball) is wider than the open Barrett hand (0.31 m).
std::string huge_ball_scene() {
  const std::string file = ::testing::TempDir() + "primgrasp_huge_ball.json";
  std::ofstream(file) << R"({"frame": "table", "table": {"normal": [0, 0, 1], "offset": 0},
    "objects": [{"name": "huge_ball", "mass": 1.0, "material": "rubber",
                 "primitives": [{"type": "sphere", "center": [0, 0, 0.5], "radius": 0.5}]}]})";
  return file;
}

TEST(CliPlanText, GraspsOfOneApproachDifferingByRollPrintDifferentRows) {
  // The cracker box's side grasps come in pairs flipped about the approach (box_face_flips).
  const auto run = run_cli("plan '" + kSource + "/examples/scenes/cracker_box.json'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("roll (deg)"));
  const std::vector<std::string> rows = grasp_rows(run.out);
  ASSERT_GE(rows.size(), 4u);
  std::set<std::string> without_rank;
  for (const std::string& row : rows) without_rank.insert(row.substr(row.find("  ") + 2));
  EXPECT_EQ(without_rank.size(), rows.size()) << run.out;
  EXPECT_THAT(run.out, Not(HasSubstr(" -0.0 ")));
  EXPECT_THAT(run.out, HasSubstr(" 180.0 "));
}

TEST(CliPlanText, NoEpsilonPrintsAsRoundingNoise) {
  // An epsilon prints as "0" (no force closure), "< 1e-4", or with a non-zero digit.
  for (const char* scene : {"bottle.json", "sponge.json", "spectacle_case.json"}) {
    const auto run = run_cli("plan '" + kSource + "/examples/scenes/" + scene + "' --all");
    ASSERT_EQ(run.status, 0) << run.err;
    for (const std::string& row : grasp_rows(run.out))
      EXPECT_THAT(row, Not(HasSubstr(" 0.0000 "))) << scene;
  }
}

TEST(CliPlanText, AnObjectWiderThanTheHandSaysWhyInTheTableAndTheJson) {
  const std::string scene = huge_ball_scene();
  const auto text = run_cli("plan '" + scene + "'");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("huge_ball: 0 candidates"));
  EXPECT_THAT(text.out, HasSubstr("no grasp: no candidate fits the hand's span (every primitive "
                                  "is wider than the open hand's 0.3"));
  const auto json = run_cli("plan '" + scene + "' --json");
  ASSERT_EQ(json.status, 0) << json.err;
  const auto object = nlohmann::json::parse(json.out)["objects"][0];
  EXPECT_TRUE(object["grasps"].empty());
  EXPECT_THAT(object["no_grasp_reason"].get<std::string>(),
              ::testing::StartsWith("no candidate fits the hand's span"));
  const auto both = run_cli("compare '" + scene + "' --json");
  ASSERT_EQ(both.status, 0) << both.err;
  const auto row = nlohmann::json::parse(both.out)["objects"][0];
  EXPECT_TRUE(row["planner_best"].is_null());
  EXPECT_THAT(row["planner_failure"].get<std::string>(),
              ::testing::StartsWith("no candidate fits the hand's span"));
}

TEST(CliPlanText, EveryResultJsonNamesItsFrame) {
  const auto scene = run_cli("plan '" + kSource + "/examples/scenes/bottle.json' --json");
  const auto cloud = run_cli("plan '" + kSource + "/examples/clouds/bottle.pcd' --json");
  const auto compare = run_cli("compare '" + kSource + "/examples/scenes/bottle.json' --json");
  ASSERT_EQ(scene.status, 0) << scene.err;
  ASSERT_EQ(cloud.status, 0) << cloud.err;
  ASSERT_EQ(compare.status, 0) << compare.err;
  EXPECT_EQ(nlohmann::json::parse(scene.out)["frame"], "table");
  EXPECT_EQ(nlohmann::json::parse(cloud.out)["frame"], "camera");
  EXPECT_EQ(nlohmann::json::parse(compare.out)["frame"], "table");
  const auto grasp = nlohmann::json::parse(scene.out)["objects"][0]["grasps"][0];
  EXPECT_EQ(grasp["id"], "bottle/1");
  for (const char* pose : {"pose", "tcp_pose", "flange_pose"})
    EXPECT_EQ(grasp[pose]["orientation"].size(), 4u) << pose;
}

}  // namespace
