// primgrasp plan --lift end to end: each returned grasp's physics outcome in the JSON and the
// table; one line and exit status 2 for a missing truth file and a cloud without one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>

#include "support/run_cli.hpp"

namespace {

using primgrasp::testing::run_cli;
using ::testing::HasSubstr;

const std::string kSource = PRIMGRASP_TEST_SOURCE_DIR;
const std::string kCan = kSource + "/examples/scenes/can.json";
const std::string kCloud = kSource + "/examples/clouds/bottle.pcd";

TEST(CliPlanLift, JsonGivesEveryGraspItsLiftOutcome) {
  const auto run = run_cli("plan '" + kCan + "' --lift --top-k 2 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const auto& grasps = j.at("objects").at(0).at("grasps");
  ASSERT_EQ(grasps.size(), 2u);
  const std::set<std::string> stages{"held", "approach", "table", "closing",
                                     "lift", "hold",     "shake"};
  for (const auto& g : grasps) {
    const auto& lift = g.at("lift");
    EXPECT_TRUE(stages.count(lift.at("stage").get<std::string>()));
    EXPECT_EQ(lift.at("held").get<bool>(), lift.at("stage") == "held");
    EXPECT_GE(lift.at("slip_m").get<double>(), 0.0);
    EXPECT_GT(lift.at("simulated_time").get<double>(), 0.0);
  }
  // The planner's best grasp of the can (a centred wrap) holds.
  EXPECT_EQ(grasps.at(0).at("lift").at("stage"), "held");
  EXPECT_FALSE(grasps.at(0).at("lift").at("contacts").empty());
}

TEST(CliPlanLift, TableHasTheLiftColumns) {
  const auto run = run_cli("plan '" + kCan + "' --lift --top-k 1");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("lift"));
  EXPECT_THAT(run.out, HasSubstr("slip (m)"));
  EXPECT_THAT(run.out, HasSubstr("held"));
}

TEST(CliPlanLift, WithoutLiftTheJsonHasNoLift) {
  const auto run = run_cli("plan '" + kCan + "' --top-k 1 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_FALSE(
      nlohmann::json::parse(run.out).at("objects").at(0).at("grasps").at(0).contains("lift"));
}

TEST(CliPlanLift, MissingTruthFileIsOneLineAndStatusTwo) {
  const auto run = run_cli("plan '" + kCan + "' --lift --truth /nonexistent/truth.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "primgrasp: --truth: /nonexistent/truth.json: no such file\n");
  EXPECT_TRUE(run.out.empty());
}

TEST(CliPlanLift, CloudWithoutTruthIsOneLineAndStatusTwo) {
  const auto run = run_cli("plan '" + kCloud + "' --lift");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("primgrasp: --lift: a cloud has no true objects to lift: give "
                                 "--truth SCENE_OR_MESH"));
  EXPECT_TRUE(run.out.empty());
}

TEST(CliPlanLift, TruthWithoutLiftIsOneLineAndStatusTwo) {
  const auto run = run_cli("plan '" + kCan + "' --truth '" + kCan + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "primgrasp: --truth: only with --lift\n");
}

TEST(CliPlanLift, BadSolverOptionsAreOneLineAndStatusTwo) {
  const std::pair<const char*, const char*> cases[] = {
      {"--solver-iterations 0", "primgrasp: --solver-iterations: must be 1 to 1000, got 0\n"},
      {"--solver-iterations 2000000000",
       "primgrasp: --solver-iterations: must be 1 to 1000, got 2000000000\n"},
      {"--solver-residual -1", "primgrasp: --solver-residual: must be a number >= 0, got -1\n"},
      {"--time-step 0", "primgrasp: --time-step: must be a step in ms from 0.05 to 10, got 0\n"},
      {"--time-step 1e-9",
       "primgrasp: --time-step: must be a step in ms from 0.05 to 10, got 1e-09\n"},
      {"--time-step 20", "primgrasp: --time-step: must be a step in ms from 0.05 to 10, got 20\n"},
  };
  for (const auto& [option, error] : cases) {
    const auto run = run_cli("plan '" + kCan + "' --lift --top-k 1 " + option);
    EXPECT_EQ(run.status, 2) << option;
    EXPECT_EQ(run.err, error);
    EXPECT_TRUE(run.out.empty()) << option;
  }
}

TEST(CliPlanLift, SolverOptionsWithoutLiftOrVerifyAreOneLineAndStatusTwo) {
  const auto run = run_cli("plan '" + kCan + "' --top-k 1 --solver-iterations 40");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err,
            "primgrasp: --solver-iterations, --solver-residual, --time-step: only with --lift or "
            "--verify\n");
}

TEST(CliPlanLift, SolverOptionsReachTheCheckAndTheDefaultsChangeNothing) {
  const std::string plan = "plan '" + kCan + "' --lift --top-k 2 --json";
  const auto plain = run_cli(plan);
  ASSERT_EQ(plain.status, 0) << plain.err;
  // LiftRequest's defaults, given explicitly.
  const auto as_default =
      run_cli(plan + " --solver-iterations 40 --time-step 1 --solver-residual 0");
  ASSERT_EQ(as_default.status, 0) << as_default.err;
  const auto lifts = [](const std::string& out) {
    const nlohmann::json plan = nlohmann::json::parse(out);
    nlohmann::json all = nlohmann::json::array();
    for (const auto& g : plan.at("objects").at(0).at("grasps")) all.push_back(g.at("lift"));
    return all;
  };
  ASSERT_EQ(lifts(plain.out).size(), 2u);
  EXPECT_EQ(lifts(as_default.out), lifts(plain.out));
  // One solver iteration a step at a 5 ms step resolves the grip differently: the slips move.
  const auto coarse = run_cli(plan + " --solver-iterations 1 --time-step 5");
  ASSERT_EQ(coarse.status, 0) << coarse.err;
  EXPECT_NE(lifts(coarse.out), lifts(plain.out));
}

}  // namespace
