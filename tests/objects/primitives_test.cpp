#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/primitives.hpp>

#include "support/random_primitives.hpp"

namespace primgrasp {
namespace {

using ::testing::HasSubstr;
using testing::kPrimitiveKinds;
using testing::random_motion;
using testing::random_primitive;
using ::testing::ThrowsMessage;

Eigen::Vector3d random_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

TEST(Primitives, TypeNamesAreTheSceneFileNames) {
  EXPECT_EQ(type_name(Sphere{}), "sphere");
  EXPECT_EQ(type_name(Cylinder{}), "cylinder");
  EXPECT_EQ(type_name(Cone{}), "cone");
  EXPECT_EQ(type_name(Box{}), "box");
  EXPECT_EQ(type_name(PlanePatch{}), "plane");
}

TEST(SignedDistance, InvariantUnderRigidMotion) {
  std::mt19937_64 rng(1);
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 50; ++i) {
      const Primitive p = random_primitive(kind, rng);
      const Eigen::Isometry3d T = random_motion(rng);
      const Primitive moved = transformed(p, T);
      for (int j = 0; j < 20; ++j) {
        const Eigen::Vector3d x = random_point(rng);
        EXPECT_NEAR(signed_distance(moved, T * x), signed_distance(p, x), 1e-12);
        EXPECT_LT((outward_normal(moved, T * x) - T.linear() * outward_normal(p, x)).norm(), 1e-9);
        EXPECT_LT((closest_surface_point(moved, T * x) - T * closest_surface_point(p, x)).norm(),
                  1e-12);
      }
      EXPECT_NEAR(volume(moved), volume(p), 1e-15);
      EXPECT_LT((centroid(moved) - T * centroid(p)).norm(), 1e-12);
      const Eigen::Vector3d x = random_point(rng);
      EXPECT_NEAR(max_distance_to_surface(moved, T * x), max_distance_to_surface(p, x), 1e-12);
    }
}

TEST(SignedDistance, ClosestPointIsOnTheSurfaceAtThatDistance) {
  std::mt19937_64 rng(2);
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 200; ++i) {
      const Primitive p = random_primitive(kind, rng);
      const Eigen::Vector3d x = random_point(rng);
      const Eigen::Vector3d q = closest_surface_point(p, x);
      EXPECT_NEAR(std::abs(signed_distance(p, q)), 0.0, 1e-12);
      EXPECT_NEAR((q - x).norm(), std::abs(signed_distance(p, x)), 1e-12);
    }
}

TEST(SignedDistance, AnalyticCases) {
  const Sphere s{{1, 0, 0}, 0.5};
  EXPECT_DOUBLE_EQ(signed_distance(s, {1, 0, 0}), -0.5);
  EXPECT_DOUBLE_EQ(signed_distance(s, {3, 0, 0}), 1.5);

  const Cylinder c{{0, 0, 0}, {0, 0, 1}, 0.1, 0.4};
  EXPECT_NEAR(signed_distance(c, {0, 0, 0}), -0.1, 1e-15);
  EXPECT_NEAR(signed_distance(c, {0, 0, 0.25}), 0.05, 1e-15);
  EXPECT_NEAR(signed_distance(c, {0.3, 0, 0}), 0.2, 1e-15);
  EXPECT_NEAR(signed_distance(c, {0.4, 0, 0.6}), std::hypot(0.3, 0.4), 1e-15);  // beyond the rim
  EXPECT_NEAR(signed_distance(c, {0, 0.05, 0.19}), -0.01, 1e-15);               // nearest the cap

  const Box b{{0, 0, 0}, {0.2, 0.4, 0.6}, Eigen::Quaterniond::Identity()};
  EXPECT_NEAR(signed_distance(b, {0, 0, 0}), -0.1, 1e-15);
  EXPECT_NEAR(signed_distance(b, {0.2, 0.3, 0.3}), std::sqrt(0.01 + 0.01), 1e-15);
  EXPECT_NEAR(signed_distance(b, {0, 0, 0.5}), 0.2, 1e-15);

  // Cone of half-angle 45 deg, apex at the origin, axis +z, frustum z in [0.1, 0.3].
  const Cone k{{0, 0, 0}, {0, 0, 1}, M_PI / 4, 0.1, 0.2};
  EXPECT_NEAR(signed_distance(k, {0, 0, 0.2}), -0.1, 1e-12);   // both caps at 0.1, side 0.2/sqrt2
  EXPECT_NEAR(signed_distance(k, {0.2, 0, 0.2}), 0.0, 1e-12);  // on the side
  EXPECT_NEAR(signed_distance(k, {0.3, 0, 0.2}), 0.1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(signed_distance(k, {0, 0, 0}), 0.1, 1e-12);  // below the near cap
  EXPECT_NEAR(signed_distance(k, {0.5, 0, 0.4}), std::hypot(0.2, 0.1), 1e-12);  // beyond rim
  // A full cone: the apex is a point of its surface.
  const Cone tip{{0, 0, 0}, {0, 0, 1}, M_PI / 4, 0.0, 0.2};
  EXPECT_NEAR(signed_distance(tip, {0, 0, -0.1}), 0.1, 1e-12);
  EXPECT_NEAR(signed_distance(tip, {0, 0, 0.1}), -0.1 / std::sqrt(2.0), 1e-12);

  // Plane patch: the face is the +normal side of a thin slab.
  const PlanePatch pl{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.2, 0.1};
  EXPECT_NEAR(signed_distance(pl, {0, 0, 0.05}), 0.05, 1e-15);
  EXPECT_NEAR(signed_distance(pl, {0, 0, -kPlanePatchThickness - 0.01}), 0.01, 1e-15);
  EXPECT_NEAR(signed_distance(pl, {0.15, 0, 0}), 0.05, 1e-15);
}

TEST(SignedDistance, SignMatchesInsideTest) {
  // Inside the solid iff a point lies within the analytic inequality of its type.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const Cone k{{0, 0, 0}, {0, 0, 1}, 0.5, 0.05, 0.15};
  const Cylinder c{{0, 0, 0}, {0, 0, 1}, 0.08, 0.2};
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng) + 0.1);
    const double rho = x.head<2>().norm();
    const bool in_cone = x.z() > 0.05 && x.z() < 0.2 && rho < x.z() * std::tan(0.5);
    EXPECT_EQ(signed_distance(k, x) < 0.0, in_cone);
    const bool in_cyl = std::abs(x.z()) < 0.1 && rho < 0.08;
    EXPECT_EQ(signed_distance(c, x) < 0.0, in_cyl);
  }
}

TEST(OutwardNormal, IsTheGradientOfTheSignedDistance) {
  // Central differences away from edges and the medial axis, where the gradient is smooth: there
  // the finite-difference gradient is a unit vector and must equal the normal.
  std::mt19937_64 rng(4);
  const double h = 1e-7;
  int compared = 0;
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 300; ++i) {
      const Primitive p = random_primitive(kind, rng, 0.05, 0.5);
      const Eigen::Vector3d x = random_point(rng);
      Eigen::Vector3d g;
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d[a] = h;
        g[a] = (signed_distance(p, x + d) - signed_distance(p, x - d)) / (2 * h);
      }
      if (std::abs(g.norm() - 1.0) > 1e-5) continue;  // a kink of the distance field
      ++compared;
      EXPECT_LT((g - outward_normal(p, x)).norm(), 1e-4) << type_name(p);
    }
  EXPECT_GT(compared, 1500);
}

TEST(OutwardNormal, OnTheSurfaceIsTheFaceNormal) {
  const Cylinder c{{0, 0, 0}, {0, 0, 1}, 0.1, 0.4};
  EXPECT_LT((outward_normal(c, {0.1, 0, 0}) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((outward_normal(c, {0.05, 0, 0.2}) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((outward_normal(c, {0.0, 0.01, -0.199}) + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  const Cone k{{0, 0, 0}, {0, 0, 1}, M_PI / 4, 0.1, 0.2};
  const Eigen::Vector3d side = Eigen::Vector3d(1, 0, -1).normalized();
  EXPECT_LT((outward_normal(k, {0.2, 0, 0.2}) - side).norm(), 1e-12);
  const Box b{{0, 0, 0}, {0.2, 0.4, 0.6}, Eigen::Quaterniond::Identity()};
  EXPECT_LT((outward_normal(b, {0.0, -0.2, 0.1}) + Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(Volume, AnalyticCases) {
  EXPECT_NEAR(volume(Sphere{{0, 0, 0}, 0.1}), 4.0 / 3.0 * M_PI * 1e-3, 1e-15);
  EXPECT_NEAR(volume(Cylinder{{0, 0, 0}, {0, 0, 1}, 0.1, 0.2}), M_PI * 0.01 * 0.2, 1e-15);
  // Full cone: pi r^2 h / 3, r = h tan a.
  EXPECT_NEAR(volume(Cone{{0, 0, 0}, {0, 0, 1}, M_PI / 4, 0.0, 0.3}), M_PI * 0.09 * 0.3 / 3, 1e-14);
  // Frustum = big cone minus the small one cut off.
  const double big = M_PI * 0.09 * 0.3 / 3, small = M_PI * 0.01 * 0.1 / 3;
  EXPECT_NEAR(volume(Cone{{0, 0, 0}, {0, 0, 1}, M_PI / 4, 0.1, 0.2}), big - small, 1e-14);
  EXPECT_NEAR(volume(Box{{0, 0, 0}, {0.1, 0.2, 0.3}, Eigen::Quaterniond::Identity()}), 0.006,
              1e-15);
  EXPECT_EQ(volume(PlanePatch{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.1, 0.1}), 0.0);
}

TEST(Centroid, ConeFrustumByDecomposition) {
  // Frustum centroid = (V_big c_big - V_small c_small) / (V_big - V_small), full cones at 3h/4
  // from their apex.
  const Cone frustum{{0, 0, 0}, {0, 0, 1}, 0.4, 0.05, 0.1};
  const Cone big{{0, 0, 0}, {0, 0, 1}, 0.4, 0.0, 0.15};
  const Cone small{{0, 0, 0}, {0, 0, 1}, 0.4, 0.0, 0.05};
  EXPECT_NEAR(centroid(big).z(), 0.75 * 0.15, 1e-15);
  const double expected =
      (volume(big) * 0.75 * 0.15 - volume(small) * 0.75 * 0.05) / (volume(big) - volume(small));
  EXPECT_NEAR(centroid(frustum).z(), expected, 1e-14);
}

TEST(MaxDistanceToSurface, AnalyticCases) {
  EXPECT_NEAR(max_distance_to_surface(Sphere{{0, 0, 0}, 0.1}, {0.05, 0, 0}), 0.15, 1e-15);
  const Cylinder c{{0, 0, 0}, {0, 0, 1}, 0.03, 0.08};
  EXPECT_NEAR(max_distance_to_surface(c, {0, 0, 0}), std::hypot(0.03, 0.04), 1e-15);
  EXPECT_NEAR(max_distance_to_surface(c, {0.01, 0, 0.04}), std::hypot(0.04, 0.08), 1e-15);
  const Box b{{0, 0, 0}, {0.06, 0.08, 0.1}, Eigen::Quaterniond::Identity()};
  EXPECT_NEAR(max_distance_to_surface(b, {0, 0, 0}), std::sqrt(0.0009 + 0.0016 + 0.0025), 1e-15);
  // Plane patch: the far corner of its slab.
  const PlanePatch pl{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.2, 0.1};
  EXPECT_NEAR(max_distance_to_surface(pl, {0, 0, 0}),
              std::sqrt(0.01 + 0.0025 + kPlanePatchThickness * kPlanePatchThickness), 1e-15);
  // Full cone about its centroid: the base rim (r = h tan a at h/4 below) or the apex (3h/4).
  const Cone k{{0, 0, 0}, {0, 0, 1}, 0.2, 0.0, 0.2};
  const double r = 0.2 * std::tan(0.2);
  EXPECT_NEAR(max_distance_to_surface(k, centroid(k)), std::max(0.15, std::hypot(0.05, r)), 1e-15);
}

TEST(MaxDistanceToSurface, BoundsEverySurfacePointAndIsAttained) {
  std::mt19937_64 rng(5);
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 30; ++i) {
      const Primitive p = random_primitive(kind, rng);
      const Eigen::Vector3d x = random_point(rng);
      const double m = max_distance_to_surface(p, x);
      double sampled = 0.0;
      for (int j = 0; j < 400; ++j) {
        const Eigen::Vector3d far = x + 10.0 * testing::random_unit(rng);
        // The nearest surface point seen from far away along a direction is an extreme point.
        sampled = std::max(sampled, (closest_surface_point(p, far) - x).norm());
      }
      EXPECT_LE(sampled, m + 1e-12);
      EXPECT_GT(sampled, 0.9 * m) << type_name(p);
    }
}

TEST(BoundingBox, ContainsTheSolidAndTouchesIt) {
  std::mt19937_64 rng(6);
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 20; ++i) {
      const Primitive p = random_primitive(kind, rng);
      const Eigen::AlignedBox3d box = bounding_box(p);
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d lo = box.center(), hi = box.center();
        lo[a] = box.min()[a] - 1e3;
        hi[a] = box.max()[a] + 1e3;
        // The closest point seen from far along an axis sits on the box's face.
        EXPECT_NEAR(closest_surface_point(p, hi)[a], box.max()[a], 2e-3 * box.sizes()[a] + 1e-9);
        EXPECT_NEAR(closest_surface_point(p, lo)[a], box.min()[a], 2e-3 * box.sizes()[a] + 1e-9);
      }
    }
}

TEST(Validate, MessagesNameFieldRuleAndValue) {
  Primitive s = Sphere{{0, 0, 0}, -0.02};
  EXPECT_THAT([&] { validate(s, "scene.json: objects[0].primitives[1]"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "scene.json: objects[0].primitives[1]: radius: must be positive, got -0.02")));
  Primitive c = Cylinder{{0, 0, 0}, {0, 0, 0}, 0.1, 0.1};
  EXPECT_THAT([&] { validate(c, "x", true); },
              ThrowsMessage<InputError>(HasSubstr("x: axis: must be non-zero, got [0, 0, 0]")));
  Primitive c2 = Cylinder{{0, 0, 0}, {0, 0, 2}, 0.1, 0.1};
  EXPECT_THAT([&] { validate(c2, "x"); },
              ThrowsMessage<InputError>(HasSubstr("axis: must be a unit vector")));
  validate(c2, "x", true);
  EXPECT_NEAR(std::get<Cylinder>(c2).axis.z(), 1.0, 1e-15);
  Primitive k = Cone{{0, 0, 0}, {0, 0, 1}, 2.0, 0.0, 0.1};
  EXPECT_THAT([&] { validate(k, "x"); },
              ThrowsMessage<InputError>(HasSubstr("half_angle: must be in (0, pi/2) rad, got 2")));
  Primitive n = Sphere{{0, std::nan(""), 0}, 0.1};
  EXPECT_THAT([&] { validate(n, "x"); },
              ThrowsMessage<InputError>(HasSubstr("center: must be finite, got [0, nan, 0]")));
  Primitive pl = PlanePatch{{0, 0, 0}, {0, 0, 1}, {0, 0, 1}, 0.1, 0.1};
  EXPECT_THAT([&] { validate(pl, "x"); },
              ThrowsMessage<InputError>(HasSubstr("x_axis: must be perpendicular to normal")));
  Primitive b = Box{{0, 0, 0}, {0.1, 0, 0.1}, Eigen::Quaterniond::Identity()};
  EXPECT_THAT([&] { validate(b, "x"); },
              ThrowsMessage<InputError>(HasSubstr("size: every edge length must be positive")));
}

}  // namespace
}  // namespace primgrasp
