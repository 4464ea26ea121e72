// Property tests of the minimal-set shape models (thesis 4.2.2-4.2.5): exact recovery from
// noise-free samples under many seeded random poses, invariance under rigid motion, the
// degenerate sets, and the distances and normals the support test relies on.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/perception/shape_model.hpp>
#include <random>

#include "cone_surface.hpp"
#include "shape_refinement.hpp"

namespace primgrasp::perception {
namespace {

constexpr int kSamples = 300;
// Noise-free recovery is exact up to rounding of a few conditioned solves.
constexpr double kExact = 1e-7;

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d v(g(rng), g(rng), g(rng));
  return v.normalized();
}

Eigen::Isometry3d random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI * u(rng), random_unit(rng)).toRotationMatrix();
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

struct Oriented {
  Eigen::Vector3d p;
  Eigen::Vector3d n;
};

// A point on a cylinder (axis z through the origin, radius r) at azimuth phi, height z.
Oriented on_cylinder(double r, double phi, double z) {
  const Eigen::Vector3d radial(std::cos(phi), std::sin(phi), 0.0);
  return {r * radial + Eigen::Vector3d(0, 0, z), radial};
}

// A point on a cone (apex at the origin, axis +z, half-angle a) at azimuth phi, axial t > 0.
Oriented on_cone(double a, double phi, double t) {
  const Eigen::Vector3d radial(std::cos(phi), std::sin(phi), 0.0);
  return {t * Eigen::Vector3d::UnitZ() + t * std::tan(a) * radial,
          std::cos(a) * radial - std::sin(a) * Eigen::Vector3d::UnitZ()};
}

double line_distance(const Eigen::Vector3d& point, const Eigen::Vector3d& dir,
                     const Eigen::Vector3d& q) {
  const Eigen::Vector3d v = q - point;
  return (v - v.dot(dir) * dir).norm();
}

TEST(PlaneModel, ThreePointsRecoverThePlaneUnderRandomPoses) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Isometry3d T = random_pose(rng);
    const Eigen::Vector3d n = T.linear().col(2);
    const double d = -n.dot(T.translation());
    const auto plane = plane_from_points(T * Eigen::Vector3d(u(rng), u(rng), 0),
                                         T * Eigen::Vector3d(u(rng), u(rng), 0),
                                         T * Eigen::Vector3d(u(rng), u(rng), 0));
    ASSERT_TRUE(plane);
    const double sign = plane->normal.dot(n) > 0 ? 1.0 : -1.0;
    EXPECT_LT((sign * plane->normal - n).norm(), kExact);
    EXPECT_NEAR(sign * plane->offset, d, kExact);
  }
}

TEST(PlaneModel, CollinearPointsGiveNoPlane) {
  const Eigen::Vector3d a(0.1, 0.2, 0.3), dir(1, 2, -1);
  EXPECT_FALSE(plane_from_points(a, a + 0.1 * dir, a - 0.3 * dir));
  EXPECT_FALSE(plane_from_points(a, a, a));
}

TEST(SphereModel, TwoPairsRecoverTheSphereUnderRandomPoses) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> radius(0.01, 0.3);
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Isometry3d T = random_pose(rng);
    const double r = radius(rng);
    const Eigen::Vector3d n0 = random_unit(rng), n1 = random_unit(rng);
    if (n0.cross(n1).norm() < 0.05) continue;  // nearly parallel: rightly rejected
    const auto sphere =
        sphere_from_pairs(T * (r * n0), T.linear() * n0, T * (r * n1), T.linear() * n1);
    ASSERT_TRUE(sphere) << s;
    EXPECT_LT((sphere->center - T.translation()).norm(), kExact);
    EXPECT_NEAR(sphere->radius, r, kExact);
  }
}

TEST(SphereModel, ParallelNormalsGiveNoSphere) {
  const Eigen::Vector3d n = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_FALSE(sphere_from_pairs(Eigen::Vector3d(0, 0, 0), n, Eigen::Vector3d(0, 0, 0.1), n));
}

TEST(CylinderModel, TwoPairsRecoverTheCylinderUnderRandomPoses) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> radius(0.01, 0.2), angle(0.0, 2 * M_PI), z(-0.2, 0.2);
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Isometry3d T = random_pose(rng);
    const double r = radius(rng);
    const double phi0 = angle(rng), phi1 = angle(rng);
    if (std::abs(std::sin(phi1 - phi0)) < 0.05) continue;  // parallel normals
    const Oriented a = on_cylinder(r, phi0, z(rng)), b = on_cylinder(r, phi1, z(rng));
    const auto cylinder = cylinder_from_pairs(T * a.p, T.linear() * a.n, T * b.p, T.linear() * b.n);
    ASSERT_TRUE(cylinder) << s;
    const Eigen::Vector3d axis = T.linear().col(2);
    EXPECT_LT(cylinder->axis.cross(axis).norm(), kExact);
    EXPECT_LT(line_distance(T.translation(), axis, cylinder->point), kExact);
    EXPECT_NEAR(cylinder->radius, r, kExact);
  }
}

TEST(CylinderModel, ParallelNormalsGiveNoCylinder) {
  const Oriented a = on_cylinder(0.05, 0.3, 0.0), b = on_cylinder(0.05, 0.3, 0.1);
  EXPECT_FALSE(cylinder_from_pairs(a.p, a.n, b.p, b.n));
}

TEST(ConeModel, ThreePairsRecoverTheConeUnderRandomPoses) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> half_angle(0.1, 1.2), angle(0.0, 2 * M_PI), t(0.02, 0.3);
  int recovered = 0;
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Isometry3d T = random_pose(rng);
    const double a = half_angle(rng);
    Oriented q[3];
    for (auto& o : q) o = on_cone(a, angle(rng), t(rng));
    // Tangent planes of nearly equal azimuth do not meet in one point.
    const double triple = q[0].n.dot(q[1].n.cross(q[2].n));
    if (std::abs(triple) < 1e-2) continue;
    const auto cone = cone_from_pairs(T * q[0].p, T.linear() * q[0].n, T * q[1].p,
                                      T.linear() * q[1].n, T * q[2].p, T.linear() * q[2].n);
    ASSERT_TRUE(cone) << s;
    EXPECT_LT((cone->apex - T.translation()).norm(), 1e-6);
    EXPECT_LT((cone->axis - T.linear().col(2)).norm(), 1e-6);  // apex -> into the cone
    EXPECT_NEAR(cone->half_angle, a, 1e-6);
    ++recovered;
  }
  EXPECT_GT(recovered, kSamples / 2);
}

TEST(ConeModel, CoplanarNormalsGiveNoCone) {
  // Three points on one generator line share one tangent plane.
  const Oriented a = on_cone(0.4, 1.0, 0.05), b = on_cone(0.4, 1.0, 0.1),
                 c = on_cone(0.4, 1.0, 0.2);
  EXPECT_FALSE(cone_from_pairs(a.p, a.n, b.p, b.n, c.p, c.n));
}

TEST(ConeModel, SignedDistanceIsExactAlongTheNormalAndToTheApex) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> angle(0.0, 2 * M_PI), t(0.02, 0.3), s(-0.005, 0.02);
  const ConeModel cone{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.5};
  for (int k = 0; k < kSamples; ++k) {
    const Oriented o = on_cone(cone.half_angle, angle(rng), t(rng));
    const double step = s(rng);
    EXPECT_NEAR(signed_distance(cone, o.p + step * o.n), step, 1e-12);
    EXPECT_LT((surface_normal(cone, o.p + step * o.n) - o.n).norm(), 1e-9);
  }
  // Behind the apex the nearest surface point is the apex.
  const Eigen::Vector3d behind(0.01, 0.0, -0.1);
  EXPECT_NEAR(signed_distance(cone, behind), behind.norm(), 1e-12);
}

TEST(ConeSurface, SupportIsTheDistanceAndNormalTestOfTheCone) {
  // The shape search's per-point form of a cone must decide support exactly as the cone's
  // own distance and normal do, at the inlier band's edges and behind the apex.
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> u(-0.3, 0.3), angle(0.1, 1.3);
  const double inlier_distance = 0.01, cos_alpha = std::cos(0.3);
  int supported = 0, refused = 0;
  for (int k = 0; k < 20 * kSamples; ++k) {
    const ConeModel cone{Eigen::Vector3d(u(rng), u(rng), u(rng)), random_unit(rng), angle(rng)};
    const ConeSurface surface(cone);
    const Eigen::Vector3d p = cone.apex + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d n = random_unit(rng);
    const bool expected = std::abs(signed_distance(cone, p)) < inlier_distance &&
                          std::abs(surface_normal(cone, p).dot(n)) >= cos_alpha;
    EXPECT_EQ(surface.supports(p, n, inlier_distance, cos_alpha), expected);
    EXPECT_EQ(surface.signed_distance(p), signed_distance(cone, p));
    // A point on the surface, its normal the surface's: supported.
    const Eigen::Vector3d on = p - signed_distance(cone, p) * surface_normal(cone, p);
    if (surface.supports(on, surface_normal(cone, on), inlier_distance, cos_alpha)) {
      ++supported;
    } else {
      ++refused;
    }
  }
  EXPECT_GT(supported, 10 * kSamples);  // all but points projected onto the apex region
  EXPECT_LT(refused, supported);
}

TEST(ShapeModel, DistancesAreInvariantUnderRigidMotion) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const std::vector<ShapeModel> shapes = {
      PlaneModel{Eigen::Vector3d(0, 0.6, 0.8), 0.1},
      SphereModel{Eigen::Vector3d(0.1, 0, 0.2), 0.05},
      CylinderModel{Eigen::Vector3d(0, 0.1, 0), Eigen::Vector3d(1, 0, 0), 0.04},
      ConeModel{Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(0, 0, -1), 0.3}};
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::Isometry3d T = random_pose(rng);
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    for (const auto& shape : shapes) {
      const ShapeModel moved = transformed(shape, T);
      EXPECT_NEAR(signed_distance(moved, T * p), signed_distance(shape, p), 1e-12);
      EXPECT_LT((surface_normal(moved, T * p) - T.linear() * surface_normal(shape, p)).norm(),
                1e-9);
      EXPECT_EQ(shape_type(moved), shape_type(shape));
    }
  }
}

TEST(ShapeModel, MinimalSetsCommuteWithRigidMotion) {
  // Fitting moved samples gives the moved fit (the models use no fixed frame).
  std::mt19937_64 rng(17);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Isometry3d T = random_pose(rng);
    const Oriented a = on_cylinder(0.05, 0.2, 0.0), b = on_cylinder(0.05, 1.9, 0.07);
    const auto fit = cylinder_from_pairs(a.p, a.n, b.p, b.n);
    const auto moved = cylinder_from_pairs(T * a.p, T.linear() * a.n, T * b.p, T.linear() * b.n);
    ASSERT_TRUE(fit && moved);
    const auto expected = std::get<CylinderModel>(transformed(*fit, T));
    EXPECT_LT(moved->axis.cross(expected.axis).norm(), 1e-9);
    EXPECT_LT(line_distance(expected.point, expected.axis, moved->point), 1e-9);
    EXPECT_NEAR(moved->radius, expected.radius, 1e-12);
  }
}

TEST(ShapeModel, SupportNeedsDistanceAndNormal) {
  const SphereModel sphere{Eigen::Vector3d::Zero(), 0.1};
  const double cos_alpha = std::cos(20.0 * M_PI / 180.0);
  const Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  EXPECT_TRUE(supports(sphere, Eigen::Vector3d(0.102, 0, 0), n, 0.004, cos_alpha));
  EXPECT_FALSE(supports(sphere, Eigen::Vector3d(0.105, 0, 0), n, 0.004, cos_alpha));
  const Eigen::Vector3d tilted = Eigen::Vector3d(1, 0.5, 0).normalized();  // 26.6 deg off
  EXPECT_FALSE(supports(sphere, Eigen::Vector3d(0.1, 0, 0), tilted, 0.004, cos_alpha));
  EXPECT_TRUE(supports(sphere, Eigen::Vector3d(0.1, 0, 0), -n, 0.004, cos_alpha));  // either side
}

TEST(ShapeRefinement, RecoversEachTypeFromAPerturbedStart) {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> angle(0.0, M_PI), z(0.02, 0.2);
  std::vector<Eigen::Vector3d> cylinder_points, cone_points, sphere_points;
  for (int k = 0; k < 400; ++k) {
    cylinder_points.push_back(on_cylinder(0.04, angle(rng), z(rng)).p);
    cone_points.push_back(on_cone(0.35, angle(rng), z(rng)).p);
    sphere_points.push_back(0.06 * random_unit(rng));
  }
  const auto cylinder = std::get<CylinderModel>(
      refine_shape(CylinderModel{Eigen::Vector3d(0.003, -0.002, 0),
                                 Eigen::Vector3d(0.03, 0, 1).normalized(), 0.037},
                   cylinder_points, 50));
  EXPECT_NEAR(cylinder.radius, 0.04, 1e-6);
  EXPECT_LT(cylinder.axis.cross(Eigen::Vector3d::UnitZ()).norm(), 1e-6);
  const auto cone =
      std::get<ConeModel>(refine_shape(ConeModel{Eigen::Vector3d(0.002, 0, -0.004),
                                                 Eigen::Vector3d(0.02, 0.01, 1).normalized(), 0.33},
                                       cone_points, 50));
  EXPECT_NEAR(cone.half_angle, 0.35, 1e-6);
  EXPECT_LT(cone.apex.norm(), 1e-6);
  const auto sphere = std::get<SphereModel>(
      refine_shape(SphereModel{Eigen::Vector3d(0.004, 0.001, 0), 0.055}, sphere_points, 50));
  EXPECT_NEAR(sphere.radius, 0.06, 1e-7);
  EXPECT_LT(sphere.center.norm(), 1e-7);
  const auto plane =
      std::get<PlaneModel>(refine_shape(PlaneModel{Eigen::Vector3d(0.05, 0, 1).normalized(), 0.01},
                                        {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                         Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 1, 0)},
                                        10));
  EXPECT_LT((plane.normal - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(plane.offset, 0.0, 1e-12);
}

}  // namespace
}  // namespace primgrasp::perception
