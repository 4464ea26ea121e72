// primgrasp plan --table-clearance: the planner's grasps of a low object close higher above
// the table, and a bad value is one line with exit status 2.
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
const std::string kSpectacleCase = "'" + kSource + "/examples/scenes/spectacle_case.json'";

/// The lowest palm height (m, the table is z = 0) of the plan's planner grasps.
double lowest_palm(const nlohmann::json& plan) {
  double lowest = 1e9;
  for (const auto& g : plan["objects"][0]["grasps"])
    if (g["method"] == "planner") lowest = std::min(lowest, g["pose"]["position"][2].get<double>());
  return lowest;
}

// The case lies on the table: its top grasps close with the fingertips just above it. With a
// 10 mm clearance every planner grasp's palm stays higher than the lowest of the plain plan.
TEST(CliPlanTableClearance, LiftsTheGraspsOfALyingCaseClearOfTheTable) {
  const auto plain = run_cli("plan " + kSpectacleCase + " --json");
  const auto cleared = run_cli("plan " + kSpectacleCase + " --json --table-clearance 10");
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_EQ(cleared.status, 0) << cleared.err;
  const double plain_palm = lowest_palm(nlohmann::json::parse(plain.out));
  const double cleared_palm = lowest_palm(nlohmann::json::parse(cleared.out));
  ASSERT_LT(plain_palm, 1.0);
  ASSERT_LT(cleared_palm, 1.0);
  EXPECT_GT(cleared_palm, plain_palm + 0.005);
}

TEST(CliPlanTableClearance, ANegativeClearanceIsOneLineExit2) {
  const auto run = run_cli("plan " + kSpectacleCase + " --table-clearance -2");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("--table-clearance: must be a length in mm >= 0, got -2"));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_TRUE(run.out.empty());
}

}  // namespace
