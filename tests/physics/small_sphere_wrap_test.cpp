// The planner's wraps of a small ball (CandidateRequest::small_sphere_wrap_radius, set by
// plan()): the check, at its default solver, holds them where the spherical fingertip grasps
// let the ball sag out (converged, the best of those holds too: PhysicsConvergence.Massage*).
#include <gtest/gtest.h>

#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/planner/plan.hpp>
#include <vector>

#include "support/example_scenes.hpp"

namespace primgrasp {
namespace {

struct HeldByPregrasp {
  int spherical = 0;
  int spherical_held = 0;
  int cylindrical = 0;
  int cylindrical_held = 0;
  bool best_spherical_held = false;
  bool best_cylindrical_held = false;
};

// The example massage ball (a sphere of r 35 mm, rubber, 50 g): the planner's spherical grasps
// rank first by epsilon (three fingertips at its equator, 0.40) and its wraps after them
// (0.14). Top 20 keeps both kinds: 8 of each in their rolls.
TEST(SmallSphereWrap, WrapsOfTheMassageBallAreHeldWhereItsSphericalFingertipGraspsSlip) {
  const Scene scene = testing::example_scene("massage_ball.json");
  const HandModel hand = HandModel::barrett();
  PlanRequest request;
  request.top_k = 20;
  const std::vector<PlannedGrasp> grasps = plan(scene, hand, request).objects.at(0).grasps;
  const std::vector<LiftResult> lifts = check_grasps(scene, hand, grasps, LiftRequest{}, 0);

  HeldByPregrasp count;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const bool spherical = grasps[i].pregrasp == Pregrasp::Spherical;
    if (spherical && count.spherical == 0) count.best_spherical_held = lifts[i].held;
    if (!spherical && count.cylindrical == 0) count.best_cylindrical_held = lifts[i].held;
    (spherical ? count.spherical : count.cylindrical) += 1;
    if (lifts[i].held) (spherical ? count.spherical_held : count.cylindrical_held) += 1;
  }
  ASSERT_GE(count.cylindrical, 4) << "the wraps are among the planner's grasps";
  ASSERT_GE(count.spherical, 4);
  EXPECT_EQ(grasps.front().pregrasp, Pregrasp::Spherical) << "epsilon ranks the fingertips first";
  EXPECT_TRUE(count.best_cylindrical_held);
  EXPECT_FALSE(count.best_spherical_held);
  // Verdicts near an edge flip with a micrometre (physics/README.md, "Convergence"): the
  // claim is the split, each kind held at most / at least three quarters of the time.
  EXPECT_GE(4 * count.cylindrical_held, 3 * count.cylindrical);
  EXPECT_LE(4 * count.spherical_held, count.spherical);
}

}  // namespace
}  // namespace primgrasp
