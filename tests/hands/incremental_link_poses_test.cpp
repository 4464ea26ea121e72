// HandModel::update_link_poses over many seeded random posture sequences (one finger changed,
// several, none, single joints, signed zeros): its poses equal link_poses' bit for bit, and it
// recomputes exactly the links whose chain holds a changed joint.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <random>

namespace primgrasp {
namespace {

const HandModel& barrett() {
  static const HandModel hand = HandModel::barrett();
  return hand;
}

const HandModel& gripper() {
  static const HandModel hand = HandModel::load(std::filesystem::path(PRIMGRASP_TEST_SOURCE_DIR) /
                                                "hands" / "gripper" / "parallel_jaw.hand.json");
  return hand;
}

bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

/// Every coefficient of the 4x4 matrices has the same bits.
::testing::AssertionResult poses_identical(const std::vector<Eigen::Isometry3d>& a,
                                           const std::vector<Eigen::Isometry3d>& b) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << a.size() << " poses against " << b.size();
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(a[k].data(), b[k].data(), sizeof(double) * 16) != 0)
      return ::testing::AssertionFailure() << "link " << k << " differs:\n"
                                           << a[k].matrix() << "\nagainst\n"
                                           << b[k].matrix();
  return ::testing::AssertionSuccess();
}

/// The links a change from `before` to `after` must move: those with a changed joint
/// (bitwise) on their chain from the root.
std::vector<unsigned char> expected_moved(const HandModel& hand, const Eigen::VectorXd& before,
                                          const Eigen::VectorXd& after) {
  std::vector<unsigned char> moved(hand.links().size(), 0);
  for (std::size_t k = 0; k < hand.links().size(); ++k)
    for (int link = static_cast<int>(k);
         hand.links()[static_cast<std::size_t>(link)].parent_joint >= 0;) {
      const int joint = hand.links()[static_cast<std::size_t>(link)].parent_joint;
      if (!same_bits(before[joint], after[joint])) {
        moved[k] = 1;
        break;
      }
      link = hand.joints()[static_cast<std::size_t>(joint)].parent_link;
    }
  return moved;
}

double uniform(std::mt19937_64& rng, double lower, double upper) {
  if (!std::isfinite(lower)) lower = -3.0;
  if (!std::isfinite(upper)) upper = 3.0;
  return std::uniform_real_distribution<double>(lower, upper)(rng);
}

/// The next posture of a sequence: the kinds of step a simulator takes, and a few it does not.
Eigen::VectorXd next_joints(const HandModel& hand, Eigen::VectorXd& dofs,
                            const Eigen::VectorXd& joints, std::mt19937_64& rng) {
  const int n_dofs = static_cast<int>(hand.dofs().size());
  switch (std::uniform_int_distribution<int>(0, 5)(rng)) {
    case 0: {  // one DOF (one finger, or the spread) moves, through the coupling
      const HandDof& dof =
          hand.dofs()[std::uniform_int_distribution<std::size_t>(0, hand.dofs().size() - 1)(rng)];
      const int d = *hand.dof_index(dof.name);
      dofs[d] = uniform(rng, dof.lower, dof.upper);
      return hand.joint_values(dofs);
    }
    case 1:  // several DOFs move
      for (int d = 0; d < n_dofs; ++d)
        if (std::bernoulli_distribution(0.5)(rng))
          dofs[d] = uniform(rng, hand.dofs()[static_cast<std::size_t>(d)].lower,
                            hand.dofs()[static_cast<std::size_t>(d)].upper);
      return hand.joint_values(dofs);
    case 2:  // nothing moves
      return joints;
    case 3: {  // one joint alone (a breakaway latched: the outer joint moves without the inner)
      Eigen::VectorXd q = joints;
      const Eigen::Index j = std::uniform_int_distribution<Eigen::Index>(0, q.size() - 1)(rng);
      const HandJoint& joint = hand.joints()[static_cast<std::size_t>(j)];
      q[j] = uniform(rng, joint.lower, joint.upper);
      return q;
    }
    case 4: {  // a joint's value changes sign of zero only: the sine's sign bit differs
      Eigen::VectorXd q = joints;
      const Eigen::Index j = std::uniform_int_distribution<Eigen::Index>(0, q.size() - 1)(rng);
      q[j] = std::signbit(q[j]) ? 0.0 : -0.0;
      return q;
    }
    default: {  // every joint anywhere in its limits, coupling ignored
      Eigen::VectorXd q = joints;
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        const HandJoint& joint = hand.joints()[static_cast<std::size_t>(j)];
        q[j] = uniform(rng, joint.lower, joint.upper);
      }
      return q;
    }
  }
}

void check_sequences(const HandModel& hand, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int sequence = 0; sequence < 40; ++sequence) {
    Eigen::VectorXd dofs(static_cast<Eigen::Index>(hand.dofs().size()));
    for (std::size_t d = 0; d < hand.dofs().size(); ++d)
      dofs[static_cast<Eigen::Index>(d)] = uniform(rng, hand.dofs()[d].lower, hand.dofs()[d].upper);
    Eigen::VectorXd joints = hand.joint_values(dofs);
    Eigen::VectorXd posed;  // empty: the first call poses every link
    std::vector<Eigen::Isometry3d> poses;
    std::vector<unsigned char> moved;
    ASSERT_EQ(hand.update_link_poses(joints, posed, poses, moved),
              static_cast<int>(hand.links().size()));
    ASSERT_TRUE(poses_identical(poses, hand.link_poses(joints)));
    EXPECT_EQ(moved, std::vector<unsigned char>(hand.links().size(), 1));
    for (int step = 0; step < 50; ++step) {
      const Eigen::VectorXd next = next_joints(hand, dofs, joints, rng);
      const std::vector<unsigned char> expected = expected_moved(hand, joints, next);
      const int recomputed = hand.update_link_poses(next, posed, poses, moved);
      ASSERT_TRUE(poses_identical(poses, hand.link_poses(next)))
          << "sequence " << sequence << " step " << step;
      ASSERT_EQ(moved, expected) << "sequence " << sequence << " step " << step;
      EXPECT_EQ(recomputed, static_cast<int>(std::count(expected.begin(), expected.end(), 1)));
      for (Eigen::Index j = 0; j < next.size(); ++j) ASSERT_TRUE(same_bits(posed[j], next[j]));
      joints = next;
    }
  }
}

TEST(IncrementalLinkPoses, BarrettEqualsFullPassBitForBitOverRandomSequences) {
  check_sequences(barrett(), 101);
}

TEST(IncrementalLinkPoses, GripperEqualsFullPassBitForBitOverRandomSequences) {
  check_sequences(gripper(), 202);
}

TEST(IncrementalLinkPoses, OneFingerStepMovesOnlyThatFingersLinks) {
  const HandModel& hand = barrett();
  Eigen::VectorXd dofs(4);
  dofs << 0.5, 0.6, 0.7, 0.8;
  Eigen::VectorXd posed;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<unsigned char> moved;
  hand.update_link_poses(hand.joint_values(dofs), posed, poses, moved);
  const std::vector<Eigen::Isometry3d> before = poses;
  dofs[*hand.dof_index("f2")] += 0.1;
  EXPECT_EQ(hand.update_link_poses(hand.joint_values(dofs), posed, poses, moved), 2);
  for (std::size_t k = 0; k < hand.links().size(); ++k) {
    const bool f2_link = hand.links()[k].finger == *hand.dof_index("f2");
    const bool is_moving =
        hand.links()[k].name == "bh_finger_22_link" || hand.links()[k].name == "bh_finger_23_link";
    EXPECT_EQ(moved[k] != 0, is_moving) << hand.links()[k].name;
    if (!f2_link) {
      EXPECT_EQ(std::memcmp(before[k].data(), poses[k].data(), sizeof(double) * 16), 0)
          << hand.links()[k].name;
    }
  }
  // The same joint values again: nothing to do.
  EXPECT_EQ(hand.update_link_poses(hand.joint_values(dofs), posed, poses, moved), 0);
  EXPECT_EQ(moved, std::vector<unsigned char>(hand.links().size(), 0));
}

TEST(IncrementalLinkPoses, BuffersOfAnotherSizeArePosedAfresh) {
  // Poses from another hand (or none) cannot be reused: every link is computed.
  const HandModel& hand = barrett();
  const Eigen::VectorXd joints = hand.joint_values(hand.pregrasp(Pregrasp::Cylindrical).dofs);
  Eigen::VectorXd posed = joints;  // right joints, but poses of the wrong size
  std::vector<Eigen::Isometry3d> poses(3, Eigen::Isometry3d::Identity());
  std::vector<unsigned char> moved;
  EXPECT_EQ(hand.update_link_poses(joints, posed, poses, moved),
            static_cast<int>(hand.links().size()));
  EXPECT_TRUE(poses_identical(poses, hand.link_poses(joints)));
  Eigen::VectorXd short_posed = joints.head(2);  // right poses, joints of the wrong size
  for (auto& pose : poses) pose = Eigen::Isometry3d::Identity();
  EXPECT_EQ(hand.update_link_poses(joints, short_posed, poses, moved),
            static_cast<int>(hand.links().size()));
  EXPECT_TRUE(poses_identical(poses, hand.link_poses(joints)));
}

TEST(IncrementalLinkPoses, WrongNumberOfJointValuesThrowsNamingTheCounts) {
  const HandModel& hand = barrett();
  Eigen::VectorXd posed;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<unsigned char> moved;
  try {
    hand.update_link_poses(Eigen::VectorXd::Zero(3), posed, poses, moved);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("joint values: expected 9 values, got 3"));
  }
}

}  // namespace
}  // namespace primgrasp
