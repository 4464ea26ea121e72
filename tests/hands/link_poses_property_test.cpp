// Properties of link_poses over many seeded random postures: rigid transforms, link lengths
// kept, each link placed by its own joint only.
#include <gtest/gtest.h>

#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <random>

namespace primgrasp {
namespace {

const HandModel& barrett() {
  static const HandModel hand = HandModel::barrett();
  return hand;
}

/// Joint values anywhere within the limits, coupling ignored: link_poses must not care.
Eigen::VectorXd random_joints(const HandModel& hand, std::mt19937_64& rng) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(hand.joints().size()));
  for (std::size_t j = 0; j < hand.joints().size(); ++j) {
    const HandJoint& joint = hand.joints()[j];
    const double lower = std::isfinite(joint.lower) ? joint.lower : -3.0;
    const double upper = std::isfinite(joint.upper) ? joint.upper : 3.0;
    q[static_cast<Eigen::Index>(j)] = std::uniform_real_distribution<double>(lower, upper)(rng);
  }
  return q;
}

TEST(LinkPoses, RotationsStayOrthonormalOverRandomPostures) {
  const HandModel& hand = barrett();
  std::mt19937_64 rng(7);
  std::vector<Eigen::Isometry3d> poses;
  for (int sample = 0; sample < 500; ++sample) {
    hand.link_poses(random_joints(hand, rng), poses);
    ASSERT_EQ(poses.size(), hand.links().size());
    for (const auto& pose : poses) {
      const Eigen::Matrix3d R = pose.linear();
      EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    }
  }
}

TEST(LinkPoses, EachLinkIsPlacedByItsParentJointAlone) {
  // T_parent^-1 T_child = origin * motion(q) whatever the rest of the hand does.
  const HandModel& hand = barrett();
  std::mt19937_64 rng(11);
  for (int sample = 0; sample < 200; ++sample) {
    const Eigen::VectorXd q = random_joints(hand, rng);
    const auto poses = hand.link_poses(q);
    for (std::size_t j = 0; j < hand.joints().size(); ++j) {
      const HandJoint& joint = hand.joints()[j];
      Eigen::Isometry3d expected = joint.origin;
      if (joint.type == JointType::Revolute)
        expected.rotate(Eigen::AngleAxisd(q[static_cast<Eigen::Index>(j)], joint.axis));
      if (joint.type == JointType::Prismatic)
        expected.translate(q[static_cast<Eigen::Index>(j)] * joint.axis);
      const Eigen::Isometry3d relative =
          poses[static_cast<std::size_t>(joint.parent_link)].inverse() *
          poses[static_cast<std::size_t>(joint.child_link)];
      EXPECT_LT((relative.matrix() - expected.matrix()).norm(), 1e-12) << joint.name;
    }
  }
}

TEST(LinkPoses, FingerLinkLengthsAreKept) {
  const HandModel& hand = barrett();
  std::mt19937_64 rng(13);
  for (int sample = 0; sample < 200; ++sample) {
    const auto poses = hand.link_poses(random_joints(hand, rng));
    for (int f = 1; f <= 3; ++f) {
      const auto link = [&](int segment) {
        return poses[static_cast<std::size_t>(*hand.link_index("bh_finger_" + std::to_string(f) +
                                                               std::to_string(segment) + "_link"))]
            .translation();
      };
      EXPECT_NEAR((link(3) - link(2)).norm(), 0.070, 1e-12);  // A2
      EXPECT_NEAR(link(2).z(), 0.0, 1e-12);                   // inner axes in the palm plane
      const Eigen::Vector3d tip = hand.fingertip_position(poses, f - 1);
      EXPECT_NEAR((tip - link(3)).norm(), 0.050, 1e-12);  // A3
    }
  }
}

TEST(LinkPoses, JointValuesOfRandomDofsStayWithinTheJointLimits) {
  const HandModel& hand = barrett();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> any(-5.0, 5.0);
  for (int sample = 0; sample < 500; ++sample) {
    Eigen::VectorXd dofs(4);
    for (int d = 0; d < 4; ++d) dofs[d] = any(rng);
    const Eigen::VectorXd q = hand.joint_values(dofs);
    for (std::size_t j = 0; j < hand.joints().size(); ++j) {
      EXPECT_GE(q[static_cast<Eigen::Index>(j)], hand.joints()[j].lower);
      EXPECT_LE(q[static_cast<Eigen::Index>(j)], hand.joints()[j].upper);
    }
  }
}

TEST(LinkPoses, WrongSizesAreRejectedWithTheCounts) {
  const HandModel& hand = barrett();
  EXPECT_THROW(hand.link_poses(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  try {
    hand.joint_values(Eigen::VectorXd::Zero(2));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 4 values, got 2"), std::string::npos)
        << e.what();
  }
}

TEST(LinkMeshes, EveryLinkWithShapesHasAMeshInsideItsShapesBounds) {
  const HandModel& hand = barrett();
  for (const HandLink& link : hand.links()) {
    ASSERT_FALSE(link.shapes.empty()) << link.name;
    ASSERT_FALSE(link.mesh.empty()) << link.name;
    if (link.shapes[0].type != LinkShape::Type::Box) continue;
    const LinkShape& box = link.shapes[0];
    const Eigen::AlignedBox3d b = bounds(link.mesh);
    const Eigen::Vector3d center = box.origin.translation();
    EXPECT_LT((b.min() - (center - box.box_size / 2)).norm(), 1e-12) << link.name;
    EXPECT_LT((b.max() - (center + box.box_size / 2)).norm(), 1e-12) << link.name;
  }
}

}  // namespace
}  // namespace primgrasp
