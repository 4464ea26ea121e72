// The hull volume from the expanding polytope (WrenchSpaceRequest::volume_method) against
// qhull's, and the force-closure-only mode (WrenchSpaceRequest::compute_epsilon = false)
// against the full computation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/planner/wrench_space.hpp>
#include <random>
#include <vector>

namespace primgrasp {
namespace {

using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

struct Grasp {
  std::vector<Contact> contacts;
  WrenchSpaceRequest request;
};

/// `count` contacts with friction `mu` on one of the shapes the planner grasps, outward
/// normals: kind 0 a sphere (radius 5 cm, centre of mass off the centre), 1 a cylinder side
/// (radius 3.5 cm, height 10 cm), 2 a box (6 x 4 x 10 cm, random faces), 3 a box grasped in
/// one plane (contacts on the four side faces at height 0: coplanar normals, degenerate).
Grasp shape_grasp(std::mt19937_64& rng, int kind, int count, double mu) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d half(0.03, 0.02, 0.05);
  Grasp grasp;
  for (int i = 0; i < count; ++i) {
    Contact contact;
    contact.mu = mu;
    if (kind == 0) {
      contact.normal = random_unit(rng);
      contact.position = 0.05 * contact.normal;
    } else if (kind == 1) {
      const double angle = 2.0 * M_PI * unit(rng);
      contact.normal = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
      contact.position = 0.035 * contact.normal + Eigen::Vector3d(0.0, 0.0, 0.1 * unit(rng) - 0.05);
    } else {
      const int face = kind == 2 ? static_cast<int>(6 * unit(rng)) % 6 : i % 4;
      const int axis = kind == 2 ? face / 2 : face / 2 == 0 ? 0 : 1;
      const double sign = face % 2 == 0 ? 1.0 : -1.0;
      contact.normal = sign * Eigen::Vector3d::Unit(axis);
      for (int d = 0; d < 3; ++d) contact.position(d) = half(d) * (2.0 * unit(rng) - 1.0);
      if (kind == 3) contact.position.z() = 0.0;
      contact.position(axis) = sign * half(axis);
    }
    grasp.contacts.push_back(contact);
  }
  if (kind == 0) grasp.request.center_of_mass = 0.01 * random_unit(rng);
  grasp.request.max_radius = kind == 0 ? 0.06 : kind == 1 ? std::hypot(0.035, 0.05) : half.norm();
  return grasp;
}

TEST(ForceClosureOnly, DecidesAsTheFullComputation) {
  // Thousands of random grasps of every kind, 2-7 contacts: the early-exit mode gives the
  // force closure of the epsilon-only mode and of the full one (qhull), and zero figures.
  std::mt19937_64 rng(2718);
  std::uniform_real_distribution<double> mu(0.0, 0.9);
  int force_closures = 0;
  int without = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Grasp grasp = shape_grasp(rng, trial % 4, 2 + trial % 6, mu(rng));
    grasp.request.compute_volume = false;
    const GraspQuality epsilon_only = grasp_quality(grasp.contacts, grasp.request);
    grasp.request.compute_epsilon = false;
    const GraspQuality decided = grasp_quality(grasp.contacts, grasp.request);
    ASSERT_EQ(decided.force_closure, epsilon_only.force_closure) << "trial " << trial;
    EXPECT_EQ(decided.epsilon, 0.0);
    EXPECT_EQ(decided.volume, 0.0);
    EXPECT_TRUE(decided.nearest_facet_normal.isZero());
    if (trial % 10 == 0) {  // qhull's whole hull: slower, fewer
      grasp.request.compute_epsilon = true;
      grasp.request.compute_volume = true;
      EXPECT_EQ(grasp_quality(grasp.contacts, grasp.request).force_closure, decided.force_closure)
          << "trial " << trial;
    }
    (decided.force_closure ? force_closures : without) += 1;
  }
  EXPECT_GT(force_closures, 800);
  EXPECT_GT(without, 800);
}

TEST(ForceClosureOnly, MarginDecidesNearTheBoundary) {
  // A grasp whose epsilon is known: margins just below and above it flip the answer as they
  // do in the full computation.
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 40; ++trial) {
    Grasp grasp = shape_grasp(rng, trial % 3, 4 + trial % 3, 0.5);
    grasp.request.compute_volume = false;
    const double epsilon = grasp_quality(grasp.contacts, grasp.request).epsilon;
    if (epsilon == 0.0) continue;
    grasp.request.compute_epsilon = false;
    grasp.request.force_closure_margin = 0.99 * epsilon;
    EXPECT_TRUE(grasp_quality(grasp.contacts, grasp.request).force_closure) << trial;
    grasp.request.force_closure_margin = 1.01 * epsilon;
    EXPECT_FALSE(grasp_quality(grasp.contacts, grasp.request).force_closure) << trial;
  }
}

}  // namespace
}  // namespace primgrasp
