// `primgrasp extract --views` and `plan --views` on the bundled three-view manifest
// (examples/clouds/two_objects_views: a can and a ball, rendered by the virtual camera).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace primgrasp::testing {
namespace {

using ::testing::HasSubstr;

std::string manifest() {
  return "'" + (source_dir() / "examples/clouds/two_objects_views/views.json").string() + "'";
}

TEST(CliViews, ExtractTracksBothObjectsInTheWorldFrame) {
  const CliRun run = run_cli("extract --views " + manifest() + " --json --seed 3");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["views"], 3);
  ASSERT_EQ(json["objects"].size(), 2u);
  for (const auto& object : json["objects"]) {
    ASSERT_FALSE(object["primitives"].empty());
    // Both objects stand on the scene's table (z = 0 up): their centroids are above it.
    EXPECT_GT(object["centroid"][2].get<double>(), 0.0);
  }
}

TEST(CliViews, PlanGivesForceClosureGraspsForTrackedObjects) {
  const CliRun run = run_cli("plan --views " + manifest() + " --json --top-k 2");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  ASSERT_FALSE(json["objects"].empty());
  for (const auto& object : json["objects"]) {
    ASSERT_FALSE(object["grasps"].empty()) << object["name"];
    EXPECT_TRUE(object["grasps"][0]["quality"]["force_closure"].get<bool>());
  }
}

TEST(CliViews, RobustPlanScoresTheGraspsOnTheFiltersParticles) {
  // With --views the perturbed models are the particle filter's particles; --pose-sigma sets
  // the spread by hand instead. Either way every returned grasp has its robust scores.
  for (const std::string& extra : {std::string(), std::string(" --pose-sigma 5,2")}) {
    const CliRun run =
        run_cli("plan --views " + manifest() + " --json --top-k 2 --robust 4" + extra);
    ASSERT_EQ(run.status, 0) << run.err;
    const auto json = nlohmann::json::parse(run.out);
    ASSERT_FALSE(json["objects"].empty());
    for (const auto& object : json["objects"]) {
      EXPECT_EQ(object["robust_source"], extra.empty() ? "particles" : "pose_sigma") << extra;
      ASSERT_FALSE(object["grasps"].empty()) << object["name"];
      EXPECT_TRUE(object["grasps"][0].contains("p_force_closure")) << object["name"];
    }
  }
}

TEST(CliViews, MissingManifestIsOneLineAndStatusTwo) {
  const CliRun run = run_cli("extract --views /nonexistent/views.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("/nonexistent/views.json"));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1);
}

TEST(CliViews, CloudAndViewsTogetherIsAUsageError) {
  const CliRun run = run_cli("extract some.pcd --views " + manifest());
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("excludes"));
}

}  // namespace
}  // namespace primgrasp::testing
