// plan() with a hand other than the Barrett: the parallel-jaw gripper, whose one pre-grasp
// (pinch) executes every candidate and the heuristic, and whose opening closes downwards.
#include <gtest/gtest.h>

#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>

#include "support/example_scenes.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/gripper.hpp"
#include "support/planned_grasp_joints.hpp"

namespace primgrasp {
namespace {

using testing::gripper;

TEST(PlanOtherHand, TheGripperGraspsBoxCanAndBottleWithItsPinch) {
  PlanRequest request;
  request.method = PlanMethod::Both;
  for (const std::string file : {"box.json", "can.json", "bottle.json"}) {
    const Scene scene = testing::example_scene(file);
    const PlanResult result = plan(scene, gripper(), request);
    ASSERT_EQ(result.objects.size(), scene.objects.size());
    const ObjectPlan& planned = result.objects.front();
    EXPECT_GT(planned.force_closure, 0u) << file;
    ASSERT_FALSE(planned.grasps.empty()) << file;
    EXPECT_TRUE(planned.heuristic.has_value()) << file << ": " << planned.heuristic_failure;
    for (const PlannedGrasp& grasp : planned.grasps) {
      EXPECT_EQ(grasp.pregrasp, Pregrasp::Pinch) << file << " " << grasp.label;
      // Planner grasps are kept for force closure; the heuristic's is reported either way.
      if (grasp.method == GraspMethod::Planner) {
        EXPECT_TRUE(grasp.quality.force_closure) << file << " " << grasp.label;
      }
      // The jaws closed from their 85 mm opening onto the object, without entering it.
      ASSERT_EQ(grasp.dofs.size(), 1u);
      EXPECT_LT(grasp.dofs.front().second, 0.085) << file << " " << grasp.label;
      EXPECT_LT(testing::deepest_penetration(scene.objects.front(), gripper(), grasp.pose,
                                             testing::joints_of(grasp, gripper())),
                3e-4)
          << file << " " << grasp.label;
    }
  }
}

TEST(PlanOtherHand, CandidatesCarryThePregraspTheHandExecutes) {
  // The same candidates as for the Barrett (the size gate aside: the gripper's open span is
  // smaller), each with the gripper's pinch.
  const Scene scene = testing::example_scene("box.json");
  const std::vector<GraspCandidate> barrett =
      plan_candidates(scene.objects.front(), scene, testing::barrett());
  const std::vector<GraspCandidate> gripped =
      plan_candidates(scene.objects.front(), scene, gripper());
  ASSERT_FALSE(gripped.empty());
  bool barrett_has_cylindrical = false;
  for (const GraspCandidate& c : barrett)
    barrett_has_cylindrical |= c.pregrasp == Pregrasp::Cylindrical;
  EXPECT_TRUE(barrett_has_cylindrical);
  for (const GraspCandidate& c : gripped) EXPECT_EQ(c.pregrasp, Pregrasp::Pinch);
}

}  // namespace
}  // namespace primgrasp
