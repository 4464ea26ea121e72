// plan() says why an object gets no planner grasp: no candidate fits the span, every candidate
// collides at the start, no closing reaches force closure; and it reports how far each grasp
// came along its approach.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <primgrasp/planner/plan.hpp>

#include "support/example_scenes.hpp"

namespace {

using primgrasp::HandModel;
using primgrasp::PlanMethod;
using primgrasp::PlanRequest;
using primgrasp::testing::example_scene;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(PlanNoGraspReason, AnObjectWiderThanTheSpanHasNoCandidate) {
  PlanRequest request;
  request.max_span = 0.01;  // the bottle is 0.07 m across
  const auto result = primgrasp::plan(example_scene("bottle.json"), HandModel::barrett(), request);
  ASSERT_EQ(result.objects.size(), 1u);
  const auto& object = result.objects[0];
  EXPECT_TRUE(object.grasps.empty());
  EXPECT_EQ(object.candidates, 0u);
  EXPECT_EQ(object.planner_failure,
            "no candidate fits the hand's span (every primitive is wider than the open hand's "
            "0.010 m)");
}

TEST(PlanNoGraspReason, EveryCandidateStartingInsideTheObjectCollidesAtTheStart) {
  PlanRequest request;
  request.standoff = 0.0;  // every start pose on the surface: the palm box overlaps the object
  request.max_span = 0.5;
  const auto result =
      primgrasp::plan(example_scene("soccer_ball.json"), HandModel::barrett(), request);
  const auto& object = result.objects[0];
  ASSERT_GT(object.candidates, 0u);
  ASSERT_EQ(object.start_in_collision, object.candidates) << object.planner_failure;
  EXPECT_TRUE(object.grasps.empty());
  EXPECT_EQ(object.planner_failure, "every candidate (" + std::to_string(object.candidates) +
                                        ") collides at its start pose");
}

TEST(PlanNoGraspReason, FrictionlessContactsReachNoForceClosure) {
  PlanRequest request;
  request.mu = 1e-9;  // practically frictionless: the Barrett's few contacts cannot close
  request.grasp.max_backoffs = 0;
  const auto result = primgrasp::plan(example_scene("bottle.json"), HandModel::barrett(), request);
  const auto& object = result.objects[0];
  ASSERT_GT(object.executed, 0u);
  ASSERT_EQ(object.force_closure, 0u) << object.planner_failure;
  EXPECT_TRUE(object.grasps.empty());
  EXPECT_THAT(object.planner_failure, StartsWith("no closing reached force closure ("));
  EXPECT_THAT(object.planner_failure, HasSubstr("executed candidates; best epsilon 0)"));
}

TEST(PlanNoGraspReason, AnObjectWithGraspsHasNoReasonAndEachGraspItsTravel) {
  const auto result = primgrasp::plan(example_scene("can.json"), HandModel::barrett());
  const auto& object = result.objects[0];
  ASSERT_FALSE(object.grasps.empty());
  EXPECT_EQ(object.planner_failure, "");
  for (const auto& grasp : object.grasps) {
    // A grasp closes after travelling at most max_travel (0.2 m) from its start, and backs
    // off at most max_backoffs * backoff_step (0.08 m).
    EXPECT_LE(grasp.approach_travel, 0.2 + 1e-9);
    EXPECT_GE(grasp.approach_travel, -0.08 - 1e-9);
  }
}

TEST(PlanNoGraspReason, TheHeuristicAloneLeavesThePlannerReasonEmpty) {
  PlanRequest request;
  request.method = PlanMethod::Heuristic;
  request.max_span = 0.01;
  const auto result = primgrasp::plan(example_scene("bottle.json"), HandModel::barrett(), request);
  EXPECT_EQ(result.objects[0].planner_failure, "");
}

}  // namespace
