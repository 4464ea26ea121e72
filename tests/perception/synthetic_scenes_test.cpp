// Acceptance on synthetic ground truth (issue 7): the virtual camera's clouds of single
// primitives, the bottle and two close objects. Tolerances: radius 2 mm, axis 2 deg, centre
// 3 mm (docs/design.md section 8, 1.5 mm noise at 1 m).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <primgrasp/perception/perception.hpp>

#include "synthetic_scene.hpp"

namespace primgrasp::perception {
namespace {

using testing::angle_between_axes_deg;
using testing::object_with;
using testing::render_view;

constexpr double kRadius = 2e-3;
constexpr double kAxisDeg = 2.0;
constexpr double kCenter = 3e-3;

const char* type_of(const Primitive& p) {
  static const char* names[] = {"sphere", "cylinder", "cone", "box", "plane"};
  return names[p.index()];
}

// The single object's best primitive, after checking there is exactly one object.
const Primitive& single_best(const PerceptionResult& result) {
  static const Primitive none = Sphere{};
  EXPECT_EQ(result.objects.size(), 1u) << result.reason;
  if (result.objects.empty() || result.objects[0].primitives.empty()) return none;
  return result.objects[0].primitives[0].primitive;
}

// The single object's best primitive as a cylinder, checked against the view's true one
// (radius, axis, centre); null, with a failure, when it is not a cylinder.
const Cylinder* expect_true_cylinder(const PerceptionResult& result,
                                     const testing::SyntheticView& view) {
  const auto& best = single_best(result);
  const auto* cylinder = std::get_if<Cylinder>(&best);
  if (cylinder == nullptr) {
    ADD_FAILURE() << "the best primitive is a " << type_of(best) << ", not a cylinder";
    return nullptr;
  }
  const auto& expected = std::get<Cylinder>(view.truth[0][0]);
  EXPECT_NEAR(cylinder->radius, expected.radius, kRadius);
  EXPECT_LT(angle_between_axes_deg(cylinder->axis, expected.axis), kAxisDeg);
  EXPECT_LT((cylinder->center - expected.center).norm(), kCenter);
  return cylinder;
}

TEST(SyntheticScenes, SphereIsASphere) {
  const Sphere truth{Eigen::Vector3d(0, 0, 0.05), 0.05};
  const auto view = render_view({object_with("ball", {truth})});
  const auto result = extract(view.cloud);
  const auto& best = single_best(result);
  const auto* sphere = std::get_if<Sphere>(&best);
  ASSERT_NE(sphere, nullptr) << type_of(best);
  const auto& expected = std::get<Sphere>(view.truth[0][0]);
  EXPECT_NEAR(sphere->radius, expected.radius, kRadius);
  EXPECT_LT((sphere->center - expected.center).norm(), kCenter);
}

TEST(SyntheticScenes, UprightCylinderIsACylinder) {
  const Cylinder truth{Eigen::Vector3d(0, 0, 0.06), Eigen::Vector3d::UnitZ(), 0.035, 0.12};
  const auto view = render_view({object_with("can", {truth})});
  const auto result = extract(view.cloud);
  const Cylinder* cylinder = expect_true_cylinder(result, view);
  ASSERT_NE(cylinder, nullptr);
  // Standing on the table: the axis points up, away from it.
  ASSERT_TRUE(result.table);
  EXPECT_GT(cylinder->axis.dot(result.table->normal), 0.99);
}

TEST(SyntheticScenes, LyingCylinderIsACylinder) {
  const Eigen::Vector3d axis(std::cos(0.5), std::sin(0.5), 0.0);
  const Cylinder truth{Eigen::Vector3d(0, 0, 0.03), axis, 0.03, 0.16};
  const auto view = render_view({object_with("tube", {truth})}, Eigen::Vector3d(0, 0, 0.03));
  const auto result = extract(view.cloud);
  EXPECT_NE(expect_true_cylinder(result, view), nullptr);
}

TEST(SyntheticScenes, ConeIsACone) {
  // A frustum standing on its base: apex up, axis down, base radius 0.13 tan 20 deg = 47 mm.
  const double half_angle = 20.0 * M_PI / 180.0;
  const Cone truth{Eigen::Vector3d(0, 0, 0.13), -Eigen::Vector3d::UnitZ(), half_angle, 0.03, 0.10};
  const auto view = render_view({object_with("funnel", {truth})});
  const auto result = extract(view.cloud);
  const auto& best = single_best(result);
  const auto* cone = std::get_if<Cone>(&best);
  ASSERT_NE(cone, nullptr) << type_of(best);
  const auto& expected = std::get<Cone>(view.truth[0][0]);
  EXPECT_LT(angle_between_axes_deg(cone->axis, expected.axis), kAxisDeg);
  EXPECT_GT(cone->axis.dot(expected.axis), 0.0);  // apex -> base
  EXPECT_LT((cone->apex - expected.apex).norm(), kCenter);
  const double base_radius = (cone->offset + cone->height) * std::tan(cone->half_angle);
  EXPECT_NEAR(base_radius, 0.13 * std::tan(half_angle), kRadius);
}

TEST(SyntheticScenes, BoxIsABox) {
  Box truth;
  truth.center = Eigen::Vector3d(0, 0, 0.075);
  truth.size = Eigen::Vector3d(0.08, 0.12, 0.15);
  truth.orientation = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  const auto view = render_view({object_with("carton", {truth})});
  const auto result = extract(view.cloud);
  const auto& best = single_best(result);
  const auto* box = std::get_if<Box>(&best);
  ASSERT_NE(box, nullptr) << type_of(best);
  const auto& expected = std::get<Box>(view.truth[0][0]);
  EXPECT_LT((box->center - expected.center).norm(), kCenter);
  // Each found axis is one of the true axes, with the matching edge length.
  const Eigen::Matrix3d found = box->orientation.toRotationMatrix();
  const Eigen::Matrix3d axes = expected.orientation.toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    int match = 0;
    (axes.transpose() * found.col(i)).cwiseAbs().maxCoeff(&match);
    EXPECT_LT(angle_between_axes_deg(found.col(i), axes.col(match)), kAxisDeg) << "axis " << i;
    EXPECT_NEAR(box->size(i), expected.size(match), kCenter) << "edge " << i;
  }
}

TEST(SyntheticScenes, BottleIsACylinderWithASphereOrConeOnTop) {
  const Cylinder body{Eigen::Vector3d(0, 0, 0.075), Eigen::Vector3d::UnitZ(), 0.035, 0.15};
  const Sphere top{Eigen::Vector3d(0, 0, 0.17), 0.03};
  const auto view = render_view({object_with("bottle", {body, top})}, Eigen::Vector3d(0, 0, 0.1));
  // The visible top is under 30 % of the bottle's points: with the default th1 = 0.3 Algorithm
  // 4.1 stops after the body, so search on down to 10 %.
  PerceptionRequest request;
  request.th1 = 0.1;
  const auto result = extract(view.cloud, request);
  ASSERT_EQ(result.objects.size(), 1u) << result.reason;
  const auto& primitives = result.objects[0].primitives;
  ASSERT_GE(primitives.size(), 2u);
  const auto* cylinder = std::get_if<Cylinder>(&primitives[0].primitive);
  ASSERT_NE(cylinder, nullptr) << type_of(primitives[0].primitive);
  EXPECT_NEAR(cylinder->radius, 0.035, kRadius);
  const auto& expected_body = std::get<Cylinder>(view.truth[0][0]);
  EXPECT_LT(angle_between_axes_deg(cylinder->axis, expected_body.axis), kAxisDeg);
  bool top_found = false;
  const Eigen::Vector3d top_center = std::get<Sphere>(view.truth[0][1]).center;
  for (std::size_t i = 1; i < primitives.size(); ++i) {
    const auto& p = primitives[i].primitive;
    if (const auto* sphere = std::get_if<Sphere>(&p)) {
      top_found |=
          (sphere->center - top_center).norm() < 0.01 && std::abs(sphere->radius - 0.03) < kRadius;
    }
    if (const auto* cone = std::get_if<Cone>(&p)) {
      top_found |= (centroid(*cone) - top_center).norm() < 0.03;
    }
  }
  EXPECT_TRUE(top_found);
}

TEST(SyntheticScenes, TwoObjectsThreeCentimetresApartAreTwoClusters) {
  // Two cans of radius 30 mm with their surfaces 30 mm apart.
  const Cylinder left{Eigen::Vector3d(-0.045, 0, 0.05), Eigen::Vector3d::UnitZ(), 0.03, 0.10};
  const Cylinder right{Eigen::Vector3d(0.045, 0, 0.05), Eigen::Vector3d::UnitZ(), 0.03, 0.10};
  const auto view = render_view({object_with("left", {left}), object_with("right", {right})});
  const auto result = extract(view.cloud);
  ASSERT_EQ(result.objects.size(), 2u) << result.reason;
  for (const auto& object : result.objects) {
    ASSERT_FALSE(object.primitives.empty());
    EXPECT_TRUE(std::holds_alternative<Cylinder>(object.primitives[0].primitive))
        << type_of(object.primitives[0].primitive);
  }
}

TEST(SyntheticScenes, TableIsFoundWithItsTransform) {
  const auto view = render_view({object_with("ball", {Sphere{Eigen::Vector3d(0, 0, 0.05), 0.05}})});
  const auto result = extract(view.cloud);
  ASSERT_TRUE(result.table) << result.reason;
  // The table z = 0 with +z up, in the camera frame.
  const Eigen::Vector3d normal = view.T_camera_scene.linear() * Eigen::Vector3d::UnitZ();
  const double offset = -normal.dot(view.T_camera_scene.translation());
  EXPECT_LT(angle_between_axes_deg(result.table->normal, normal), 0.5);
  EXPECT_GT(result.table->normal.dot(normal), 0.0);
  EXPECT_NEAR(result.table->offset, offset, 2e-3);
  // T_camera_table: +z is the normal, its origin lies on the plane.
  EXPECT_LT((result.T_camera_table.linear().col(2) - result.table->normal).norm(), 1e-9);
  EXPECT_NEAR(result.table->normal.dot(result.T_camera_table.translation()) + result.table->offset,
              0.0, 1e-9);
  EXPECT_TRUE(result.T_camera_table.linear().isUnitary(1e-9));
}

TEST(SyntheticScenes, SameSeedSameResultAtAnyThreadCount) {
  const Cylinder left{Eigen::Vector3d(-0.06, 0, 0.05), Eigen::Vector3d::UnitZ(), 0.03, 0.10};
  const Sphere right{Eigen::Vector3d(0.06, 0, 0.04), 0.04};
  const auto view = render_view({object_with("left", {left}), object_with("right", {right})});
  PerceptionRequest one;
  one.threads = 1;
  PerceptionRequest two = one;
  two.threads = 2;
  const auto a = extract(view.cloud, one);
  const auto b = extract(view.cloud, two);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].indices, b.objects[i].indices);
    ASSERT_EQ(a.objects[i].primitives.size(), b.objects[i].primitives.size());
    for (std::size_t k = 0; k < a.objects[i].primitives.size(); ++k) {
      EXPECT_EQ(a.objects[i].primitives[k].indices, b.objects[i].primitives[k].indices);
    }
  }
}

}  // namespace
}  // namespace primgrasp::perception
