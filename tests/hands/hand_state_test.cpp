// Breakaway (Barrett TorqueSwitch) semantics of HandState.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/hand_state.hpp>
#include <primgrasp/objects/error.hpp>

namespace primgrasp {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct BarrettFinger2 {
  HandModel hand = HandModel::barrett();
  int dof = *hand.dof_index("f2");
  int inner = *hand.joint_index("bh_j22_joint");
  int outer = *hand.joint_index("bh_j23_joint");
  double coupled_outer(double value) const { return hand.coupled_joint_value(outer, value); }
};

TEST(HandState, StartsAtTheCoupledJointValues) {
  BarrettFinger2 b;
  const HandState state = b.hand.state_at(b.hand.pregrasp(Pregrasp::Spherical).dofs);
  EXPECT_EQ(state.joints(), b.hand.joint_values(b.hand.pregrasp(Pregrasp::Spherical).dofs));
  EXPECT_FALSE(state.latched(b.inner));
}

TEST(HandState, SetDofClampsAndFollowsTheCoupling) {
  BarrettFinger2 b;
  HandState state = b.hand.state_at(Eigen::VectorXd::Zero(4));
  state.set_dof(b.hand, b.dof, 200 * kDeg);
  EXPECT_NEAR(state.dofs()[b.dof], 140 * kDeg, 1e-12);
  EXPECT_NEAR(state.joints()[b.inner], 140 * kDeg, 1e-12);
  EXPECT_NEAR(state.joints()[b.outer], 42 * kDeg + 140 * kDeg / 3, 1e-9);
  // The other fingers did not move.
  EXPECT_EQ(state.joints()[*b.hand.joint_index("bh_j12_joint")], 0.0);
}

TEST(HandState, LatchedInnerHoldsWhileOuterKeepsClosing) {
  BarrettFinger2 b;
  HandState state = b.hand.state_at(Eigen::VectorXd::Zero(4));
  state.set_dof(b.hand, b.dof, 50 * kDeg);
  state.latch(b.hand, b.inner);  // the inner link touched the object
  EXPECT_TRUE(state.latched(b.inner));
  for (double value : {60.0, 90.0, 140.0}) {
    state.set_dof(b.hand, b.dof, value * kDeg);
    EXPECT_NEAR(state.joints()[b.inner], 50 * kDeg, 1e-12) << value;
    EXPECT_NEAR(state.joints()[b.outer], b.coupled_outer(value * kDeg), 1e-12) << value;
  }
  // Opening, but not yet below the latch: the inner joint still holds.
  state.set_dof(b.hand, b.dof, 55 * kDeg);
  EXPECT_TRUE(state.latched(b.inner));
  EXPECT_NEAR(state.joints()[b.inner], 50 * kDeg, 1e-12);
  EXPECT_NEAR(state.joints()[b.outer], b.coupled_outer(55 * kDeg), 1e-12);
}

TEST(HandState, ReengagesWhenReopenedBelowTheLatch) {
  BarrettFinger2 b;
  HandState state = b.hand.state_at(Eigen::VectorXd::Zero(4));
  state.set_dof(b.hand, b.dof, 50 * kDeg);
  state.latch(b.hand, b.inner);
  state.set_dof(b.hand, b.dof, 120 * kDeg);
  state.set_dof(b.hand, b.dof, 30 * kDeg);
  EXPECT_FALSE(state.latched(b.inner));
  EXPECT_NEAR(state.joints()[b.inner], 30 * kDeg, 1e-12);
  EXPECT_NEAR(state.joints()[b.outer], b.coupled_outer(30 * kDeg), 1e-12);
  // And follows the coupling again when it closes past the old latch.
  state.set_dof(b.hand, b.dof, 100 * kDeg);
  EXPECT_NEAR(state.joints()[b.inner], 100 * kDeg, 1e-12);
}

TEST(HandState, LatchingTwiceKeepsTheFirstLatch) {
  BarrettFinger2 b;
  HandState state = b.hand.state_at(Eigen::VectorXd::Zero(4));
  state.set_dof(b.hand, b.dof, 40 * kDeg);
  state.latch(b.hand, b.inner);
  state.set_dof(b.hand, b.dof, 70 * kDeg);
  state.latch(b.hand, b.inner);
  state.set_dof(b.hand, b.dof, 45 * kDeg);  // below the second call's value, above the first
  EXPECT_TRUE(state.latched(b.inner));
  EXPECT_NEAR(state.joints()[b.inner], 40 * kDeg, 1e-12);
}

TEST(HandState, LatchRejectsJointsThatDoNotBreakAway) {
  BarrettFinger2 b;
  HandState state = b.hand.state_at(Eigen::VectorXd::Zero(4));
  EXPECT_THAT([&] { state.latch(b.hand, b.outer); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("bh_j23_joint")));
  EXPECT_THAT([&] { state.latch(b.hand, 99); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("no joint 99")));
  EXPECT_THAT([&] { state.set_dof(b.hand, 7, 0.0); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("no DOF 7")));
}

}  // namespace
}  // namespace primgrasp
