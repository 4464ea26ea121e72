#include "heuristic.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <random>

#include "support/random_primitives.hpp"

namespace primgrasp {
namespace {

using Eigen::Vector3d;
using ::testing::HasSubstr;

Object object_of(const Primitive& primitive, const std::string& name = "thing") {
  Object object;
  object.name = name;
  object.primitives.push_back(primitive);
  return object;
}

HeuristicRequest on_table() {
  HeuristicRequest request;
  request.table = Table{Vector3d::UnitZ(), 0.0};
  return request;
}

/// The palm frame is a proper rotation and the thumb is perpendicular to the approach.
void expect_proper(const GraspCandidate& c) {
  const Eigen::Matrix3d R = c.start_pose.linear();
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12)) << c.label;
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << c.label;
}

TEST(Heuristic, StandingCylinderFromTheViewingDirection) {
  // The bottle of Table 5.2: a standing cylinder, cylindrical pre-grasp from the camera side.
  const Cylinder bottle{Vector3d(0, 0, 0.075), Vector3d::UnitZ(), 0.035, 0.15};
  const GraspCandidate c = heuristic_grasp(object_of(bottle), on_table());
  expect_proper(c);
  EXPECT_EQ(c.pregrasp, Pregrasp::Cylindrical);
  EXPECT_EQ(c.label, "heuristic cylinder standing side");
  // Default view (-1, 0, -1) projected on the table: approach -x, from the +x side.
  EXPECT_LT((c.approach() - Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((c.surface_point - Vector3d(0.035, 0, 0.075)).norm(), 1e-9);
  EXPECT_LT((c.start_pose.translation() - Vector3d(0.115, 0, 0.075)).norm(), 1e-9);
  EXPECT_NEAR(c.thumb_direction().z(), 0.0, 1e-12);  // thumb horizontal: wraps the axis
  EXPECT_FALSE(c.max_approach.has_value());

  HeuristicRequest from_y = on_table();
  from_y.view_direction = Vector3d(0.0, -2.0, -1.0);  // camera on the +y side
  EXPECT_LT((heuristic_grasp(object_of(bottle), from_y).approach() - Vector3d(0, -1, 0)).norm(),
            1e-12);
}

TEST(Heuristic, LargeSphereSphericalFromTheTop) {
  const Sphere ball{Vector3d(0, 0, 0.11), 0.11};  // the soccer ball
  const GraspCandidate c = heuristic_grasp(object_of(ball), on_table());
  expect_proper(c);
  EXPECT_EQ(c.pregrasp, Pregrasp::Spherical);
  EXPECT_EQ(c.label, "heuristic sphere top");
  EXPECT_LT((c.approach() - Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((c.surface_point - Vector3d(0, 0, 0.22)).norm(), 1e-9);
  EXPECT_LT((c.start_pose.translation() - Vector3d(0, 0, 0.30)).norm(), 1e-9);
  EXPECT_FALSE(c.max_approach.has_value());  // its top is higher than the fingers reach
  // The thumb points away from the camera (along the projected view, -x).
  EXPECT_LT((c.thumb_direction() - Vector3d(-1, 0, 0)).norm(), 1e-12);
}

TEST(Heuristic, SmallSphereCylindricalFromTheTopAndRaised) {
  // The massage ball (r 3 cm): cylindrical pre-grasp from the top (Table 5.2). Its top is
  // 60 mm above the table, lower than the 115 mm the open fingers reach: the palm closes at
  // 115 mm instead, approaching at most the standoff.
  const Sphere massage_ball{Vector3d(0.1, 0.2, 0.03), 0.03};
  const GraspCandidate c = heuristic_grasp(object_of(massage_ball), on_table());
  expect_proper(c);
  EXPECT_EQ(c.pregrasp, Pregrasp::Cylindrical);
  EXPECT_EQ(c.label, "heuristic sphere small top raised");
  EXPECT_LT((c.approach() - Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((c.surface_point - Vector3d(0.1, 0.2, 0.06)).norm(), 1e-9);
  EXPECT_LT((c.start_pose.translation() - Vector3d(0.1, 0.2, 0.115 + 0.08)).norm(), 1e-9);
  ASSERT_TRUE(c.max_approach.has_value());
  EXPECT_DOUBLE_EQ(*c.max_approach, 0.08);
  // Without a table nothing is raised.
  const GraspCandidate free = heuristic_grasp(object_of(massage_ball));
  EXPECT_FALSE(free.max_approach.has_value());
  EXPECT_LT((free.start_pose.translation() - Vector3d(0.1, 0.2, 0.14)).norm(), 1e-9);
  // Just above the threshold radius: spherical.
  EXPECT_EQ(heuristic_grasp(object_of(Sphere{Vector3d(0, 0, 0.041), 0.041}), on_table()).pregrasp,
            Pregrasp::Spherical);
}

TEST(Heuristic, LyingCylinderFromTheTopThumbAcrossTheAxis) {
  // The spectacle case: a thin cylinder lying along y on the table.
  const Cylinder spectacle_case{Vector3d(0, 0, 0.025), Vector3d::UnitY(), 0.025, 0.16};
  const GraspCandidate c = heuristic_grasp(object_of(spectacle_case), on_table());
  expect_proper(c);
  EXPECT_EQ(c.pregrasp, Pregrasp::Cylindrical);
  EXPECT_EQ(c.label, "heuristic cylinder lying top raised");
  EXPECT_LT((c.approach() - Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_NEAR(c.thumb_direction().dot(Vector3d::UnitY()), 0.0, 1e-12);  // across the axis
  EXPECT_NEAR(c.thumb_direction().z(), 0.0, 1e-12);
  EXPECT_GT(c.thumb_direction().dot(Vector3d(-1, 0, 0)), 0.99);  // away from the camera
  // Top at 50 mm: raised so the palm closes 115 mm above the table.
  EXPECT_LT((c.surface_point - Vector3d(0, 0, 0.05)).norm(), 1e-9);
  EXPECT_NEAR(c.start_pose.translation().z(), 0.115 + 0.08, 1e-9);
  ASSERT_TRUE(c.max_approach.has_value());

  // A thick lying cylinder (r 6 cm, top at 120 mm) needs no raise.
  const Cylinder log{Vector3d(0, 0, 0.06), Vector3d(1, 1, 0).normalized(), 0.06, 0.3};
  const GraspCandidate thick = heuristic_grasp(object_of(log), on_table());
  EXPECT_EQ(thick.label, "heuristic cylinder lying top");
  EXPECT_NEAR(thick.start_pose.translation().z(), 0.12 + 0.08, 1e-9);
  EXPECT_NEAR(thick.thumb_direction().dot(log.axis), 0.0, 1e-12);

  // Tilted 45 deg from up: still standing (lying means within 30 deg of the table plane).
  const Cylinder leaning{Vector3d(0, 0, 0.1), Vector3d(1, 0, 1).normalized(), 0.03, 0.12};
  EXPECT_EQ(heuristic_grasp(object_of(leaning), on_table()).label,
            "heuristic cylinder standing side");
}

TEST(Heuristic, ConesStandingAndLying) {
  Cone standing;
  standing.apex = Vector3d(0, 0, 0.12);
  standing.axis = Vector3d(0, 0, -1);  // apex up, base on the table
  standing.half_angle = 0.3;
  standing.height = 0.12;
  GraspCandidate c = heuristic_grasp(object_of(standing), on_table());
  expect_proper(c);
  EXPECT_EQ(c.pregrasp, Pregrasp::Cylindrical);
  EXPECT_EQ(c.label, "heuristic cone standing side");
  EXPECT_LT((c.approach() - Vector3d(-1, 0, 0)).norm(), 1e-12);
  // Aimed at the middle of the axis: the slant is 0.06 tan 0.3 from the axis there.
  EXPECT_LT((c.surface_point - Vector3d(0.06 * std::tan(0.3), 0, 0.06)).norm(), 1e-9);
  EXPECT_NEAR(signed_distance(Primitive(standing), c.surface_point), 0.0, 1e-9);

  Cone lying = standing;
  lying.apex = Vector3d(-0.06, 0, 0.03);
  lying.axis = Vector3d::UnitX();
  c = heuristic_grasp(object_of(lying), on_table());
  EXPECT_EQ(c.label, "heuristic cone lying top raised");
  EXPECT_LT((c.approach() - Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_NEAR(c.thumb_direction().dot(Vector3d::UnitX()), 0.0, 1e-12);
}

TEST(Heuristic, PlanePatchAndBoxFromTheViewingDirection) {
  // A box's front face seen by the camera: a vertical patch facing +x.
  const PlanePatch face{Vector3d(0.03, 0, 0.05), Vector3d::UnitX(), Vector3d::UnitY(), 0.08, 0.1};
  GraspCandidate c = heuristic_grasp(object_of(face), on_table());
  expect_proper(c);
  EXPECT_EQ(c.pregrasp, Pregrasp::Cylindrical);
  EXPECT_EQ(c.label, "heuristic plane side");
  EXPECT_LT((c.approach() - Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((c.surface_point - face.center).norm(), 1e-9);

  const Box box{Vector3d(0, 0, 0.05), Vector3d(0.06, 0.08, 0.1), Eigen::Quaterniond::Identity()};
  c = heuristic_grasp(object_of(box), on_table());
  EXPECT_EQ(c.label, "heuristic box side");
  EXPECT_LT((c.surface_point - Vector3d(0.03, 0, 0.05)).norm(), 1e-9);
  EXPECT_NEAR(c.thumb_direction().z(), 0.0, 1e-12);
}

TEST(Heuristic, FlatBoxAndUpwardPatchFromTheTop) {
  // The sponge (examples/scenes/sponge.json): 90 x 60 x 40 mm lying on the table. A side grasp
  // through its middle (20 mm up) put the palm below the table; it lies flat (the vertical
  // axis is the shortest), so from the top, closing across the 60 mm side, raised.
  const Box sponge{Vector3d(0, 0, 0.02), Vector3d(0.09, 0.06, 0.04),
                   Eigen::Quaterniond::Identity()};
  GraspCandidate c = heuristic_grasp(object_of(sponge), on_table());
  expect_proper(c);
  EXPECT_EQ(c.pregrasp, Pregrasp::Cylindrical);
  EXPECT_EQ(c.label, "heuristic box flat top raised");
  EXPECT_LT((c.approach() - Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((c.surface_point - Vector3d(0, 0, 0.04)).norm(), 1e-9);
  EXPECT_NEAR(std::abs(c.thumb_direction().dot(Vector3d::UnitY())), 1.0, 1e-12);
  EXPECT_NEAR(c.start_pose.translation().z(), 0.115 + 0.08, 1e-9);
  ASSERT_TRUE(c.max_approach.has_value());

  // Turned 90 deg about up and standing on its 90 x 40 face (60 mm up): the shortest axis is
  // now horizontal, so it stands: from the side. Turned about up only: still flat, the thumb
  // turns with the short axis (now along x: toward the camera's side).
  Box on_edge = sponge;
  on_edge.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()));
  on_edge.center.z() = 0.03;
  EXPECT_EQ(heuristic_grasp(object_of(on_edge), on_table()).label, "heuristic box side");
  Box turned = sponge;
  turned.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
  c = heuristic_grasp(object_of(turned), on_table());
  EXPECT_EQ(c.label, "heuristic box flat top raised");
  EXPECT_GT(c.thumb_direction().dot(Vector3d(-1, 0, 0)), 0.999);  // away from the camera
  // A cube does not lie flat (no strictly shortest axis): from the side as before.
  const Box cube{Vector3d(0, 0, 0.05), Vector3d(0.1, 0.1, 0.1), Eigen::Quaterniond::Identity()};
  EXPECT_EQ(heuristic_grasp(object_of(cube), on_table()).label, "heuristic box side");

  // A patch facing up (the sponge's top face seen from above): from the top, the thumb along
  // its shorter side.
  const PlanePatch top{Vector3d(0, 0, 0.04), Vector3d::UnitZ(), Vector3d::UnitX(), 0.09, 0.06};
  c = heuristic_grasp(object_of(top), on_table());
  expect_proper(c);
  EXPECT_EQ(c.label, "heuristic plane up top raised");
  EXPECT_LT((c.approach() - Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_NEAR(std::abs(c.thumb_direction().dot(Vector3d::UnitY())), 1.0, 1e-12);
}

TEST(Heuristic, UsesTheFirstPrimitiveUnlessTold) {
  // The cuddly toy (Table 5.2): sphere first, cone second -> spherical.
  Object toy;
  toy.name = "cuddly toy";
  toy.primitives.push_back(Sphere{Vector3d(0, 0, 0.16), 0.05});
  Cone body;
  body.apex = Vector3d(0, 0, 0.2);
  body.axis = Vector3d(0, 0, -1);
  body.half_angle = 0.35;
  body.offset = 0.05;
  body.height = 0.1;
  toy.primitives.push_back(body);
  GraspCandidate c = heuristic_grasp(toy, on_table());
  EXPECT_EQ(c.pregrasp, Pregrasp::Spherical);
  EXPECT_EQ(c.primitive_index, 0u);
  HeuristicRequest second = on_table();
  second.primitive_index = 1;
  c = heuristic_grasp(toy, second);
  EXPECT_EQ(c.pregrasp, Pregrasp::Cylindrical);
  EXPECT_EQ(c.primitive_index, 1u);
}

TEST(Heuristic, MovesRigidlyWithObjectTableAndCamera) {
  std::mt19937_64 rng(21);
  for (int type = 0; type < 6; ++type) {
    for (int trial = 0; trial < 6; ++trial) {
      const Primitive primitive = testing::random_primitive(type, rng, 0.02, 0.2);
      HeuristicRequest request = on_table();
      request.table->offset = 0.05;  // the table below the object frame's origin
      // Random views: straight down (the fallback to the object frame's x, which does not
      // move with the object) has probability zero.
      request.view_direction = testing::random_unit(rng);
      const GraspCandidate original = heuristic_grasp(object_of(primitive), request);
      expect_proper(original);

      const Eigen::Isometry3d T = testing::random_motion(rng);
      HeuristicRequest moved = request;
      moved.table->normal = T.linear() * request.table->normal;
      moved.table->offset = request.table->offset - moved.table->normal.dot(T.translation());
      moved.view_direction = T.linear() * request.view_direction;
      const GraspCandidate c = heuristic_grasp(object_of(transformed(primitive, T)), moved);
      EXPECT_EQ(c.label, original.label);
      EXPECT_EQ(c.pregrasp, original.pregrasp);
      EXPECT_TRUE(c.start_pose.isApprox(T * original.start_pose, 1e-9)) << c.label;
      EXPECT_LT((c.surface_point - T * original.surface_point).norm(), 1e-9) << c.label;
      // first_hit sphere-traces: on a grazing ray it converges slowly and may stop a few
      // micrometres short of the surface (seen with clang -O1, the sanitizer build); the
      // rigid-motion claim itself is the 1e-9 comparison above.
      EXPECT_NEAR(signed_distance(transformed(primitive, T), c.surface_point), 0.0, 1e-5);
    }
  }
}

TEST(Heuristic, BadInputThrowsWithMessage) {
  Object empty;
  empty.name = "ghost";
  EXPECT_THAT([&] { heuristic_grasp(empty); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("heuristic: object 'ghost': primitives: the heuristic needs")));
  const Object ball = object_of(Sphere{Vector3d::Zero(), 0.05}, "ball");
  HeuristicRequest request;
  request.primitive_index = 3;
  EXPECT_THAT(
      [&] { heuristic_grasp(ball, request); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("primitive_index: must be below 1, got 3")));
  request = {};
  request.view_direction.setZero();
  EXPECT_THAT([&] { heuristic_grasp(ball, request); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("view_direction")));
  request = {};
  request.standoff = -1.0;
  EXPECT_THAT([&] { heuristic_grasp(ball, request); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("standoff: must be finite")));
}

}  // namespace
}  // namespace primgrasp
