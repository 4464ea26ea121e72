// `primgrasp plan CLOUD` on real labelled clouds (../shared/data): every object perception
// reports, each its own body, gets force-closure grasps. Skipped without PRIMGRASP_DATA.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace {

using primgrasp::testing::run_cli;

// The objects of the plan JSON of `cloud` (with `flags`), after checking each has a
// force-closure grasp.
nlohmann::json planned_objects(const std::string& cloud, const std::string& flags = "") {
  const auto run = run_cli("plan '" + cloud + "' --json --threads 2 --top-k 3 " + flags);
  EXPECT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  for (const auto& object : json["objects"]) {
    bool force_closure = false;
    for (const auto& grasp : object["grasps"])
      force_closure |= grasp["quality"]["force_closure"] == true;
    EXPECT_TRUE(force_closure) << cloud << ": " << object["name"] << " has no force-closure grasp";
  }
  return json["objects"];
}

TEST(CliPlanRealClouds, CanOnATinOfTheLearnSetIsPlannedAsTwoObjects) {
  PRIMGRASP_REQUIRE_DATA(data);
  // Against its primitives and the table alone, so that both bodies have a grasp: with the
  // observed points as obstacles the tin has none, rightly (its only free approaches come down
  // through the can; ObstacleAcceptance.EveryTinGraspWithoutTheObstacleGoesThroughTheCan...).
  const auto objects =
      planned_objects((data / "mosd_learn" / "learn42.pcd").string(), "--no-cloud-obstacles");
  ASSERT_EQ(objects.size(), 2u) << "the can and the tin it stands on, each planned alone";
  for (const auto& object : objects) {
    ASSERT_EQ(object["primitives"].size(), 1u) << object["name"] << ": one body, not a fused one";
  }
}

TEST(CliPlanRealClouds, EveryBoxOfMosdTest12HasAForceClosureGrasp) {
  PRIMGRASP_REQUIRE_DATA(data);
  EXPECT_EQ(planned_objects((data / "real" / "mosd_test12_boxes.pcd").string()).size(), 3u);
}

TEST(CliPlanRealClouds, EveryCanOfMosdTest36HasAForceClosureGrasp) {
  PRIMGRASP_REQUIRE_DATA(data);
  EXPECT_EQ(planned_objects((data / "real" / "mosd_test36_cylinders.pcd").string()).size(), 3u);
}

}  // namespace
