// The min-norm test's early stop (min_norm_distance_above) and the quality with a known force
// closure (WrenchSpaceRequest::force_closure_known): both must give the answers of the full
// computations, bit for bit.
#include "min_norm_point.hpp"  // white box: the early stop

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <primgrasp/planner/wrench_space.hpp>
#include <random>
#include <vector>

#include "support/random_grasps.hpp"

namespace primgrasp {
namespace {

using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Wrench = Eigen::Matrix<double, 6, 1>;

Wrench random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Wrench u;
  for (int d = 0; d < 6; ++d) u(d) = normal(rng);
  return u.normalized();
}

/// `count` points in a ball of radius `spread` about `center`.
Wrenches ball_points(std::mt19937_64& rng, int count, const Wrench& center, double spread) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Wrenches points(6, count);
  for (int i = 0; i < count; ++i)
    points.col(i) = center + spread * std::cbrt(unit(rng)) * random_direction(rng);
  return points;
}

TEST(MinNormPoint, EarlyStopGivesTheFullAnswer) {
  // Sets far from the origin, near it (outside by 1e-10 to 1e-5 of their size, where Wolfe's
  // own stop radius and the threshold lie), and around it; thresholds of the planner's kind
  // (1e-9 of the largest point) and larger ones.
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int far = 0;
  int near = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int count = 7 + trial % 40;
    const Wrench u = random_direction(rng);
    const int kind = trial % 3;
    const double offset = kind == 0   ? 1.0 + 2.0 * unit(rng)                          // far
                          : kind == 1 ? 1.0 + std::pow(10.0, -10.0 + 5.0 * unit(rng))  // near
                                      : 0.5 * unit(rng);  // around the origin
    Wrenches points = ball_points(rng, count, Wrench::Zero(), 1.0);
    // Shift so that the smallest projection onto u is `offset - 1` (just outside for kind 1).
    const double lowest = (u.transpose() * points).minCoeff();
    points.colwise() += (offset - 1.0 - lowest) * u;
    const double scale = std::sqrt(points.colwise().squaredNorm().maxCoeff());
    const double distance = detail::min_norm_distance(points);
    for (const double threshold : {1e-9 * scale, 1e-7 * scale, 1e-3 * scale, 0.5 * scale}) {
      const bool above = detail::min_norm_distance_above(points, threshold);
      ASSERT_EQ(above, distance > threshold)
          << "trial " << trial << " threshold " << threshold << " distance " << distance;
      (above ? far : near) += 1;
    }
  }
  EXPECT_GT(far, 500);
  EXPECT_GT(near, 500);
}

TEST(MinNormPoint, EarlyStopEdgeCases) {
  EXPECT_TRUE(detail::min_norm_distance_above(Wrenches(6, 0), 1.0));  // no points: infinity
  Wrenches one(6, 1);
  one << 3.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  EXPECT_TRUE(detail::min_norm_distance_above(one, 2.999));
  EXPECT_FALSE(detail::min_norm_distance_above(one, 3.0));
  Wrenches origin = Wrenches::Zero(6, 8);
  EXPECT_FALSE(detail::min_norm_distance_above(origin, 0.0));
}

/// Contacts on a sphere of radius 5 cm about the origin, with outward normals.
std::vector<Contact> sphere_contacts(std::mt19937_64& rng, int count, double mu) {
  return testing::random_grasp(rng, testing::GraspShape::Sphere, count, mu).contacts;
}

TEST(WrenchSpace, KnownForceClosureGivesTheSameEpsilon) {
  // As plan() scores: the decision alone first; for a force closure, epsilon with
  // force_closure_known gives the bits of epsilon without it.
  std::mt19937_64 rng(5150);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  int force_closures = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<Contact> contacts = sphere_contacts(rng, 3 + trial % 4, mu(rng));
    WrenchSpaceRequest request;
    request.max_radius = 0.06;
    request.center_of_mass = Eigen::Vector3d(0.004, -0.003, 0.002);
    request.compute_volume = false;
    request.compute_epsilon = false;
    const bool decided = grasp_quality(contacts, request).force_closure;
    request.compute_epsilon = true;
    const GraspQuality full = grasp_quality(contacts, request);
    ASSERT_EQ(decided, full.force_closure) << trial;
    if (!decided) continue;
    ++force_closures;
    request.force_closure_known = true;
    const GraspQuality known = grasp_quality(contacts, request);
    EXPECT_TRUE(known.force_closure) << trial;
    EXPECT_EQ(known.epsilon, full.epsilon) << trial;
    EXPECT_EQ(known.nearest_facet_normal, full.nearest_facet_normal) << trial;
    EXPECT_EQ(known.volume, 0.0);
  }
  EXPECT_GT(force_closures, 50);
}

}  // namespace
}  // namespace primgrasp
