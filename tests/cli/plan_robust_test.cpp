// primgrasp plan --robust and --pose-sigma (issue 18): the robust fields in the JSON and the
// tables, and one line with exit status 2 on bad input (the same JSON at one and two threads:
// CliPlan.OneAndTwoThreadsGiveTheSameJson).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "support/run_cli.hpp"

namespace {

using primgrasp::testing::run_cli;
using ::testing::HasSubstr;

const std::string kSource = PRIMGRASP_TEST_SOURCE_DIR;
const std::string kBottle = "'" + kSource + "/examples/scenes/bottle.json'";

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliPlanRobust, JsonGainsTheRobustScoresOfEveryGrasp) {
  const auto run = run_cli("plan " + kBottle + " --json --top-k 3 --robust 4");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  const auto& grasps = json["objects"][0]["grasps"];
  ASSERT_FALSE(grasps.empty());
  for (const auto& g : grasps) {
    ASSERT_TRUE(g.contains("p_force_closure")) << g.dump();
    EXPECT_GE(g["p_force_closure"].get<double>(), 0.0);
    EXPECT_LE(g["p_force_closure"].get<double>(), 1.0);
    EXPECT_GE(g["epsilon_q25"].get<double>(), 0.0);
    // The sequential test stops once the shortlist's bar is certain: 3 of 4 samples at least.
    EXPECT_GE(g["robust_samples"].get<int>(), 3);
    EXPECT_LE(g["robust_samples"].get<int>(), 4);
    EXPECT_TRUE(g["robust_shortlisted"].is_boolean());
  }
  // A scene file's perturbed models come from the pose sigma.
  EXPECT_EQ(json["objects"][0]["robust_source"], "pose_sigma");
  // A nominal plan has none of them (its JSON is as before).
  const auto nominal = run_cli("plan " + kBottle + " --json --top-k 3");
  ASSERT_EQ(nominal.status, 0) << nominal.err;
  const auto nominal_json = nlohmann::json::parse(nominal.out);
  EXPECT_FALSE(nominal_json["objects"][0]["grasps"][0].contains("p_force_closure"));
  EXPECT_FALSE(nominal_json["objects"][0].contains("robust_source"));
}

TEST(CliPlanRobust, ACloudsSpreadComesFromTheFitAndTheJsonSaysSoUnlessPoseSigmaSetsIt) {
  // One cloud: the perturbed models' pose and size spread is the fit's (its residuals, a few
  // mm at most), written with the source; --pose-sigma sets it by hand (no size spread).
  const std::string cloud = "'" + kSource + "/examples/clouds/bottle.pcd'";
  for (const char* command : {"plan", "compare"}) {
    const auto fit = run_cli(std::string(command) + " " + cloud + " --json --top-k 2 --robust 4");
    ASSERT_EQ(fit.status, 0) << fit.err;
    const auto object = nlohmann::json::parse(fit.out)["objects"][0];
    EXPECT_EQ(object["robust_source"], "fit") << command;
    const auto& spread = object["robust_spread"];
    const double size = spread["size_sigma"].get<double>();
    EXPECT_GT(size, 0.0) << command;
    EXPECT_LT(size, 0.005) << command;
    EXPECT_EQ(spread["position_sigma"][0].get<double>(), size) << command;
    EXPECT_GT(spread["angle_sigma"].get<double>(), 0.0) << command;
    const auto by_hand = run_cli(std::string(command) + " " + cloud +
                                 " --json --top-k 2 --robust 4 --pose-sigma 5,2");
    ASSERT_EQ(by_hand.status, 0) << by_hand.err;
    const auto hand_object = nlohmann::json::parse(by_hand.out)["objects"][0];
    EXPECT_EQ(hand_object["robust_source"], "pose_sigma") << command;
    EXPECT_EQ(hand_object["robust_spread"]["position_sigma"][2].get<double>(), 0.005) << command;
    EXPECT_EQ(hand_object["robust_spread"]["size_sigma"].get<double>(), 0.0) << command;
  }
}

TEST(CliPlanRobust, RobustWithoutANumberTakesSixteenSamples) {
  const auto run = run_cli("plan " + kBottle + " --json --top-k 1 --robust --pose-sigma 2,1");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  // 16 models: Wald's stop needs 6 of them without a failure to shortlist a grasp (more
  // than 4 models would allow).
  EXPECT_GE(json["objects"][0]["grasps"][0]["robust_samples"].get<int>(), 6);
  EXPECT_LE(json["objects"][0]["grasps"][0]["robust_samples"].get<int>(), 16);
}

TEST(CliPlanRobust, TablesShowTheRobustColumns) {
  const auto plan = run_cli("plan " + kBottle + " --top-k 2 --robust 4");
  ASSERT_EQ(plan.status, 0) << plan.err;
  EXPECT_THAT(plan.out, HasSubstr("p_force_closure"));
  EXPECT_THAT(plan.out, HasSubstr("epsilon_q25"));
  const auto compare = run_cli("compare " + kBottle + " --robust 4");
  ASSERT_EQ(compare.status, 0) << compare.err;
  EXPECT_THAT(compare.out, HasSubstr("p_force_closure"));
  const auto nominal = run_cli("plan " + kBottle + " --top-k 2");
  EXPECT_THAT(nominal.out, ::testing::Not(HasSubstr("p_force_closure")));
}

void expect_one_line_error(const std::string& args, const std::string& message) {
  const auto run = run_cli(args);
  EXPECT_EQ(run.status, 2) << args;
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_EQ(run.err, "primgrasp: " + message + "\n") << args;
  EXPECT_EQ(run.out, "");
}

TEST(CliPlanRobustErrors, BadRobustOrPoseSigmaIsOneLineWithExitStatus2) {
  expect_one_line_error("plan " + kBottle + " --robust 0",
                        "--robust: must be within [1, 4096], got 0");
  expect_one_line_error("plan " + kBottle + " --robust --pose-sigma -1,2",
                        "--pose-sigma: MM must be finite and >= 0, got -1");
  expect_one_line_error("plan " + kBottle + " --robust --pose-sigma 5",
                        "--pose-sigma: must be MM,DEG (two numbers >= 0, e.g. 5,2), got '5'");
  expect_one_line_error("compare " + kBottle + " --robust 4 --pose-sigma 5,x",
                        "--pose-sigma: must be MM,DEG (two numbers >= 0, e.g. 5,2), got '5,x'");
  expect_one_line_error("plan " + kBottle + " --pose-sigma 5,2",
                        "--pose-sigma: needs --robust (the spread of the robust ranking)");
}

}  // namespace
