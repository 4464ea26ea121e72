// The parallel-jaw gripper: any URDF with mimic joints plus a description loads as a hand.
#include <gtest/gtest.h>

#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/hand_state.hpp>

namespace primgrasp {
namespace {

HandModel gripper() {
  return HandModel::load(std::filesystem::path(PRIMGRASP_TEST_SOURCE_DIR) / "hands" / "gripper" /
                         "parallel_jaw.hand.json");
}

TEST(ParallelJawGripper, LoadsWithOneDofClosingNegative) {
  const HandModel hand = gripper();
  EXPECT_EQ(hand.name(), "parallel_jaw");
  ASSERT_EQ(hand.dofs().size(), 1u);
  EXPECT_EQ(hand.dofs()[0].closing_sign, -1);
  EXPECT_NEAR(hand.dofs()[0].lower, 0.0, 1e-12);
  EXPECT_NEAR(hand.dofs()[0].upper, 0.085, 1e-12);
  EXPECT_EQ(hand.dofs()[0].joints.size(), 2u);
  ASSERT_EQ(hand.pregrasps().size(), 1u);
  EXPECT_EQ(hand.pregrasps()[0].kind, Pregrasp::Pinch);
  EXPECT_NEAR(hand.pregrasp(Pregrasp::Pinch).dofs[0], 0.085, 1e-12);
  EXPECT_THROW(hand.pregrasp(Pregrasp::Spherical), std::invalid_argument);
}

TEST(ParallelJawGripper, PadGapEqualsTheOpeningFrom0To85mm) {
  const HandModel hand = gripper();
  for (int i = 0; i <= 17; ++i) {
    const double opening = i * 0.005;
    const auto poses = hand.link_poses(hand.joint_values(Eigen::VectorXd::Constant(1, opening)));
    const Eigen::Vector3d left = hand.fingertip_position(poses, 0);
    const Eigen::Vector3d right = hand.fingertip_position(poses, 1);
    EXPECT_NEAR(left.y() - right.y(), opening, 1e-12);
    EXPECT_NEAR(left.y(), opening / 2, 1e-12);  // symmetric about the palm axis
    EXPECT_NEAR(left.z(), 0.05, 1e-12);
    EXPECT_NEAR(right.z(), 0.05, 1e-12);
  }
  // Clamped beyond the range.
  const auto wide = hand.link_poses(hand.joint_values(Eigen::VectorXd::Constant(1, 0.2)));
  EXPECT_NEAR(hand.fingertip_position(wide, 0).y(), 0.0425, 1e-12);
}

TEST(ParallelJawGripper, StateMovesEachFingerHalfTheOpening) {
  const HandModel hand = gripper();
  HandState state = hand.state_at(Eigen::VectorXd::Constant(1, 0.085));
  EXPECT_FALSE(state.latched(0));
  state.set_dof(hand, 0, 0.03);
  EXPECT_NEAR(state.joints()[0], 0.015, 1e-12);
  EXPECT_NEAR(state.joints()[1], 0.015, 1e-12);
}

}  // namespace
}  // namespace primgrasp
