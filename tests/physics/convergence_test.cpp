// The physics check's outcome must not hang on its solver's accuracy: the trial's executed
// grasps (tests/physics/data/trial_grasps.json) replayed at the default settings and at twice
// the solver iterations with half the time step should keep their outcome (held or not).
#include <gtest/gtest.h>

#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/planner/plan.hpp>

#include "support/example_scenes.hpp"
#include "support/trial_grasps.hpp"

namespace primgrasp {
namespace {

const HandModel& barrett() {
  static const HandModel hand = HandModel::barrett();
  return hand;
}

// The goal is that almost no outcome changes (<= 2 of 51); at the default 40 iterations and
// 1 ms, 8 do against 80 at 0.5 ms, 7 of them to held (physics/README.md, "Convergence": on the
// trial's 162 grasps a seed 40 is at the noise floor, where a 1 um nudge flips as many). The
// claim holds that line: more changes mean the check got less converged.
TEST(PhysicsConvergence, DoublingSolverAccuracyChangesAtMostEightOfTheTrialsFiftyOneHeldOutcomes) {
  const std::vector<testing::TrialGrasp> grasps = testing::trial_grasps();
  ASSERT_EQ(grasps.size(), 51u);
  const LiftRequest standard;
  LiftRequest finer = standard;
  finer.solver_iterations *= 2;
  finer.time_step /= 2;
  const std::vector<LiftResult> a = testing::replay_trial_grasps(grasps, barrett(), standard, 2);
  const std::vector<LiftResult> b = testing::replay_trial_grasps(grasps, barrett(), finer, 2);
  int changed = 0;
  std::string which;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    if (a[i].held == b[i].held) continue;
    ++changed;
    which += " " + grasps[i].label + " (" + lift_stage_name(a[i].stage) + " -> " +
             lift_stage_name(b[i].stage) + ")";
  }
  EXPECT_LE(changed, 8) << "changed:" << which;
}

// A bias the nudge floor does not show (physics/README.md, "A fingertip grasp that 40
// iterations do not resolve"): the planner's best grasp of the example massage ball, three
// fingertips at its equator, sags through the 1 cm bound at the default 40 iterations and is
// held with the ball still in its fingertips once the solver converges. Run to the end, so
// the whole sag is measured. When the default resolves it, the first claim fails: then this
// test, and the trial's figures, are to be redone.
TEST(PhysicsConvergence, MassageBallFingertipGraspSagsAtTheDefaultAndIsHeldOnceConverged) {
  const Scene scene = testing::example_scene("massage_ball.json");
  const PlannedGrasp best = plan(scene, barrett()).objects.at(0).grasps.at(0);
  ASSERT_EQ(best.pregrasp, Pregrasp::Spherical);
  LiftRequest standard;
  standard.stop_at_failure = false;
  LiftRequest converged = standard;
  converged.solver_iterations = 320;
  const LiftResult sagging = check_grasp(scene, barrett(), best, standard);
  const LiftResult held = check_grasp(scene, barrett(), best, converged);
  EXPECT_FALSE(sagging.held);
  EXPECT_GT(sagging.slip_m, 0.01);
  EXPECT_TRUE(held.held) << lift_stage_name(held.stage) << ", slip " << held.slip_m << " m";
  EXPECT_LT(held.slip_m, 0.002);
  // Both end with the ball lifted in the hand: the default's failure is a sag, not a drop.
  for (const LiftResult* r : {&sagging, &held}) {
    EXPECT_GT(r->final_object_pose.translation().z(), 0.15);
    EXPECT_GE(r->final_contacts.size(), 3u);
  }
}

TEST(PhysicsConvergence, SolverFieldsOutOfRangeAreNamedInTheError) {
  LiftRequest request;
  request.solver_iterations = 0;
  try {
    validate(request);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "LiftRequest.solver_iterations: must be >= 1, got 0");
  }
  request = {};
  request.solver_residual = -1;
  try {
    validate(request);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "LiftRequest.solver_residual: must be >= 0, got -1");
  }
}

}  // namespace
}  // namespace primgrasp
