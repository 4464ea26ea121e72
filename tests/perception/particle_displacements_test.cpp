// Particles as rigid displacements of their estimate (perception/particle_displacements.hpp):
// the robust scoring's perturbed models with `plan --views --robust`.
#include <gtest/gtest.h>

#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/particle_displacements.hpp>
#include <random>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace primgrasp::perception {
namespace {

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Isometry3d random_rigid(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0), shift(-0.2, 0.2);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle(rng), random_unit(rng)).toRotationMatrix();
  T.translation() = Eigen::Vector3d(shift(rng), shift(rng), shift(rng));
  return T;
}

/// One primitive of each type, posed at random.
std::vector<Primitive> random_primitives(std::mt19937_64& rng) {
  const Eigen::Vector3d c = random_rigid(rng).translation();
  const Eigen::Vector3d axis = random_unit(rng);
  Box box{c, {0.05, 0.08, 0.12}, Eigen::Quaterniond(random_rigid(rng).linear())};
  PlanePatch patch;
  patch.center = c;
  patch.normal = axis;
  patch.x_axis = axis.unitOrthogonal();
  patch.width = 0.1;
  patch.height = 0.05;
  return {Sphere{c, 0.04}, Cylinder{c, axis, 0.03, 0.12}, Cone{c, axis, 0.3, 0.02, 0.1}, box,
          patch};
}

TEST(ParticleDisplacements, DisplacementMovesTheEstimateOntoTheParticleForEveryType) {
  // 40 seeded estimates of each type, each moved by a random rigid transform: the estimate
  // displaced by the computed displacement is the particle's body (equal signed distances at
  // 30 random points), whatever the type leaves free (a sphere's turn, a cylinder's spin).
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> coordinate(-0.3, 0.3);
  for (int trial = 0; trial < 40; ++trial) {
    for (const Primitive& estimate : random_primitives(rng)) {
      const Primitive particle = transformed(estimate, random_rigid(rng));
      const Primitive moved = transformed(estimate, displacement_between(estimate, particle));
      for (int k = 0; k < 30; ++k) {
        const Eigen::Vector3d q(coordinate(rng), coordinate(rng), coordinate(rng));
        ASSERT_NEAR(signed_distance(moved, q), signed_distance(particle, q), 1e-9)
            << type_name(estimate) << " trial " << trial;
      }
    }
  }
}

TEST(ParticleDisplacements, ACylinderReversedIsTurnedTheShortWay) {
  // The same body with its axis the other way round and shifted: no turn at all.
  const Cylinder estimate{{0.0, 0.0, 0.1}, Eigen::Vector3d::UnitZ(), 0.03, 0.12};
  Cylinder particle = estimate;
  particle.axis = -Eigen::Vector3d::UnitZ();
  particle.center.x() += 0.01;
  const Eigen::Isometry3d T = displacement_between(estimate, particle);
  EXPECT_TRUE(T.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12)) << T.matrix();
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0.01, 0.0, 0.0), 1e-12));
}

TEST(ParticleDisplacements, AParticleWithTheEstimatesPoseIsExactlyTheIdentity) {
  // Exactly, not within roundoff: the robust scoring then executes the nominal model, bit for
  // bit. A size that differs is not a pose.
  std::mt19937_64 rng(7);
  for (const Primitive& estimate : random_primitives(rng)) {
    Primitive particle = estimate;
    std::visit(
        [](auto& p) {
          if constexpr (std::is_same_v<std::decay_t<decltype(p)>, Sphere>) p.radius *= 1.1;
        },
        particle);
    EXPECT_EQ(displacement_between(estimate, particle).matrix(), Eigen::Matrix4d::Identity())
        << type_name(estimate);
  }
}

TEST(ParticleDisplacements, AParticleOfAnotherTypeIsRefusedNamingBoth) {
  try {
    displacement_between(Sphere{{0, 0, 0}, 0.04}, Cylinder{{0, 0, 0}, {0, 0, 1}, 0.03, 0.1});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "particle displacement: a cylinder particle of a sphere estimate");
  }
}

}  // namespace
}  // namespace primgrasp::perception
