// Forward kinematics of the Barrett BH8-282 against positions computed by hand from the
// dimensions of docs/design.md section 4 (hands/barrett/README.md gives the layout).
#include <gtest/gtest.h>

#include <cmath>
#include <primgrasp/hands/hand_model.hpp>

namespace primgrasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kAw = 0.025, kA1 = 0.050, kA2 = 0.070, kA3 = 0.050;
constexpr double kOuterOffset = 42.0 * kDeg;
constexpr double kTolerance = 0.5e-3;  // the acceptance's 0.5 mm

const HandModel& barrett() {
  static const HandModel hand = HandModel::barrett();
  return hand;
}

/// Radial direction of finger f (0-based: fingers 1, 2, 3) at a spread angle, and the point
/// its spread axis meets the palm surface.
Eigen::Vector3d radial(int f, double spread) {
  if (f == 0) return {std::sin(spread), std::cos(spread), 0.0};
  if (f == 1) return {-std::sin(spread), std::cos(spread), 0.0};
  return {0.0, -1.0, 0.0};
}
Eigen::Vector3d spread_axis_point(int f) {
  if (f == 0) return {kAw, 0.0, 0.0};
  if (f == 1) return {-kAw, 0.0, 0.0};
  return Eigen::Vector3d::Zero();
}

/// The fingertip by hand: inner joint A1 out from the spread axis, then A2 at the inner angle
/// and A3 at inner + outer, both measured from the radial direction towards +z.
Eigen::Vector3d expected_tip(int f, double spread, double inner) {
  const Eigen::Vector3d d = radial(f, spread), z = Eigen::Vector3d::UnitZ();
  const double outer = kOuterOffset + inner / 3.0;
  return spread_axis_point(f) + kA1 * d + kA2 * (std::cos(inner) * d + std::sin(inner) * z) +
         kA3 * (std::cos(inner + outer) * d + std::sin(inner + outer) * z);
}

Eigen::VectorXd dofs(double spread, double f1, double f2, double f3) {
  Eigen::VectorXd v(4);
  v << spread, f1, f2, f3;
  return v;
}

std::vector<Eigen::Vector3d> tips(const Eigen::VectorXd& dof_values) {
  const HandModel& hand = barrett();
  const auto poses = hand.link_poses(hand.joint_values(dof_values));
  std::vector<Eigen::Vector3d> out;
  for (std::size_t t = 0; t < hand.fingertips().size(); ++t)
    out.push_back(hand.fingertip_position(poses, static_cast<int>(t)));
  return out;
}

/// Unit normal of finger f's closing plane (its inner joint axis) in the hand frame.
Eigen::Vector3d closing_plane_normal(int f, const Eigen::VectorXd& dof_values) {
  const HandModel& hand = barrett();
  const auto poses = hand.link_poses(hand.joint_values(dof_values));
  const int joint = *hand.joint_index("bh_j" + std::to_string(f + 1) + "2_joint");
  const HandJoint& j = hand.joints()[static_cast<std::size_t>(joint)];
  return (poses[static_cast<std::size_t>(j.child_link)].linear() * j.axis).normalized();
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_LT((actual - expected).norm(), kTolerance)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
}

TEST(BarrettKinematics, HasFourDofsEightMovingJointsAndFourPregrasps) {
  const HandModel& hand = barrett();
  ASSERT_EQ(hand.dofs().size(), 4u);
  EXPECT_EQ(hand.dofs()[0].name, "spread");
  EXPECT_FALSE(hand.dofs()[0].closes());
  int moving = 0;
  for (const HandJoint& j : hand.joints()) moving += j.type != JointType::Fixed;
  EXPECT_EQ(moving, 8);
  EXPECT_EQ(hand.pregrasps().size(), 4u);
  EXPECT_EQ(hand.fingertips().size(), 3u);
  EXPECT_EQ(hand.links()[static_cast<std::size_t>(hand.palm_link())].name, "bh_palm_link");
  double mass = 0.0;
  for (const HandLink& link : hand.links()) mass += link.mass;
  EXPECT_NEAR(mass, 1.2, 0.02);
}

TEST(BarrettKinematics, FingersOpenAtSpreadZero) {
  const auto t = tips(dofs(0, 0, 0, 0));
  ASSERT_EQ(t.size(), 3u);
  for (int f = 0; f < 3; ++f) expect_near(t[static_cast<std::size_t>(f)], expected_tip(f, 0, 0));
  // Fingers 1, 2 on +y side by side, the thumb on -y: x = +-25 mm and 0, y = +-157 mm.
  EXPECT_NEAR(t[0].x(), 0.025, 1e-9);
  EXPECT_NEAR(t[1].x(), -0.025, 1e-9);
  EXPECT_NEAR(t[0].y(), 0.05 + 0.07 + 0.05 * std::cos(kOuterOffset), 1e-9);
  EXPECT_NEAR(t[2].y(), -(0.05 + 0.07 + 0.05 * std::cos(kOuterOffset)), 1e-9);
  EXPECT_NEAR(t[2].z(), 0.05 * std::sin(kOuterOffset), 1e-9);
}

TEST(BarrettKinematics, FingertipsMatchHandComputedPositionsOverTheRange) {
  for (double spread : {0.0, 30.0, 60.0, 90.0, 135.0, 180.0})
    for (double inner : {0.0, 20.0, 45.0, 90.0, 120.0, 140.0}) {
      const auto t = tips(dofs(spread * kDeg, inner * kDeg, inner * kDeg, inner * kDeg));
      for (int f = 0; f < 3; ++f)
        expect_near(t[static_cast<std::size_t>(f)], expected_tip(f, spread * kDeg, inner * kDeg));
    }
}

TEST(BarrettKinematics, ClosingMovesFingertipsUpAndTowardThePalmAxis) {
  const auto open = tips(dofs(0, 0, 0, 0));
  const auto half = tips(dofs(0, 60 * kDeg, 60 * kDeg, 60 * kDeg));
  for (int f = 0; f < 3; ++f) {
    const auto i = static_cast<std::size_t>(f);
    EXPECT_GT(half[i].z(), open[i].z() + 0.05);
    EXPECT_LT(half[i].head<2>().norm(), open[i].head<2>().norm() - 0.05);
  }
}

TEST(BarrettKinematics, ClosingPlanesAre120DegreesApartAtSpread60) {
  const Eigen::VectorXd v = dofs(60 * kDeg, 0, 0, 0);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d na = closing_plane_normal(a, v);
    EXPECT_NEAR(na.z(), 0.0, 1e-9);  // planes contain the palm axis direction
    for (int b = a + 1; b < 3; ++b) {
      const double angle = std::acos(std::clamp(na.dot(closing_plane_normal(b, v)), -1.0, 1.0));
      EXPECT_NEAR(angle, 120 * kDeg, 1e-9) << "fingers " << a + 1 << " and " << b + 1;
    }
  }
  // The radial directions too: finger 1 at 30 deg, finger 2 at 150 deg, the thumb at 270 deg.
  const auto t = tips(v);
  for (int f = 0; f < 3; ++f)
    expect_near(t[static_cast<std::size_t>(f)], expected_tip(f, 60 * kDeg, 0));
}

TEST(BarrettKinematics, Fingers1And2OpposeEachOtherAtSpread90) {
  for (double inner : {0.0, 45.0, 90.0}) {
    const Eigen::VectorXd v = dofs(90 * kDeg, inner * kDeg, inner * kDeg, 0);
    const Eigen::Vector3d n1 = closing_plane_normal(0, v), n2 = closing_plane_normal(1, v);
    EXPECT_NEAR(n1.dot(n2), -1.0, 1e-9);  // the same plane, closing in opposite senses
    const auto t = tips(v);
    EXPECT_NEAR(t[0].x(), -t[1].x(), 1e-9);
    EXPECT_NEAR(t[0].y(), t[1].y(), 1e-9);
    EXPECT_NEAR(t[0].y(), 0.0, 1e-9);  // on the x axis, facing each other across the palm
    EXPECT_NEAR(t[0].z(), t[1].z(), 1e-9);
    expect_near(t[0], expected_tip(0, 90 * kDeg, inner * kDeg));
  }
}

TEST(BarrettKinematics, DofAndJointFormsOfForwardKinematicsAgree) {
  const HandModel& hand = barrett();
  const Eigen::VectorXd v = dofs(0.4, 0.3, 1.2, 2.0);
  const auto a = hand.link_poses_for_dofs(v);
  const auto b = hand.link_poses(hand.joint_values(v));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].matrix(), b[k].matrix());
}

TEST(BarrettKinematics, AllFingersOnTheThumbSideAtSpread180) {
  const HandModel& hand = barrett();
  const auto poses = hand.link_poses(hand.joint_values(dofs(kPi, 0, 0, 0)));
  for (const char* inner : {"bh_finger_12_link", "bh_finger_22_link", "bh_finger_32_link"}) {
    const Eigen::Vector3d p =
        poses[static_cast<std::size_t>(*hand.link_index(inner))].translation();
    EXPECT_NEAR(p.y(), -kA1, 1e-9) << inner;
  }
}

TEST(BarrettKinematics, OuterJointIsOffsetPlusInnerOverThreeOverTheWholeRange) {
  const HandModel& hand = barrett();
  const int f = *hand.dof_index("f2");
  const int inner = *hand.joint_index("bh_j22_joint");
  const int outer = *hand.joint_index("bh_j23_joint");
  for (int i = 0; i <= 280; ++i) {
    const double value = i * 0.5 * kDeg;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(4);
    v[f] = value;
    const Eigen::VectorXd q = hand.joint_values(v);
    EXPECT_NEAR(q[inner], value, 1e-12);
    EXPECT_NEAR(q[outer], kOuterOffset + value / 3.0, 1e-9);
    EXPECT_NEAR(hand.coupled_joint_value(outer, value), q[outer], 1e-15);
  }
  EXPECT_NEAR(hand.joints()[static_cast<std::size_t>(outer)].lower, kOuterOffset, 1e-9);
  EXPECT_NEAR(hand.joints()[static_cast<std::size_t>(outer)].upper, kOuterOffset + 48 * kDeg, 1e-9);
}

TEST(BarrettKinematics, SpreadDrivesFingers1And2InOppositeSenses) {
  const HandModel& hand = barrett();
  const Eigen::VectorXd q = hand.joint_values(dofs(0.7, 0, 0, 0));
  EXPECT_NEAR(q[*hand.joint_index("bh_j11_joint")], 0.7, 1e-12);
  EXPECT_NEAR(q[*hand.joint_index("bh_j21_joint")], -0.7, 1e-12);
  const auto t = tips(dofs(0.7, 0, 0, 0));
  EXPECT_GT(t[0].x(), 0.025);   // finger 1 turns out towards +x
  EXPECT_LT(t[1].x(), -0.025);  // finger 2 towards -x
}

TEST(BarrettKinematics, LimitsClamp) {
  const HandModel& hand = barrett();
  const Eigen::VectorXd high = hand.joint_values(dofs(4.0, 3.0, 10.0, 2.5));
  const Eigen::VectorXd top = hand.joint_values(dofs(kPi, 140 * kDeg, 140 * kDeg, 140 * kDeg));
  EXPECT_LT((high - top).norm(), 1e-12);
  const Eigen::VectorXd low = hand.joint_values(dofs(-1.0, -0.5, -3.0, -0.1));
  const Eigen::VectorXd bottom = hand.joint_values(dofs(0, 0, 0, 0));
  EXPECT_LT((low - bottom).norm(), 1e-12);
  EXPECT_NEAR(top[*hand.joint_index("bh_j12_joint")], 140 * kDeg, 1e-12);
  EXPECT_NEAR(top[*hand.joint_index("bh_j13_joint")], kOuterOffset + 140 * kDeg / 3.0, 1e-9);
  EXPECT_NEAR(hand.dofs()[1].upper, 140 * kDeg, 1e-12);
  EXPECT_NEAR(hand.dofs()[0].upper, kPi, 1e-12);
}

TEST(BarrettKinematics, PregraspsHaveTheDesignSpreadsWithFingersOpen) {
  const HandModel& hand = barrett();
  const std::pair<Pregrasp, double> expected[] = {{Pregrasp::Cylindrical, 0.0},
                                                  {Pregrasp::Spherical, 60 * kDeg},
                                                  {Pregrasp::Pinch, 90 * kDeg},
                                                  {Pregrasp::Hook, 180 * kDeg}};
  for (const auto& [kind, spread] : expected) {
    const PregraspPosture& p = hand.pregrasp(kind);
    EXPECT_NEAR(p.dofs[0], spread, 1e-12) << pregrasp_name(kind);
    EXPECT_EQ(p.dofs.tail<3>(), Eigen::Vector3d::Zero()) << pregrasp_name(kind);
  }
}

TEST(BarrettKinematics, MaterialsArePlasticPalmAndWoodFingers) {
  const HandModel& hand = barrett();
  for (const HandLink& link : hand.links())
    EXPECT_EQ(link.material, link.name == "bh_palm_link" ? Material::Plastic : Material::Wood)
        << link.name;
}

TEST(BarrettKinematics, PalmBodyLiesBelowThePalmSurface) {
  const HandModel& hand = barrett();
  const HandLink& palm = hand.links()[static_cast<std::size_t>(hand.palm_link())];
  ASSERT_EQ(palm.shapes.size(), 1u);
  EXPECT_EQ(palm.shapes[0].type, LinkShape::Type::Cylinder);
  EXPECT_NEAR(palm.shapes[0].radius, 0.0445, 1e-12);
  ASSERT_FALSE(palm.mesh.empty());
  for (const Eigen::Vector3d& v : palm.mesh.vertices) {
    EXPECT_LE(v.z(), 1e-12);
    EXPECT_GE(v.z(), -0.06 - 1e-12);
  }
}

TEST(BarrettKinematics, FingerLinksKnowTheirDof) {
  const HandModel& hand = barrett();
  EXPECT_EQ(hand.links()[static_cast<std::size_t>(*hand.link_index("bh_finger_13_link"))].finger,
            *hand.dof_index("f1"));
  EXPECT_EQ(hand.links()[static_cast<std::size_t>(*hand.link_index("bh_finger_32_link"))].finger,
            *hand.dof_index("f3"));
  EXPECT_EQ(hand.links()[static_cast<std::size_t>(*hand.link_index("bh_finger_11_link"))].finger,
            -1);
  for (int f = 1; f <= 3; ++f) {
    const auto inner = *hand.joint_index("bh_j" + std::to_string(f) + "2_joint");
    const auto outer = *hand.joint_index("bh_j" + std::to_string(f) + "3_joint");
    EXPECT_TRUE(hand.joints()[static_cast<std::size_t>(inner)].breakaway);
    EXPECT_FALSE(hand.joints()[static_cast<std::size_t>(outer)].breakaway);
    const HandDof& dof = hand.dofs()[static_cast<std::size_t>(f)];
    ASSERT_EQ(dof.joints.size(), 2u);
    EXPECT_EQ(dof.joints[0], inner);  // proximal first
    EXPECT_EQ(dof.joints[1], outer);
  }
}

}  // namespace
}  // namespace primgrasp
