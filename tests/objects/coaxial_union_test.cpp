// The exact moments of coaxial unions of solids of revolution: analytic cases, agreement with
// the overlap integrator, invariance under rigid motion; and mass_properties(object)'s exact
// shortcuts (contained primitives) against the integrator.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <primgrasp/objects/coaxial_union.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/scene.hpp>
#include <random>

#include "support/random_primitives.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Inertia per unit density about the centroid of a solid of revolution about `d`.
Matrix3d revolution_inertia(const Vector3d& d, double axial, double transverse) {
  return transverse * (Matrix3d::Identity() - d * d.transpose()) + axial * d * d.transpose();
}

// Relative difference of two inertia tensors (Frobenius).
double relative_difference(const Matrix3d& a, const Matrix3d& b) {
  return (a - b).norm() / b.norm();
}

double cylinder_volume(double r, double h) { return M_PI * r * r * h; }

TEST(CoaxialUnion, SingleMembersHaveTheirTextbookMoments) {
  const double r = 0.04, h = 0.1;
  const Vector3d z = Vector3d::UnitZ();
  // Cylinder: I_axial = V r^2 / 2, I_transverse = V (3 r^2 + h^2) / 12.
  const auto cyl = coaxial_union_moments({Cylinder{{0.1, 0.2, 0.3}, z, r, h}});
  ASSERT_TRUE(cyl.has_value());
  const double vc = cylinder_volume(r, h);
  EXPECT_NEAR(cyl->volume / vc, 1.0, 1e-14);
  EXPECT_LT((cyl->centroid - Vector3d(0.1, 0.2, 0.3)).norm(), 1e-15);
  EXPECT_LT(relative_difference(
                cyl->inertia, revolution_inertia(z, vc * r * r / 2, vc * (3 * r * r + h * h) / 12)),
            1e-13);
  // Ball: 2/5 V R^2 about any axis.
  const auto ball = coaxial_union_moments({Sphere{{0, 0, 0.5}, r}});
  ASSERT_TRUE(ball.has_value());
  const double vs = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(ball->volume / vs, 1.0, 1e-14);
  EXPECT_LT(relative_difference(ball->inertia, 0.4 * vs * r * r * Matrix3d::Identity()), 1e-13);
  // Full cone of base radius R, height h, tip at the apex: centroid 3h/4 from the tip,
  // I_axial = 3/10 V R^2, I_transverse = 3/20 V R^2 + 3/80 V h^2 about the centroid.
  const double angle = 0.4, base = h * std::tan(angle);
  const Vector3d down = -Vector3d::UnitY();
  const auto cone = coaxial_union_moments({Cone{{0, 0.1, 0}, down, angle, 0.0, h}});
  ASSERT_TRUE(cone.has_value());
  const double vk = M_PI * base * base * h / 3;
  EXPECT_NEAR(cone->volume / vk, 1.0, 1e-14);
  EXPECT_LT((cone->centroid - Vector3d(0, 0.1 - 0.75 * h, 0)).norm(), 1e-15);
  EXPECT_LT(relative_difference(cone->inertia,
                                revolution_inertia(down, 0.3 * vk * base * base,
                                                   vk * (0.15 * base * base + 3.0 / 80 * h * h))),
            1e-13);
  // A frustum: the analytic volume and centroid of primitives.cpp.
  const Cone frustum{{0, 0, 0}, Vector3d(1, 1, 0).normalized(), 0.3, 0.05, 0.07};
  const auto f = coaxial_union_moments({frustum});
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->volume / volume(frustum), 1.0, 1e-14);
  EXPECT_LT((f->centroid - centroid(frustum)).norm(), 1e-15);
}

TEST(CoaxialUnion, SphereInsideABiggerCylinderIsTheCylinder) {
  const double r = 0.035, h = 0.15;
  const Cylinder cylinder{{0, 0, 0.075}, {0, 0, 1}, r, h};
  const auto m = coaxial_union_moments({Sphere{{0, 0, 0.1}, 0.03}, cylinder});
  ASSERT_TRUE(m.has_value());
  const double v = cylinder_volume(r, h);
  EXPECT_NEAR(m->volume / v, 1.0, 1e-14);
  EXPECT_LT((m->centroid - cylinder.center).norm(), 1e-15);
  EXPECT_LT(relative_difference(m->inertia, revolution_inertia(Vector3d::UnitZ(), v * r * r / 2,
                                                               v * (3 * r * r + h * h) / 12)),
            1e-13);
}

TEST(CoaxialUnion, TouchingAndRepeatedMembersCountOnce) {
  // A ball as wide as the cylinder touches its side along the equator only (the profiles meet
  // at a double root): the union is the cylinder. So is the cylinder taken twice.
  const double r = 0.03, h = 0.1;
  const Cylinder cylinder{{0, 0, 0}, {0, 1, 0}, r, h};
  const double v = cylinder_volume(r, h);
  for (const std::vector<Primitive>& members :
       {std::vector<Primitive>{cylinder, Sphere{{0, 0.01, 0}, r}},
        std::vector<Primitive>{cylinder, cylinder}}) {
    const auto m = coaxial_union_moments(members);
    ASSERT_TRUE(m.has_value());
    EXPECT_NEAR(m->volume / v, 1.0, 1e-14);
    EXPECT_LT(m->centroid.norm(), 1e-15);
  }
}

TEST(CoaxialUnion, SphereCappingACylinderOfTheSameRadiusAddsAHalfBall) {
  // Cylinder z in [0, h], ball of the same radius centred on its top: cylinder + hemisphere.
  const double r = 0.03, h = 0.12;
  const auto m =
      coaxial_union_moments({Cylinder{{0, 0, h / 2}, {0, 0, 1}, r, h}, Sphere{{0, 0, h}, r}});
  ASSERT_TRUE(m.has_value());
  const double vc = cylinder_volume(r, h), vh = 2.0 / 3.0 * M_PI * r * r * r;
  const double zc = h / 2, zh = h + 3.0 * r / 8;  // hemisphere centroid 3r/8 above its base
  const double v = vc + vh, z = (vc * zc + vh * zh) / v;
  EXPECT_NEAR(m->volume / v, 1.0, 1e-14);
  EXPECT_NEAR(m->centroid.z(), z, 1e-15);
  EXPECT_LT(m->centroid.head<2>().norm(), 1e-15);
  // Each part about its own centroid, moved to the union's (parallel axes); the hemisphere's
  // transverse moment about its centroid is 83/320 V r^2.
  const double axial = vc * r * r / 2 + 0.4 * vh * r * r;
  const double transverse = vc * (3 * r * r + h * h) / 12 + vc * (zc - z) * (zc - z) +
                            83.0 / 320 * vh * r * r + vh * (zh - z) * (zh - z);
  EXPECT_LT(
      relative_difference(m->inertia, revolution_inertia(Vector3d::UnitZ(), axial, transverse)),
      1e-12);
}

TEST(CoaxialUnion, DisjointCylindersAreTheSumOfTheirMoments) {
  const Vector3d d = Vector3d(1, -2, 0.5).normalized();
  const Cylinder a{Vector3d(0.1, 0, 0), d, 0.02, 0.05};
  const Cylinder b{Vector3d(0.1, 0, 0) + 0.2 * d, -d, 0.05, 0.1};
  const auto m = coaxial_union_moments({a, b});
  ASSERT_TRUE(m.has_value());
  const double va = cylinder_volume(0.02, 0.05), vb = cylinder_volume(0.05, 0.1);
  EXPECT_NEAR(m->volume / (va + vb), 1.0, 1e-14);
  const Vector3d c = (va * a.center + vb * b.center) / (va + vb);
  EXPECT_LT((m->centroid - c).norm(), 1e-15);
  const double ta = (c - a.center).norm(), tb = (c - b.center).norm();
  const double axial = va * 0.02 * 0.02 / 2 + vb * 0.05 * 0.05 / 2;
  const double transverse = va * (3 * 0.02 * 0.02 + 0.05 * 0.05) / 12 + va * ta * ta +
                            vb * (3 * 0.05 * 0.05 + 0.1 * 0.1) / 12 + vb * tb * tb;
  EXPECT_LT(relative_difference(m->inertia, revolution_inertia(d, axial, transverse)), 1e-12);
}

TEST(CoaxialUnion, OnlyCoaxialSolidsOfRevolutionHaveACommonAxis) {
  const Vector3d z = Vector3d::UnitZ();
  const Cylinder body{{0, 0, 0.05}, z, 0.03, 0.1};
  EXPECT_TRUE(common_axis({body, Sphere{{0, 0, 0.1}, 0.03}}).has_value());
  EXPECT_TRUE(common_axis({body, Cone{{0, 0, 0.2}, -z, 0.3, 0.05, 0.05}}).has_value());
  EXPECT_TRUE(common_axis({Sphere{{0, 0, 0}, 0.1}, Sphere{{0.1, 0.1, 0.1}, 0.05}}).has_value());
  EXPECT_TRUE(common_axis({Sphere{{0, 0, 0}, 0.1}, Sphere{{0, 0, 0}, 0.05}}).has_value());
  EXPECT_FALSE(common_axis({}).has_value());
  EXPECT_FALSE(common_axis({body, Box{{0, 0, 0}, {0.1, 0.1, 0.1}, {1, 0, 0, 0}}}).has_value());
  EXPECT_FALSE(common_axis({body, Sphere{{1e-6, 0, 0.1}, 0.03}}).has_value());
  const Cylinder tilted{{0, 0, 0.05}, Vector3d(1e-6, 0, 1).normalized(), 0.03, 0.1};
  EXPECT_FALSE(common_axis({body, tilted}).has_value());
  EXPECT_FALSE(
      common_axis({Sphere{{0, 0, 0}, 0.1}, Sphere{{0.1, 0, 0}, 0.05}, Sphere{{0.1, 0.1, 0}, 0.05}})
          .has_value());
  EXPECT_FALSE(coaxial_union_moments({body, tilted}).has_value());
  // Within kCoaxialTolerance of the union's size (a 0.16 m diagonal: 1.6e-10 m): rounding.
  EXPECT_TRUE(common_axis({body, Sphere{{1e-12, 0, 0.1}, 0.03}}).has_value());
  EXPECT_FALSE(common_axis({body, Sphere{{1e-9, 0, 0.1}, 0.03}}).has_value());
}

// A union of 2..4 random spheres, cylinders, cones and frusta on a random line, overlapping
// or not.
std::vector<Primitive> random_coaxial_union(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vector3d o(0.3 * u(rng) - 0.15, 0.3 * u(rng) - 0.15, 0.3 * u(rng));
  const Vector3d d = testing::random_unit(rng);
  const int members = 2 + static_cast<int>(rng() % 3);
  std::vector<Primitive> out;
  for (int i = 0; i < members; ++i) {
    const Vector3d at = o + (0.16 * u(rng) - 0.08) * d;
    const double size = 0.01 + 0.05 * u(rng);
    const Vector3d dir = u(rng) < 0.5 ? d : Vector3d(-d);
    switch (rng() % 4) {
      case 0:
        out.push_back(Sphere{at, size});
        break;
      case 1:
        out.push_back(Cylinder{at, dir, size, 0.02 + 0.1 * u(rng)});
        break;
      case 2:
        out.push_back(Cone{at, dir, 0.2 + 0.8 * u(rng), 0.0, 0.02 + 0.08 * u(rng)});
        break;
      default:
        out.push_back(
            Cone{at, dir, 0.2 + 0.6 * u(rng), 0.01 + 0.04 * u(rng), 0.02 + 0.06 * u(rng)});
        break;
    }
  }
  return out;
}

TEST(CoaxialUnion, AgreesWithTheOverlapIntegratorOnRandomUnions) {
  std::mt19937_64 rng(20261214);
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Object o;
    o.primitives = random_coaxial_union(rng);
    const auto exact = coaxial_union_moments(o.primitives);
    ASSERT_TRUE(exact.has_value());
    const MassProperties integrated = mass_properties_by_overlap_integration(o);
    Eigen::AlignedBox3d box;
    for (const Primitive& p : o.primitives) box.extend(bounding_box(p));
    const double size = box.diagonal().norm();
    // The integrator ramps each surface over its finest cubes (1/128 of the overlap region),
    // which counts a little too much overlap: up to 1.5e-4 of the whole on these seeds, where
    // the overlap is most of the union. (A brute-force check, pi r(z)^2 summed over 2e5 slices
    // with r(z) bisected on the signed distance, agreed with the exact path to 2e-5 on every
    // seed and with the integrator only to its 1.5e-4.)
    EXPECT_NEAR(integrated.volume / exact->volume, 1.0, 2e-4);
    EXPECT_LT((integrated.center_of_mass - exact->centroid).norm(), 2e-4 * size);
    // The object's own path is the exact one (or the analytic one, when a member is inside
    // another), within rounding.
    const MassProperties fast = mass_properties(o);
    EXPECT_NEAR(fast.volume / exact->volume, 1.0, 1e-12);
    EXPECT_LT((fast.center_of_mass - exact->centroid).norm(), 1e-12 * size);
    // The max radius is 1-Lipschitz in the centre of mass.
    EXPECT_NEAR(fast.max_radius, integrated.max_radius,
                (fast.center_of_mass - integrated.center_of_mass).norm() + 1e-15);
  }
}

TEST(CoaxialUnion, MomentsMoveWithARigidMotion) {
  std::mt19937_64 rng(77);
  for (int trial = 0; trial < 100; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::vector<Primitive> union_here = random_coaxial_union(rng);
    const Eigen::Isometry3d T = testing::random_motion(rng);
    std::vector<Primitive> union_there;
    for (const Primitive& p : union_here) union_there.push_back(transformed(p, T));
    const auto here = coaxial_union_moments(union_here);
    const auto there = coaxial_union_moments(union_there);
    ASSERT_TRUE(here.has_value());
    ASSERT_TRUE(there.has_value());
    EXPECT_NEAR(there->volume / here->volume, 1.0, 1e-12);
    EXPECT_LT((there->centroid - T * here->centroid).norm(), 1e-12);
    const Matrix3d R = T.linear();
    EXPECT_LT(relative_difference(there->inertia, R * here->inertia * R.transpose()), 1e-10);
    // Symmetric, positive definite.
    EXPECT_LT((there->inertia - there->inertia.transpose()).norm(), 1e-15 * there->inertia.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix3d>(there->inertia).eigenvalues().minCoeff(),
              0.0);
  }
}

TEST(CoaxialUnion, IndependentOfTheMembersOrder) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Primitive> members = random_coaxial_union(rng);
    const auto forward = coaxial_union_moments(members);
    std::reverse(members.begin(), members.end());
    const auto backward = coaxial_union_moments(members);
    ASSERT_TRUE(forward && backward);
    EXPECT_NEAR(backward->volume / forward->volume, 1.0, 1e-12);
    EXPECT_LT((backward->centroid - forward->centroid).norm(), 1e-13);
  }
}

TEST(ObjectMassProperties, ExampleObjectsAgreeWithTheOverlapIntegrator) {
  const fs::path dir = testing::source_dir() / "examples" / "scenes";
  int multi = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    for (const Object& object : load_scene(entry.path()).objects) {
      SCOPED_TRACE(object.name);
      const MassProperties fast = mass_properties(object);
      const MassProperties integrated = mass_properties_by_overlap_integration(object);
      // The documented accuracy of the integrator (object_test's bottle: 2e-5).
      EXPECT_NEAR(fast.volume / integrated.volume, 1.0, 2e-5);
      EXPECT_LT((fast.center_of_mass - integrated.center_of_mass).norm(), 2e-5);
      EXPECT_NEAR(fast.max_radius, integrated.max_radius, 2e-5);
      if (object.primitives.size() > 1) {
        ++multi;
        EXPECT_TRUE(coaxial_union_moments(object.primitives).has_value())
            << "every multi-primitive example is a coaxial union";
      }
    }
  }
  EXPECT_GE(multi, 3);  // bottle, cuddly toy, creme tube
}

TEST(ObjectMassProperties, APrimitiveInsideAnotherAddsNothing) {
  const Box box{{0, 0, 0.05},
                {0.1, 0.08, 0.1},
                Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()))};
  const Sphere ball{{0, 0, 0.05}, 0.2};
  const Cylinder rod{{0.01, 0, 0.05}, Vector3d(1, 1, 0).normalized(), 0.005, 0.05};
  const Cone cone{{0, 0, 0.02}, Vector3d::UnitZ(), 0.2, 0.01, 0.05};
  struct Case {
    std::vector<Primitive> members;
    Primitive whole;
  };
  const std::vector<Case> cases = {
      {{box, ball}, ball},                          // a box inside a ball
      {{rod, box}, box},                            // a cylinder inside a box
      {{box, Sphere{{0, 0, 0.05}, 0.01}}, box},     // a ball inside a box
      {{Sphere{{0, 0, 0.06}, 0.004}, cone}, cone},  // a ball inside a cone
      {{cone, rod, ball}, ball},                    // two inside a ball
  };
  for (const Case& c : cases) {
    Object o;
    o.primitives = c.members;
    const MassProperties mp = mass_properties(o);
    EXPECT_NEAR(mp.volume / volume(c.whole), 1.0, 1e-14);
    EXPECT_LT((mp.center_of_mass - centroid(c.whole)).norm(), 1e-15);
    const MassProperties integrated = mass_properties_by_overlap_integration(o);
    EXPECT_NEAR(integrated.volume / mp.volume, 1.0, 1e-3);
  }
}

TEST(ObjectMassProperties, OverlapsThatAreNotCoaxialStillIntegrate) {
  // A box through a ball, neither inside the other: the integrator's numbers exactly.
  Object o;
  o.primitives = {Sphere{{0, 0, 0}, 0.05}, Box{{0.05, 0, 0}, {0.06, 0.02, 0.02}, {1, 0, 0, 0}}};
  const MassProperties fast = mass_properties(o);
  const MassProperties integrated = mass_properties_by_overlap_integration(o);
  EXPECT_EQ(fast.volume, integrated.volume);
  EXPECT_EQ(fast.center_of_mass, integrated.center_of_mass);
  EXPECT_LT(fast.volume, volume(o.primitives[0]) + volume(o.primitives[1]));
}

}  // namespace
}  // namespace primgrasp
