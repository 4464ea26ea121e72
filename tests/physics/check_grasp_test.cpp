// The physics acceptance claims of issue 16: each could fail.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/planner/plan.hpp>
#include <set>

#include "support/example_scenes.hpp"

namespace primgrasp {
namespace {

const HandModel& barrett() {
  static const HandModel hand = HandModel::barrett();
  return hand;
}

/// The example can and the planner's grasps of it (default plan).
struct CanFixture {
  Scene scene = testing::example_scene("can.json");
  std::vector<PlannedGrasp> grasps = plan(scene, barrett()).objects.at(0).grasps;
};

const CanFixture& can() {
  static const CanFixture fixture;
  return fixture;
}

/// The planner's best grasp of the can: a cylindrical wrap from the side at mid-height, the
/// thumb opposite fingers 1 and 2.
const PlannedGrasp& centred_can_grasp() {
  const PlannedGrasp& g = can().grasps.at(0);
  EXPECT_EQ(g.pregrasp, Pregrasp::Cylindrical);
  EXPECT_NEAR(g.approach.z(), 0.0, 1e-6) << "a side grasp";
  EXPECT_NEAR(g.pose.translation().z(), 0.0505, 0.01) << "at the can's mid-height";
  return g;
}

/// A grasp with the hand 1 m above the table looking down: it touches nothing.
PlannedGrasp grasp_far_away() {
  PlannedGrasp g;
  g.pregrasp = Pregrasp::Cylindrical;
  g.pose = Eigen::Isometry3d::Identity();
  g.pose.linear() =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // +z down
  g.pose.translation() = Eigen::Vector3d(0, 0, 1.0);
  g.approach = g.pose.linear().col(2);
  g.dofs = {{"spread", 0.0}, {"f1", 0.0}, {"f2", 0.0}, {"f3", 0.0}};
  return g;
}

double angle_of(const Eigen::Isometry3d& T) { return Eigen::AngleAxisd(T.linear()).angle(); }

void expect_same(const LiftResult& a, const LiftResult& b) {
  EXPECT_EQ(a.held, b.held);
  EXPECT_EQ(a.stage, b.stage);
  EXPECT_EQ(a.slip_m, b.slip_m);
  EXPECT_EQ(a.slip_rad, b.slip_rad);
  EXPECT_EQ(a.simulated_time, b.simulated_time);
  EXPECT_TRUE(a.final_object_pose.matrix() == b.final_object_pose.matrix());
  ASSERT_EQ(a.final_contacts.size(), b.final_contacts.size());
  for (std::size_t i = 0; i < a.final_contacts.size(); ++i) {
    EXPECT_EQ(a.final_contacts[i].link, b.final_contacts[i].link);
    EXPECT_TRUE(a.final_contacts[i].position == b.final_contacts[i].position);
    EXPECT_EQ(a.final_contacts[i].force, b.final_contacts[i].force);
  }
}

TEST(CheckGrasp, BoxRestingOnTheTableMovesLessThanAMillimetreInTwoSeconds) {
  const Scene scene = testing::example_scene("box.json");
  LiftRequest request;
  request.settle_time = 2.0;
  const LiftResult r = check_grasp(scene, barrett(), grasp_far_away(), request);
  EXPECT_GE(r.simulated_time, 2.0);
  EXPECT_LT(r.final_object_pose.translation().norm(), 1e-3);
  EXPECT_LT(angle_of(r.final_object_pose), 1e-2);
}

TEST(CheckGrasp, BoxPlacedOnAnEdgeTopplesDuringTheSettleNotTheApproach) {
  // The box turned 38 deg about x onto one edge: it falls back onto its face (in about 0.6 s)
  // and lies still. The settle waits for that, so the hand passing far away knocks nothing
  // over (with a fixed 0.3 s settle the fall is reported as the approach knocking it over).
  Scene scene = testing::example_scene("box.json");
  Box& box = std::get<Box>(scene.objects[0].primitives[0]);
  const double tilt = 0.66;  // rad: 1.6 deg short of balancing on the edge
  box.orientation = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX());
  box.center.z() = 0.04 * std::sin(tilt) + 0.05 * std::cos(tilt);
  const LiftResult r = check_grasp(scene, barrett(), grasp_far_away());
  EXPECT_EQ(r.stage, LiftStage::Closing) << lift_stage_name(r.stage);
  const Eigen::Matrix3d box_in_world =
      r.final_object_pose.linear() * box.orientation.toRotationMatrix();
  EXPECT_LT(Eigen::AngleAxisd(box_in_world).angle(), 0.05) << "back on its face";
}

TEST(CheckGrasp, ObjectWithoutAGraspIsNotHeldAndStaysOnTheTable) {
  const Scene scene = testing::example_scene("can.json");
  LiftRequest request;
  request.stop_at_failure = false;  // run the lift and shake too: the can must stay behind
  const LiftResult r = check_grasp(scene, barrett(), grasp_far_away(), request);
  EXPECT_FALSE(r.held);
  EXPECT_EQ(r.stage, LiftStage::Closing);
  EXPECT_TRUE(r.final_contacts.empty());
  EXPECT_LT(r.final_object_pose.translation().norm(), 2e-3);
}

TEST(CheckGrasp, ObjectWithoutATableFallsWhenNothingHoldsIt) {
  Scene scene = testing::example_scene("can.json");
  scene.table.reset();
  LiftRequest request;
  request.stop_at_failure = false;
  const LiftResult r = check_grasp(scene, barrett(), grasp_far_away(), request);
  EXPECT_FALSE(r.held);
  EXPECT_EQ(r.stage, LiftStage::Closing);
  // Released at the end of closing, then free fall through the lift, hold and shake (> 5 s).
  EXPECT_LT(r.final_object_pose.translation().z(), -50.0);
}

TEST(CheckGrasp, CentredCylindricalGraspOnTheCanHoldsThroughLiftAndShake) {
  const LiftResult r = check_grasp(can().scene, barrett(), centred_can_grasp());
  EXPECT_TRUE(r.held);
  EXPECT_EQ(r.stage, LiftStage::Held);
  EXPECT_LT(r.slip_m, 0.01);
  EXPECT_GT(r.simulated_time, 7.0);
  // Lifted with the hand: 15 cm up.
  EXPECT_NEAR(r.final_object_pose.translation().z(), 0.15, 0.02);
  std::set<std::string> links;
  for (const LiftContact& c : r.final_contacts) links.insert(c.link);
  EXPECT_TRUE(links.count("bh_finger_33_link") || links.count("bh_finger_32_link")) << "the thumb";
  EXPECT_TRUE(links.count("bh_finger_13_link") || links.count("bh_finger_12_link")) << "finger 1";
}

bool slipped(LiftStage stage) {
  return stage == LiftStage::Lift || stage == LiftStage::Hold || stage == LiftStage::Shake;
}

/// The planner's best grasp of the can from the top: the spherical pre-grasp's three
/// fingertips on the rim of its top face (the palm about 14 mm above it).
PlannedGrasp rim_grasp() {
  PlanRequest request;
  request.top_k = 60;
  const PlanResult result = plan(can().scene, barrett(), request);
  for (const PlannedGrasp& g : result.objects.at(0).grasps) {
    if (g.approach.z() > -0.99) continue;
    EXPECT_EQ(g.pregrasp, Pregrasp::Spherical);
    EXPECT_NEAR(g.pose.translation().z(), 0.101 + 0.014, 0.005) << "just above the top face";
    return g;
  }
  ADD_FAILURE() << "no grasp of the can from the top";
  return PlannedGrasp{};
}

double can_volume() { return M_PI * 0.033 * 0.033 * 0.101; }

/// The rim grasp under `request` is not held, fails in the lift, hold or shake, and reports a
/// slip beyond a bound.
void expect_rim_grasp_slips(const LiftRequest& request) {
  const LiftResult r = check_grasp(can().scene, barrett(), rim_grasp(), request);
  EXPECT_FALSE(r.held);
  EXPECT_TRUE(slipped(r.stage)) << lift_stage_name(r.stage);
  EXPECT_GT(std::max(r.slip_m / request.held_distance, r.slip_rad / request.held_angle), 1.0);
}

TEST(CheckGrasp, FingertipsOnTheRimWithMuFiveHundredthsSlipAndAreReportedSlipped) {
  LiftRequest request;
  request.mu = 0.05;
  expect_rim_grasp_slips(request);
}

TEST(CheckGrasp, FingertipsOnTheRimOfACanTwentyTimesHeavierSlipAndAreReportedSlipped) {
  LiftRequest request;
  request.density = 20.0 * can().scene.objects[0].mass / can_volume();
  expect_rim_grasp_slips(request);
}

TEST(CheckGrasp, CanTwentyTimesHeavierSlipsOutOfTheCentredGrasp) {
  LiftRequest request;
  request.density = 20.0 * can().scene.objects[0].mass / can_volume();
  const LiftResult r = check_grasp(can().scene, barrett(), centred_can_grasp(), request);
  EXPECT_FALSE(r.held);
  EXPECT_TRUE(slipped(r.stage)) << lift_stage_name(r.stage);
}

TEST(CheckGrasp, FingersAllOnOneSideWithNothingOppositeDropTheCanOnceLifted) {
  // The centred grasp's palm pose with the hook pre-grasp (spread 180 deg): fingers 1 and 2
  // turned beside the thumb, all on one side of the can, 1 and 2 cm further back than planned
  // so that nothing is opposite them. At the planned pose itself the palm touches the can, and
  // the curled fingers press it against the palm: that is a grip (a converged solver holds it,
  // physics/README.md, "Convergence"), not fingers with nothing opposite.
  for (const double back : {0.01, 0.02}) {
    SCOPED_TRACE(back);
    PlannedGrasp hook = centred_can_grasp();
    hook.pregrasp = Pregrasp::Hook;
    hook.pose.translation() -= back * hook.approach;
    hook.dofs = {{"spread", M_PI}, {"f1", 0.0}, {"f2", 0.0}, {"f3", 0.0}};
    LiftRequest request;
    request.stop_at_failure = false;  // run on past the failure: it must leave the hand
    const LiftResult r = check_grasp(can().scene, barrett(), hook, request);
    EXPECT_FALSE(r.held);
    EXPECT_TRUE(r.stage == LiftStage::Lift || r.stage == LiftStage::Hold)
        << lift_stage_name(r.stage);
    // Dropped, not slipped: it left the hand (the palm rose 0.15 m) and touches no link.
    EXPECT_GT(r.slip_m, 0.1);
    EXPECT_TRUE(r.final_contacts.empty());
  }
}

TEST(CheckGrasp, GraspTwoCentimetresTooLowReportsTheTable) {
  PlannedGrasp low = centred_can_grasp();
  low.pose.translation().z() -= 0.02;
  const LiftResult r = check_grasp(can().scene, barrett(), low);
  EXPECT_FALSE(r.held);
  EXPECT_EQ(r.stage, LiftStage::Table);
}

TEST(CheckGrasp, SameInputGivesTheSameResultTwice) {
  const LiftResult a = check_grasp(can().scene, barrett(), centred_can_grasp());
  const LiftResult b = check_grasp(can().scene, barrett(), centred_can_grasp());
  expect_same(a, b);
}

TEST(CheckGrasp, ChecksInParallelEqualSerialChecksAtOneAndTwoThreads) {
  std::vector<PlannedGrasp> grasps(
      can().grasps.begin(), can().grasps.begin() + std::min<std::size_t>(4, can().grasps.size()));
  grasps.push_back(grasp_far_away());
  const std::vector<LiftResult> one = check_grasps(can().scene, barrett(), grasps, {}, 1);
  const std::vector<LiftResult> two = check_grasps(can().scene, barrett(), grasps, {}, 2);
  ASSERT_EQ(one.size(), grasps.size());
  ASSERT_EQ(two.size(), grasps.size());
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    SCOPED_TRACE(i);
    expect_same(one[i], two[i]);
    expect_same(one[i], check_grasp(can().scene, barrett(), grasps[i]));
  }
}

/// Runs `call`, which must throw InputError with exactly `message`.
template <class Call>
void expect_input_error(const Call& call, const std::string& message) {
  try {
    call();
    ADD_FAILURE() << "no error, expected: " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), message);
  }
}

TEST(CheckGrasp, BadRequestNamesTheField) {
  LiftRequest request;
  request.time_step = 0.0;
  expect_input_error([&] { check_grasp(can().scene, barrett(), centred_can_grasp(), request); },
                     "LiftRequest.time_step: must be positive, got 0");
}

TEST(CheckGrasp, ObjectIndexOutOfRangeIsAnInputError) {
  LiftRequest request;
  request.object = 3;
  expect_input_error([&] { check_grasp(can().scene, barrett(), centred_can_grasp(), request); },
                     "LiftRequest.object: must be an index of the truth scene's 1 objects, got 3");
}

TEST(CheckGrasp, GraspDofTheHandDoesNotHaveIsAnInputError) {
  PlannedGrasp g = centred_can_grasp();
  g.dofs.emplace_back("opening", 0.05);
  expect_input_error([&] { check_grasp(can().scene, barrett(), g); },
                     "check_grasp: grasp.dofs: 'opening' is not a DOF of hand 'barrett_bh8_282'");
}

TEST(CheckGrasp, NegativeThreadCountIsAnInputError) {
  expect_input_error([&] { check_grasps(can().scene, barrett(), {}, {}, -1); },
                     "check_grasps: threads: must be >= 0 (0 = all cores), got -1");
}

const HandModel& gripper() {
  static const HandModel hand =
      HandModel::load(testing::source_dir() / "hands" / "gripper" / "parallel_jaw.hand.json");
  return hand;
}

TEST(CheckGrasp, ParallelJawGrippersSideGraspOnTheBoxHolds) {
  const Scene box = testing::example_scene("box.json");
  const std::vector<PlannedGrasp> grasps = plan(box, gripper()).objects.at(0).grasps;
  const auto side = std::find_if(grasps.begin(), grasps.end(), [](const PlannedGrasp& g) {
    return std::abs(g.approach.z()) < 1e-6;
  });
  ASSERT_NE(side, grasps.end()) << "the planner has a side grasp of the box";
  const LiftResult r = check_grasp(box, gripper(), *side);
  EXPECT_TRUE(r.held) << lift_stage_name(r.stage) << " slip " << r.slip_m << " m";
  EXPECT_NEAR(r.final_object_pose.translation().z(), 0.15, 0.02) << "lifted with the hand";
  std::set<std::string> links;
  for (const LiftContact& c : r.final_contacts) links.insert(c.link);
  EXPECT_TRUE(links.count("gripper_left_finger_link")) << "the left jaw";
  EXPECT_TRUE(links.count("gripper_right_finger_link")) << "the right jaw";
}

TEST(CheckGrasp, ParallelJawGrippersJawsClosingOnNothingReportTheClosing) {
  // The far-away grasp: nothing between the jaws, which close and report that nothing was
  // touched.
  PlannedGrasp g = grasp_far_away();
  g.pregrasp = Pregrasp::Pinch;
  g.dofs = {{"opening", 0.085}};
  const LiftResult r = check_grasp(testing::example_scene("box.json"), gripper(), g);
  EXPECT_EQ(r.stage, LiftStage::Closing);
  EXPECT_TRUE(r.final_contacts.empty());
}

TEST(LiftStage, NamesRoundTrip) {
  for (LiftStage s : {LiftStage::Held, LiftStage::Approach, LiftStage::Table, LiftStage::Closing,
                      LiftStage::Lift, LiftStage::Hold, LiftStage::Shake})
    EXPECT_EQ(parse_lift_stage(lift_stage_name(s)), s);
  EXPECT_EQ(lift_stage_name(LiftStage::Shake), "shake");
  EXPECT_FALSE(parse_lift_stage("dropped"));
}

}  // namespace
}  // namespace primgrasp
