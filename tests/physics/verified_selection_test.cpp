// Simulation-verified selection: the grasp held most often in the believed scene is chosen,
// ties keep the planner's rank, and the choice is the same at any thread count.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/verified_selection.hpp>
#include <primgrasp/planner/plan.hpp>

#include "support/example_scenes.hpp"
#include "support/input_error_message.hpp"

namespace primgrasp {
namespace {

const HandModel& barrett() {
  static const HandModel hand = HandModel::barrett();
  return hand;
}

const Scene& can_scene() {
  static const Scene scene = testing::example_scene("can.json");
  return scene;
}

/// The planner's best grasp of the can: a centred cylindrical wrap that holds (check_grasp's
/// own test).
const PlannedGrasp& held_can_grasp() {
  static const PlannedGrasp grasp = plan(can_scene(), barrett()).objects.at(0).grasps.at(0);
  return grasp;
}

/// The hand 1 m above the table looking down: it closes on nothing (LiftStage::Closing).
PlannedGrasp grasp_on_nothing() {
  PlannedGrasp g;
  g.pregrasp = Pregrasp::Cylindrical;
  g.pose.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  g.pose.translation() = Eigen::Vector3d(0, 0, 1.0);
  g.approach = g.pose.linear().col(2);
  g.dofs = {{"spread", 0.0}, {"f1", 0.0}, {"f2", 0.0}, {"f3", 0.0}};
  return g;
}

/// Two samples without positioning error: every sample is the grasp as planned, so the
/// held counts are what check_grasp's own tests assert (the wrap holds, nothing holds nothing)
/// rather than how the solver treats a few millimetres of error.
VerifyRequest small_request() {
  VerifyRequest r;
  r.samples = 2;
  r.positioning_error = {0.0, 0.0};
  return r;
}

TEST(VerifiedSelection, ChoosesTheGraspHeldInTheBelievedSceneOverABetterRankedOneThatIsNot) {
  const VerifiedSelection s = select_verified(
      can_scene(), barrett(), {grasp_on_nothing(), held_can_grasp()}, small_request());
  ASSERT_EQ(s.candidates.size(), 2u);
  EXPECT_EQ(s.candidates[0].held, 0);
  EXPECT_EQ(s.candidates[0].lifts.at(0).stage, LiftStage::Closing);
  EXPECT_EQ(s.candidates[1].held, 2);
  EXPECT_EQ(s.chosen, 1u);
}

TEST(VerifiedSelection, EqualHeldCountsKeepThePlannersRank) {
  const VerifiedSelection none = select_verified(
      can_scene(), barrett(), {grasp_on_nothing(), grasp_on_nothing()}, small_request());
  EXPECT_EQ(none.chosen, 0u) << "none held: the planner's best";
  const VerifiedSelection both = select_verified(
      can_scene(), barrett(), {held_can_grasp(), held_can_grasp()}, small_request());
  EXPECT_EQ(both.candidates[0].held, both.candidates[1].held) << "the same grasp twice";
  EXPECT_EQ(both.chosen, 0u);
}

TEST(VerifiedSelection, ChecksOnlyTheFirstCandidatesOfTheRankedList) {
  VerifyRequest r = small_request();
  r.candidates = 1;
  r.samples = 1;
  const VerifiedSelection s =
      select_verified(can_scene(), barrett(), {grasp_on_nothing(), held_can_grasp()}, r);
  ASSERT_EQ(s.candidates.size(), 1u);
  EXPECT_EQ(s.candidates[0].lifts.size(), 1u);
  EXPECT_EQ(s.chosen, 0u);
  EXPECT_TRUE(select_verified(can_scene(), barrett(), {}, r).candidates.empty());
}

TEST(VerifiedSelection, SameChoiceAndOutcomesAtOneAndTwoThreads) {
  VerifyRequest r = small_request();
  r.positioning_error = {0.005, 2.0 * M_PI / 180.0};
  const std::vector<PlannedGrasp> ranked = {held_can_grasp(), grasp_on_nothing()};
  r.threads = 1;
  const VerifiedSelection one = select_verified(can_scene(), barrett(), ranked, r);
  r.threads = 2;
  const VerifiedSelection two = select_verified(can_scene(), barrett(), ranked, r);
  EXPECT_EQ(one.chosen, two.chosen);
  ASSERT_EQ(one.candidates.size(), two.candidates.size());
  for (std::size_t k = 0; k < one.candidates.size(); ++k)
    for (std::size_t s = 0; s < one.candidates[k].lifts.size(); ++s) {
      EXPECT_EQ(one.candidates[k].lifts[s].stage, two.candidates[k].lifts[s].stage);
      EXPECT_EQ(one.candidates[k].lifts[s].slip_m, two.candidates[k].lifts[s].slip_m);
    }
}

TEST(VerifiedSelection, BadRequestNamesTheField) {
  const auto message = [](VerifyRequest r) {
    return testing::input_error_message(
        [&] { select_verified(can_scene(), barrett(), {held_can_grasp()}, r); });
  };
  VerifyRequest r;
  r.candidates = 0;
  EXPECT_EQ(message(r), "VerifyRequest.candidates: must be >= 1, got 0");
  r = {};
  r.samples = -1;
  EXPECT_EQ(message(r), "VerifyRequest.samples: must be >= 1, got -1");
  r = {};
  r.positioning_error.distance = -0.001;
  EXPECT_EQ(message(r), "VerifyRequest.positioning_error.distance: must be >= 0, got -0.001");
  r = {};
  r.threads = -2;
  EXPECT_EQ(message(r), "VerifyRequest.threads: must be >= 0 (0: all cores), got -2");
}

}  // namespace
}  // namespace primgrasp
