// primgrasp plan --verify and trial --verify end to end: the verified choice in the JSON and
// the table, consistent with its held counts; one line and exit status 2 for bad counts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace {

using primgrasp::testing::run_cli;
using ::testing::HasSubstr;

const std::string kSource = PRIMGRASP_TEST_SOURCE_DIR;
const std::string kCan = kSource + "/examples/scenes/can.json";

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

/// The chosen rank (1-based) is the first candidate with the most held samples.
void expect_first_most_held(const nlohmann::json& held, int rank) {
  ASSERT_FALSE(held.empty());
  const std::vector<int> counts = held.get<std::vector<int>>();
  const auto best = std::max_element(counts.begin(), counts.end());  // the first of the maxima
  EXPECT_EQ(rank, static_cast<int>(best - counts.begin()) + 1);
}

TEST(CliPlanVerify, JsonNamesTheFirstGraspHeldMostOftenAndKeepsTheRanking) {
  const auto verified =
      run_cli("plan '" + kCan + "' --top-k 3 --verify 2 --verify-samples 2 --json");
  const auto plain = run_cli("plan '" + kCan + "' --top-k 3 --json");
  ASSERT_EQ(verified.status, 0) << verified.err;
  ASSERT_EQ(plain.status, 0) << plain.err;
  const nlohmann::json j = nlohmann::json::parse(verified.out);
  const nlohmann::json& v = j.at("objects").at(0).at("verified");
  EXPECT_EQ(v.at("samples"), 2);
  ASSERT_EQ(v.at("held").size(), 2u) << "the first K = 2 of 3 grasps";
  for (const auto& h : v.at("held")) EXPECT_LE(h.get<int>(), 2);
  expect_first_most_held(v.at("held"), v.at("rank").get<int>());
  EXPECT_EQ(j.at("objects").at(0).at("grasps"),
            nlohmann::json::parse(plain.out).at("objects").at(0).at("grasps"))
      << "--verify names a grasp; it does not reorder them";
}

TEST(CliPlanVerify, TextEndsWithTheVerifiedLine) {
  const auto run = run_cli("plan '" + kCan + "' --top-k 2 --verify 1 --verify-samples 1");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("can: verified: rank 1 (held "));
}

TEST(CliPlanVerify, NonPositiveCountsAreOneLineExit2) {
  for (const auto& [flags, message] :
       {std::pair<std::string, std::string>{"--verify 0", "--verify: must be >= 1, got 0"},
        {"--verify --verify-samples 0", "--verify-samples: must be >= 1, got 0"}}) {
    for (const std::string& command : {"plan '" + kCan + "' ", "trial '" + kCan + "' "}) {
      const auto run = run_cli(command + flags);
      EXPECT_EQ(run.status, 2) << command << flags;
      EXPECT_THAT(run.err, HasSubstr(message));
      EXPECT_EQ(lines(run.err), 1) << run.err;
    }
  }
}

TEST(CliTrialVerify, ThirdColumnAndJsonAgreeWithTheVerifiedChoice) {
  const std::filesystem::path file =
      primgrasp::testing::scratch_dir("trial_verify_cli") / "can.json";
  std::ofstream(file) << R"({ "frame": "table", "table": { "normal": [0, 0, 1], "offset": 0 },
    "objects": [ { "name": "can", "mass": 0.35, "material": "metal",
        "primitives": [ { "type": "cylinder", "center": [0, 0, 0.0505], "axis": [0, 0, 1],
                          "radius": 0.033, "height": 0.101 } ] } ] })";
  const std::string json = (file.parent_path() / "trials.json").string();
  const auto run = run_cli("trial '" + file.string() +
                           "' --trials 1 --verify 2 --verify-samples 1 -o '" + json + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("held: planner+verify"));
  EXPECT_THAT(run.out, HasSubstr("planner+verify pre-grasp"));
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("verify").at("candidates"), 2);
  const nlohmann::json& object = j.at("objects").at(0);
  const nlohmann::json& trial = object.at("runs").at(0);
  const nlohmann::json& v = trial.at("planner_verify");
  ASSERT_FALSE(v.at("grasp").is_null()) << v;
  expect_first_most_held(v.at("candidates_held"), v.at("rank").get<int>());
  EXPECT_EQ(object.at("held").at("planner_verify").get<int>(),
            v.at("lift").at("held").get<bool>() ? 1 : 0);
  if (v.at("rank") == 1) {
    EXPECT_EQ(v.at("lift"), trial.at("planner").at("lift"))
        << "the planner's best grasp under the planner's error: the planner's outcome";
  }
}

}  // namespace
