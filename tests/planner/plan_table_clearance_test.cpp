// PlanRequest::table_clearance: the planner's grasps keep a clearance from the table that the
// robot's positioning error cannot take up, and the heuristic's grasp is the thesis's as before.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>

#include "support/example_scenes.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/hand_above_table.hpp"
#include "support/planned_grasp_joints.hpp"

namespace primgrasp {
namespace {

using testing::barrett;
using testing::example_scene;
using testing::joints_of;
using testing::lowest_above_table;

/// The lowest height above the table of the hand of any planner grasp of the plan; +inf
/// without one.
double lowest_planner_hand(const ObjectPlan& plan, const Table& table) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const PlannedGrasp& g : plan.grasps)
    if (g.method == GraspMethod::Planner)
      lowest =
          std::min(lowest, lowest_above_table(table, barrett(), g.pose, joints_of(g, barrett())));
  return lowest;
}

std::size_t planner_grasps(const ObjectPlan& plan) {
  return static_cast<std::size_t>(
      std::count_if(plan.grasps.begin(), plan.grasps.end(),
                    [](const PlannedGrasp& g) { return g.method == GraspMethod::Planner; }));
}

PlanRequest with_clearance(double clearance) {
  PlanRequest request;
  request.method = PlanMethod::Both;
  request.table_clearance = clearance;
  return request;
}

// The thesis's low objects lying on the table, and the small ball whose fingertips met the
// table: every returned planner grasp keeps the clearance. The hand's surface is sampled 2 mm
// apart (its points lie on the surface, never below it), and a link touches the raised table
// within the contact band (0.2 mm): 0.5 mm covers both.
TEST(TableClearance, EveryPlannerGraspOfALowObjectKeepsTheClearanceFromTheTable) {
  for (const std::string file :
       {"spectacle_case.json", "sponge.json", "creme_tube.json", "massage_ball.json"}) {
    const Scene scene = example_scene(file);
    for (const double clearance : {0.005, 0.01}) {
      const ObjectPlan plan =
          primgrasp::plan(scene, barrett(), with_clearance(clearance)).objects[0];
      ASSERT_GT(planner_grasps(plan), 0u) << file << " at " << clearance;
      EXPECT_GE(lowest_planner_hand(plan, *scene.table), clearance - 5e-4)
          << file << " at " << clearance << " m";
    }
  }
}

// Without the clearance the same objects get grasps whose hand comes within 10 mm of the
// table (what the rule changes): the test above would otherwise prove nothing.
TEST(TableClearance, WithoutItSomeGraspsOfTheLowObjectsComeWithinTenMillimetresOfTheTable) {
  for (const std::string file : {"spectacle_case.json", "sponge.json", "creme_tube.json"}) {
    const Scene scene = example_scene(file);
    const ObjectPlan plan = primgrasp::plan(scene, barrett(), with_clearance(0.0)).objects[0];
    ASSERT_GT(planner_grasps(plan), 0u) << file;
    EXPECT_LT(lowest_planner_hand(plan, *scene.table), 0.01) << file;
  }
}

// The heuristic is the thesis's rule: it plans against the table itself at any clearance.
TEST(TableClearance, TheHeuristicGraspIsTheSameAtAnyClearance) {
  const Scene scene = example_scene("spectacle_case.json");
  const ObjectPlan plain = plan(scene, barrett(), with_clearance(0.0)).objects[0];
  const ObjectPlan cleared = plan(scene, barrett(), with_clearance(0.01)).objects[0];
  ASSERT_TRUE(plain.heuristic && cleared.heuristic);
  EXPECT_TRUE(plain.heuristic->pose.isApprox(cleared.heuristic->pose, 1e-12));
  EXPECT_EQ(plain.heuristic->dofs, cleared.heuristic->dofs);
  EXPECT_EQ(plain.heuristic->quality.epsilon, cleared.heuristic->quality.epsilon);
}

// A clearance c plans the planner's grasps as a table raised by c does (the rule is the raised
// table, sampled and executed), whatever the normal's length.
TEST(TableClearance, IsThePlanOfTheTableRaisedByIt) {
  Scene scene = example_scene("sponge.json");
  scene.table->normal *= 2.0;  // n . x + d = 0 need not be unit
  PlanRequest request = with_clearance(0.008);
  request.method = PlanMethod::Planner;
  const ObjectPlan cleared = plan(scene, barrett(), request).objects[0];
  Scene raised = scene;
  raised.table->offset -= 0.008 * 2.0;
  request.table_clearance = 0.0;
  const ObjectPlan on_raised = plan(raised, barrett(), request).objects[0];
  ASSERT_EQ(cleared.grasps.size(), on_raised.grasps.size());
  ASSERT_FALSE(cleared.grasps.empty());
  for (std::size_t i = 0; i < cleared.grasps.size(); ++i) {
    EXPECT_EQ(cleared.grasps[i].label, on_raised.grasps[i].label) << i;
    EXPECT_TRUE(cleared.grasps[i].pose.isApprox(on_raised.grasps[i].pose, 1e-12)) << i;
  }
}

TEST(TableClearance, ANegativeOrNonFiniteClearanceIsRefusedNamingTheField) {
  for (const double bad : {-0.001, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    PlanRequest request;
    request.table_clearance = bad;
    try {
      validate(request);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), ::testing::StartsWith(
                                "PlanRequest.table_clearance: must be finite and >= 0, got "));
    }
  }
}

}  // namespace
}  // namespace primgrasp
