// Antipodal pairs and candidates (planner/src/antipodal_candidates): property tests on seeded
// random primitives, the palm frames of the candidates, and which hands are two-jaw.
#include "antipodal_candidates.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <random>

#include "support/grasp_fixtures.hpp"
#include "support/gripper.hpp"
#include "support/random_primitives.hpp"

namespace primgrasp {
namespace {

TEST(AntipodalPairs, NormalsOpposeWithinTheFrictionConeAndWidthsStayInRangeOnRandomPrimitives) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> mu_of(0.1, 1.0);
  std::uniform_real_distribution<double> width_of(0.0, 0.3);
  std::size_t pairs_seen = 0;
  for (int sample = 0; sample < 400; ++sample) {
    const Primitive primitive = testing::random_primitive(sample % testing::kPrimitiveKinds, rng);
    AntipodalRequest request;
    request.mu = mu_of(rng);
    request.min_width = width_of(rng) * 0.3;
    request.max_width = request.min_width + width_of(rng);
    request.density = 1 + sample % 3;
    const double min_cos = 1.0 / std::sqrt(1.0 + request.mu * request.mu);
    for (const AntipodalPair& pair : antipodal_pairs(primitive, request)) {
      ++pairs_seen;
      const Eigen::Vector3d u = (pair.p2 - pair.p1).normalized();
      EXPECT_GE(-pair.n1.dot(u), min_cos - 1e-12) << pair.label;
      EXPECT_GE(pair.n2.dot(u), min_cos - 1e-12) << pair.label;
      EXPECT_NEAR(pair.width, (pair.p2 - pair.p1).norm(), 1e-12);
      EXPECT_GE(pair.width, request.min_width);
      EXPECT_LE(pair.width, request.max_width);
      // On the surface, with the surface's own outward normal (1e-9 m: roundoff of the
      // closed forms at sizes up to 0.5 m).
      for (const auto& [p, n] : {std::pair{pair.p1, pair.n1}, std::pair{pair.p2, pair.n2}}) {
        EXPECT_NEAR(signed_distance(primitive, p), 0.0, 1e-9) << pair.label;
        EXPECT_NEAR(n.norm(), 1.0, 1e-12);
        EXPECT_GT(n.dot(outward_normal(primitive, p - 1e-6 * n)), 1.0 - 1e-9) << pair.label;
      }
    }
  }
  EXPECT_GT(pairs_seen, 1000u);  // the property was exercised
}

TEST(AntipodalPairs, PlanePatchHasNoneAndNarrowRangeKeepsOnlyMatchingWidths) {
  EXPECT_TRUE(antipodal_pairs(PlanePatch{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.1, 0.1}).empty());
  AntipodalRequest request;
  request.min_width = 0.059;
  request.max_width = 0.061;  // the box's 60 mm only
  const std::vector<AntipodalPair> pairs =
      antipodal_pairs(Box{{0, 0, 0.05}, {0.06, 0.08, 0.10}}, request);
  ASSERT_EQ(pairs.size(), 9u);  // a 3 x 3 grid at density 2
  for (const AntipodalPair& pair : pairs) EXPECT_NEAR(pair.width, 0.06, 1e-12);
}

TEST(AntipodalPairs, ConeSidesOnlyWhenTheHalfAngleIsWithinTheCone) {
  Cone steep{{0, 0, 0}, {0, 0, 1}, 0.3, 0.0, 0.1};  // 17 deg
  AntipodalRequest request;
  request.mu = 0.2;  // atan 0.2 = 11 deg: the sides do not hold
  EXPECT_TRUE(antipodal_pairs(steep, request).empty());
  request.mu = 0.5;  // 27 deg: they do
  EXPECT_FALSE(antipodal_pairs(steep, request).empty());
}

TEST(AntipodalPairs, BadRequestNamesTheField) {
  AntipodalRequest request;
  request.density = 4;
  try {
    antipodal_pairs(Sphere{{0, 0, 0}, 0.02}, request);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "AntipodalRequest.density: must be 1, 2 or 3, got 4");
  }
  request.density = 2;
  request.mu = -1.0;
  try {
    antipodal_pairs(Sphere{{0, 0, 0}, 0.02}, request);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "AntipodalRequest.mu: must be finite and positive, got -1");
  }
}

TEST(AntipodalCandidates, PalmClosesAlongThePairApproachesAcrossItAndNeverFromBelow) {
  std::mt19937_64 rng(7);
  AntipodalRequest request = antipodal_request_for(testing::gripper(), AntipodalRequest{});
  request.table = Table{{0, 0, 1}, 0.0};
  std::size_t seen = 0;
  for (int sample = 0; sample < 60; ++sample) {
    Object object = testing::object_of(testing::random_primitive(sample % 5, rng, 0.02, 0.12));
    for (const GraspCandidate& c : antipodal_candidates(object, request)) {
      ++seen;
      const Eigen::Matrix3d R = c.start_pose.linear();
      EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
      EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
      EXPECT_LE(c.approach().z(), 1e-9) << c.label;  // not from below the table
      ASSERT_TRUE(c.max_approach.has_value());
      EXPECT_DOUBLE_EQ(*c.max_approach, request.standoff);
      // The grip point at the end of the approach lies on the line through the midpoint along
      // the approach (at it, or raised for table clearance): no offset across the approach.
      const Eigen::Vector3d grip =
          c.start_pose * request.grip_point + request.standoff * c.approach();
      const Eigen::Vector3d off = grip - c.surface_point;
      EXPECT_LT((off - off.dot(c.approach()) * c.approach()).norm(), 1e-12) << c.label;
      EXPECT_LE(off.dot(c.approach()), 1e-12) << c.label;  // raised means farther back only
    }
  }
  EXPECT_GT(seen, 200u);
}

TEST(AntipodalCandidates, PalmYIsTheLineThroughEachPairOfTheSponge) {
  const Object sponge = testing::object_of(Box{{0, 0, 0.02}, {0.09, 0.06, 0.04}});
  AntipodalRequest request = antipodal_request_for(testing::gripper(), AntipodalRequest{});
  const std::vector<GraspCandidate> candidates = antipodal_candidates(sponge, request);
  ASSERT_FALSE(candidates.empty());
  for (const GraspCandidate& c : candidates) {
    // 90 mm is wider than the 85 mm gripper opens: only the y (60 mm) and z (40 mm) faces.
    const Eigen::Vector3d y = c.start_pose.linear().col(1);
    EXPECT_TRUE(std::abs(std::abs(y.y()) - 1.0) < 1e-12 || std::abs(std::abs(y.z()) - 1.0) < 1e-12)
        << c.label;
    EXPECT_NEAR(c.approach().dot(y), 0.0, 1e-12);
  }
}

TEST(AntipodalCandidates, TwoJawHandsAreTheGrippersNotTheBarrett) {
  EXPECT_TRUE(is_two_jaw(testing::gripper()));
  EXPECT_FALSE(is_two_jaw(testing::barrett()));
  const AntipodalRequest request = antipodal_request_for(testing::gripper(), AntipodalRequest{});
  EXPECT_NEAR(request.max_width, 0.085 - 0.004, 1e-9);  // the pads 85 mm apart open
  EXPECT_NEAR(request.min_width, 0.001, 1e-9);          // they meet when closed
  EXPECT_NEAR(request.grip_point.z(), 0.025, 1e-12);    // its TCP, halfway up the pads
  EXPECT_NEAR(request.finger_reach, 0.05, 1e-9);        // 50 mm fingers
}

}  // namespace
}  // namespace primgrasp
