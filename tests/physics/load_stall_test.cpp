// The load stall (LiftRequest::stall_torque): a finger stops on the torque the object's
// contacts put on its first joint, not only on its lag.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/planner/plan.hpp>
#include <random>

#include "hand_rig.hpp"
#include "support/example_scenes.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/input_error_message.hpp"

namespace primgrasp {
namespace {

using physics_detail::FingerDrive;
using physics_detail::HandRig;
using physics_detail::ObjectPush;

using testing::barrett;

/// The rig of the open cylindrical pre-grasp with the palm turned and moved off the origin.
struct OpenRig {
  Eigen::VectorXd dofs = barrett().pregrasp(Pregrasp::Cylindrical).dofs;
  Eigen::Isometry3d T_world_hand = Eigen::Translation3d(0.1, -0.2, 0.3) *
                                   Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  HandRig rig{barrett(), dofs, T_world_hand, std::vector<double>(barrett().links().size(), 0.5),
              FingerDrive{}};
};

TEST(LoadStall, ClosingLoadIsThePushesTorqueAgainstClosingAboutTheDofsFirstJoint) {
  const OpenRig open;
  const HandModel& hand = barrett();
  const std::vector<Eigen::Isometry3d> T_hand_link =
      hand.link_poses(HandState(hand, open.dofs).joints());
  const std::size_t f1 = std::size_t(*hand.dof_index("f1"));
  const std::size_t f2 = std::size_t(*hand.dof_index("f2"));
  const HandDof& dof = hand.dofs()[f1];
  const HandJoint& first = hand.joints()[std::size_t(dof.joints.front())];
  const Eigen::Isometry3d T_world_joint =
      open.T_world_hand * T_hand_link[std::size_t(first.parent_link)] * first.origin;
  const Eigen::Vector3d origin = T_world_joint.translation();
  const Eigen::Vector3d axis = (T_world_joint.linear() * first.axis).normalized();
  const double closing = dof.closing_sign * (first.multiplier < 0 ? -1.0 : 1.0);

  std::mt19937 rng(16);
  std::uniform_real_distribution<double> offset(-0.12, 0.12), stiffness(0.1, 20.0);
  for (int sample = 0; sample < 200; ++sample) {
    SCOPED_TRACE(sample);
    // A point on one of the links f1 moves, pushed against its closing motion there.
    ObjectPush push;
    push.link =
        hand.joints()[std::size_t(dof.joints[std::size_t(sample) % dof.joints.size()])].child_link;
    push.point = origin + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    const Eigen::Vector3d r = push.point - origin;
    const Eigen::Vector3d closing_velocity = closing * axis.cross(r);
    const double k = stiffness(rng);
    push.force = -k * closing_velocity;
    const double r_perp2 = (r - r.dot(axis) * axis).squaredNorm();
    EXPECT_NEAR(open.rig.closing_load(f1, {push}), k * r_perp2, 1e-5 * (1.0 + k * r_perp2));
    // Pushed along its closing motion, it helps: the load is negative.
    ObjectPush helping = push;
    helping.force = -push.force;
    EXPECT_NEAR(open.rig.closing_load(f1, {helping}), -k * r_perp2, 1e-5 * (1.0 + k * r_perp2));
    // A push on another finger does not load f1, and the pushes add up.
    EXPECT_EQ(open.rig.closing_load(f2, {push}), 0.0);
    EXPECT_NEAR(open.rig.closing_load(f1, {push, push}), 2 * k * r_perp2,
                2e-5 * (1.0 + k * r_perp2));
  }
}

/// An example scene and the planner's best grasp of its object (default plan).
struct BestGrasp {
  explicit BestGrasp(const std::string& file)
      : scene(testing::example_scene(file)),
        grasp(plan(scene, barrett()).objects.at(0).grasps.at(0)) {}
  Scene scene;
  PlannedGrasp grasp;
};

/// The sponge (10 g, lying flat): a cylindrical grasp from the top.
const BestGrasp& sponge() {
  static const BestGrasp best("sponge.json");
  return best;
}

/// The check through the closing and the grip only: the final pose is the one the closing left.
LiftRequest closing_only() {
  LiftRequest request;
  request.lift_height = 0.0;
  request.hold_time = 0.0;
  request.shake_time_per_axis = 0.0;
  return request;
}

double rise_during_closing(const LiftRequest& request) {
  const Scene& scene = sponge().scene;
  const LiftResult r = check_grasp(scene, barrett(), sponge().grasp, request);
  EXPECT_NE(r.stage, LiftStage::Table);
  EXPECT_NE(r.stage, LiftStage::Closing);
  // The example sponge rests with its frame at the scene's origin.
  return r.final_object_pose.translation().z();
}

TEST(LoadStall, LagStalledFingersScoopTheLightSpongeUpIntoThePalm) {
  ASSERT_LT(sponge().grasp.approach.z(), -0.99) << "a grasp from the top";
  EXPECT_GT(rise_during_closing(closing_only()), 0.03);
}

TEST(LoadStall, FingersStalledAtTheirFirstLoadCloseOnTheSpongeWithoutLiftingItOffTheTable) {
  LiftRequest request = closing_only();
  request.stall_torque = 0.5;
  request.stall_time = 0.0;
  EXPECT_LT(rise_during_closing(request), 0.005);
}

/// The can: a cylindrical wrap from the side.
const BestGrasp& can() {
  static const BestGrasp best("can.json");
  return best;
}

TEST(LoadStall, TheCentredCanGraspStillHoldsAndTheTwentyTimesHeavierCanStillSlips) {
  LiftRequest request;
  request.stall_torque = 1.5;
  EXPECT_TRUE(check_grasp(can().scene, barrett(), can().grasp, request).held);
  const double volume = M_PI * 0.033 * 0.033 * 0.101;
  request.density = 20.0 * can().scene.objects[0].mass / volume;
  const LiftResult heavy = check_grasp(can().scene, barrett(), can().grasp, request);
  EXPECT_FALSE(heavy.held);
  EXPECT_TRUE(heavy.stage == LiftStage::Lift || heavy.stage == LiftStage::Hold ||
              heavy.stage == LiftStage::Shake)
      << lift_stage_name(heavy.stage);
}

TEST(LoadStall, ChecksWithTheLoadStallAreTheSameAtOneAndTwoThreads) {
  LiftRequest request;
  request.stall_torque = 1.0;
  const std::vector<PlannedGrasp> grasps = plan(can().scene, barrett()).objects.at(0).grasps;
  ASSERT_GE(grasps.size(), 2u);
  const std::vector<LiftResult> one =
      check_grasps(can().scene, barrett(), {grasps.begin(), grasps.begin() + 2}, request, 1);
  const std::vector<LiftResult> two =
      check_grasps(can().scene, barrett(), {grasps.begin(), grasps.begin() + 2}, request, 2);
  ASSERT_EQ(one.size(), 2u);
  ASSERT_EQ(two.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(one[i].stage, two[i].stage);
    EXPECT_EQ(one[i].slip_m, two[i].slip_m);
    EXPECT_TRUE(one[i].final_object_pose.matrix() == two[i].final_object_pose.matrix());
  }
}

/// The InputError message of the centred can grasp's check under `request`.
std::string request_error(const LiftRequest& request) {
  return testing::input_error_message(
      [&] { check_grasp(can().scene, barrett(), can().grasp, request); });
}

TEST(LoadStall, BadStallFieldsNameTheField) {
  LiftRequest request;
  request.stall_torque = 0.0;
  EXPECT_EQ(request_error(request), "LiftRequest.stall_torque: must be positive, got 0");
  request.stall_torque = 1.0;
  request.stall_time = -1.0;
  EXPECT_EQ(request_error(request), "LiftRequest.stall_time: must be >= 0, got -1");
}

}  // namespace
}  // namespace primgrasp
