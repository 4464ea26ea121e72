// Camera poses: +z at the target, scene up is image up, poses on the view arc.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/view_arc.hpp>
#include <random>

namespace primgrasp {
namespace {

TEST(LookAt, OpticalAxisPointsAtTheTargetAndSceneUpIsImageUp) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coordinate(-2, 2);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d camera(coordinate(rng), coordinate(rng), coordinate(rng));
    const Eigen::Vector3d target(coordinate(rng), coordinate(rng), coordinate(rng));
    const Eigen::Isometry3d T = look_at(camera, target);
    const Eigen::Matrix3d R = T.linear();
    EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_TRUE(T.translation().isApprox(camera));
    EXPECT_NEAR(R.col(2).dot((target - camera).normalized()), 1.0, 1e-12);
    // Image -y (camera -y axis) leans to scene +z; image x is horizontal.
    EXPECT_LE(R.col(1).z(), 1e-12);
    EXPECT_NEAR(R.col(0).z(), 0.0, 1e-12);
  }
}

TEST(LookAt, PointAboveTheTargetProjectsHigherInTheImage) {
  const Eigen::Isometry3d T = look_at({1, 0, 0.3}, {0, 0, 0.3});
  const Eigen::Vector3d above = T.inverse() * Eigen::Vector3d(0, 0, 0.5);
  const Eigen::Vector3d left_in_scene = T.inverse() * Eigen::Vector3d(0, -0.2, 0.3);
  EXPECT_LT(above.y(), 0);          // image up
  EXPECT_LT(left_in_scene.x(), 0);  // camera on +x looking -x: scene -y is image left
}

TEST(LookAt, TopViewUsesSceneYAsImageUp) {
  const Eigen::Isometry3d T = look_at({0, 0, 1}, {0, 0, 0});
  EXPECT_TRUE(T.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_LT(T.linear().col(1).y(), -0.999);  // image -y = scene +y
}

TEST(ViewArc, PosesLieOnTheArcAndLookAtTheTarget) {
  ViewArc arc;
  arc.target = Eigen::Vector3d(0.1, 0.2, 0.05);
  const std::vector<Eigen::Isometry3d> poses = view_arc_poses(arc, 5);
  ASSERT_EQ(poses.size(), 5u);
  for (const auto& pose : poses) {
    const Eigen::Vector3d offset = pose.translation() - arc.target;
    EXPECT_NEAR(offset.norm(), arc.radius, 1e-12);
    EXPECT_NEAR(std::asin(offset.z() / offset.norm()), arc.elevation, 1e-12);
    EXPECT_NEAR(pose.linear().col(2).dot(-offset.normalized()), 1.0, 1e-12);
  }
  // First and last azimuth span the arc; the middle view is at the arc's azimuth (-y side).
  const Eigen::Vector3d first = poses.front().translation() - arc.target;
  const Eigen::Vector3d last = poses.back().translation() - arc.target;
  const double between = std::acos(first.head<2>().normalized().dot(last.head<2>().normalized()));
  EXPECT_NEAR(between, arc.span, 1e-9);
  const Eigen::Vector3d middle = poses[2].translation() - arc.target;
  EXPECT_NEAR(middle.x(), 0.0, 1e-12);
  EXPECT_LT(middle.y(), 0.0);
}

}  // namespace
}  // namespace primgrasp
