// The hull volume from the expanding polytope (WrenchSpaceRequest::volume_method) against
// qhull's, and the force-closure-only mode (WrenchSpaceRequest::compute_epsilon = false)
// against the full computation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <primgrasp/planner/wrench_space.hpp>
#include <random>
#include <vector>

#include "expanding_polytope.hpp"  // white box: which method answered
#include "support/random_grasps.hpp"

namespace primgrasp {
namespace {

using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

using Grasp = testing::RandomGrasp;

/// `count` contacts with friction `mu` on one of the shapes the planner grasps: kind 0 a
/// sphere, 1 a cylinder side, 2 a box, 3 a box grasped in one plane (testing::GraspShape).
Grasp shape_grasp(std::mt19937_64& rng, int kind, int count, double mu) {
  return testing::random_grasp(rng, testing::kGraspShapes[kind], count, mu);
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

WrenchSpaceRequest qhull_request(WrenchSpaceRequest request) {
  request.volume_method = HullVolumeMethod::qhull;
  return request;
}

TEST(PolytopeVolume, EqualsQhullsOnRandomGrasps) {
  // 3-7 contacts, mu 0.2-0.8, on spheres, cylinders, boxes and in one plane of a box (coplanar
  // normals: qhull's facets there hold many coplanar cone edges): the polytope's whole hull
  // (no fallback to qhull) against qhull's, in volume, epsilon and force closure.
  std::mt19937_64 rng(1618);
  std::uniform_real_distribution<double> mu(0.2, 0.8);
  int compared = 0;
  int force_closures = 0;
  int breakdowns = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const int count = trial % 12 == 11 ? 7 : 3 + trial % 4;  // few 7s: qhull takes 20 ms
    Grasp grasp = shape_grasp(rng, trial % 4, count, mu(rng));
    const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
    const GraspQuality reference = wrench_hull_quality(wrenches, qhull_request(grasp.request));
    if (reference.volume == 0.0) continue;  // flat
    const auto hull = detail::whole_hull(wrenches);
    if (!hull) {
      ++breakdowns;
      continue;
    }
    ++compared;
    ASSERT_NEAR(hull->volume, reference.volume, 1e-9 * reference.volume)
        << "trial " << trial << " kind " << trial % 4 << " contacts " << count;
    const GraspQuality quality = wrench_hull_quality(wrenches, grasp.request);
    EXPECT_EQ(quality.volume, hull->volume);
    ASSERT_EQ(quality.force_closure, reference.force_closure) << "trial " << trial;
    if (reference.force_closure) {
      ++force_closures;
      EXPECT_NEAR(quality.epsilon, reference.epsilon, 1e-9 * reference.epsilon) << trial;
      EXPECT_NEAR((quality.nearest_facet_normal.transpose() * wrenches).maxCoeff(), quality.epsilon,
                  1e-9)
          << trial;
    }
  }
  EXPECT_GT(compared, 180);
  EXPECT_GT(force_closures, 60);
  EXPECT_LE(breakdowns, 4);  // qhull answers for those
}

TEST(PolytopeVolume, EqualsQhullsWithMoreThan64Wrenches) {
  // Beyond 64 wrenches the polytope pairs its new facets by rotating about their ridges'
  // 4-faces instead of by vertex masks: 16-edge cones on 5-6 contacts (80-96 wrenches), and
  // 9 contacts of 8 edges (72), against qhull's hull.
  std::mt19937_64 rng(64);
  std::uniform_real_distribution<double> mu(0.2, 0.8);
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const bool wide = trial % 3 != 2;
    Grasp grasp = shape_grasp(rng, trial % 3, wide ? 5 + trial % 2 : 9, mu(rng));
    grasp.request.cone_edges = wide ? 16 : 8;
    const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
    ASSERT_GT(wrenches.cols(), 64);
    const GraspQuality reference = wrench_hull_quality(wrenches, qhull_request(grasp.request));
    if (reference.volume == 0.0) continue;
    const auto hull = detail::whole_hull(wrenches);
    if (!hull) continue;  // qhull answers for a breakdown (the random test bounds their count)
    ++compared;
    EXPECT_NEAR(hull->volume, reference.volume, 1e-9 * reference.volume) << "trial " << trial;
    if (reference.force_closure) {
      EXPECT_NEAR(hull->nearest.offset, reference.epsilon, 1e-9 * reference.epsilon) << trial;
    }
  }
  EXPECT_GE(compared, 10);
}

TEST(PolytopeVolume, RightWhereQhullsFastOptionsAreNot) {
  // A 5-contact box grasp on which qhull's unmerged 'Qt Q0' reports no error but a volume
  // 5e-4 too small: the polytope gives the volume of qhull's merged defaults, as qhull's
  // fast options do on the set under an orthogonal map of R^6 (found by a stress run).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  Grasp grasp;
  for (int trial = 0; trial <= 612; ++trial) {
    grasp = shape_grasp(rng, (trial / 5) % 4, 3 + trial % 5, mu(rng));
  }
  const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
  WrenchSpaceRequest reference = qhull_request(grasp.request);
  reference.fast_qhull = false;
  const double volume = wrench_hull_quality(wrenches, reference).volume;
  ASSERT_GT(volume, 0.0);
  EXPECT_NEAR(wrench_hull_quality(wrenches, grasp.request).volume, volume, 1e-9 * volume);
  const double fast = wrench_hull_quality(wrenches, qhull_request(grasp.request)).volume;
  EXPECT_GT(std::abs(fast - volume), 1e-6 * volume);  // the case is still met
  const Eigen::Matrix<double, 6, 6> map =
      Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(Eigen::Matrix<double, 6, 6>::Random())
          .householderQ();
  const Wrenches turned = map * wrenches;
  EXPECT_NEAR(wrench_hull_quality(turned, qhull_request(grasp.request)).volume, volume,
              1e-9 * volume);
  EXPECT_NEAR(wrench_hull_quality(turned, grasp.request).volume, volume, 1e-9 * volume);
}

TEST(PolytopeVolume, RightWhereFacetsBeyondTouchOnlyThroughCoplanarOnes) {
  // A Barrett grasp plan() keeps on the cracker box (examples/scenes/cracker_box.json): four
  // contacts on the +x face, two on -x, one of them on an edge. Adding one cone edge, the
  // facets it lies beyond touched only through facets it lies on (within the tolerance):
  // walking the beyond ones alone, the polytope missed most of them, folded, and lost a point
  // (volume 0.3% small, without a breakdown). The polytope's own hull must equal qhull's.
  const double mu = 0.4;
  Grasp grasp;
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> contacts = {
      {{0.08, -0.03, 0.15805263157894739}, {1, 0, 0}},
      {{0.08, 0.016563278112523967, 0.15966377440347074}, {1, 0, 0}},
      {{0.08, -0.03, 0.11384210526315791}, {1, 0, 0}},
      {{0.08, 0.016563278112523998, 0.11411062906724516}, {1, 0, 0}},
      {{-0.08, -0.03, 0.13594736842105259}, {0, -1, 0}},
      {{-0.08, 0.016563278112525105, 0.1368872017353579}, {-1, 0, 0}}};
  for (const auto& [position, normal] : contacts) {
    Contact contact;
    contact.position = position;
    contact.normal = normal;
    contact.mu = mu;
    grasp.contacts.push_back(contact);
  }
  grasp.request.center_of_mass = Eigen::Vector3d(0.0, 0.0, 0.105);
  grasp.request.max_radius = 0.13536986370680881;
  const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
  WrenchSpaceRequest reference_request = qhull_request(grasp.request);
  reference_request.fast_qhull = false;
  const GraspQuality reference = wrench_hull_quality(wrenches, reference_request);
  ASSERT_GT(reference.volume, 0.0);
  ASSERT_TRUE(reference.force_closure);
  const auto hull = detail::whole_hull(wrenches);
  ASSERT_TRUE(hull.has_value());  // the polytope answers, not qhull
  EXPECT_NEAR(hull->volume, reference.volume, 1e-9 * reference.volume);
  EXPECT_NEAR(hull->nearest.offset, reference.epsilon, 1e-9 * reference.epsilon);
  const auto facet = detail::nearest_hull_facet(wrenches);
  ASSERT_TRUE(facet.has_value());
  EXPECT_NEAR(facet->offset, reference.epsilon, 1e-9 * reference.epsilon);

  // The same bits after other hulls have grown this thread's polytope (its per-facet
  // stamps must not leak from one call into the next).
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 8; ++trial) {
    const Grasp other = shape_grasp(rng, trial % 4, 3 + trial % 4, 0.5);
    const Wrenches other_wrenches = contact_wrenches(other.contacts, other.request);
    detail::whole_hull(other_wrenches);
    detail::nearest_hull_facet(other_wrenches);
  }
  const auto again = detail::whole_hull(wrenches);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->volume, hull->volume);
  EXPECT_EQ(again->nearest.offset, hull->nearest.offset);
  EXPECT_EQ(again->created, hull->created);
  const auto facet_again = detail::nearest_hull_facet(wrenches);
  ASSERT_TRUE(facet_again.has_value());
  EXPECT_EQ(facet_again->offset, facet->offset);
  EXPECT_EQ(facet_again->normal, facet->normal);
}

TEST(PolytopeVolume, AnalyticHulls) {
  // Without the qhull fallback (detail::whole_hull): the cross-polytope (+-e_i: 64 simplicial
  // facets at 1/sqrt(6), volume 2^6 / 6!), shifted so that the origin lies near a facet and
  // outside; the hypercube [-1, 1]^6 (32 coplanar vertices on each facet: every facet is a
  // tie, volume 2^6, epsilon 1); a simplex with the origin outside (volume |det| / 6!).
  Wrenches cross(6, 12);
  cross << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  auto hull = detail::whole_hull(cross);
  ASSERT_TRUE(hull);
  EXPECT_NEAR(hull->volume, 64.0 / 720.0, 1e-14);
  EXPECT_NEAR(hull->nearest.offset, 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_EQ(hull->facets, 64);
  Eigen::Matrix<double, 6, 1> t;
  t << 0.1, -0.05, 0.2, 0.0, -0.15, 0.1;  // |t|_1 = 0.6
  for (double scale : {1.0, 1.6, 3.0}) {  // |t|_1 0.6, 0.96, 1.8 (outside)
    hull = detail::whole_hull(cross.colwise() + scale * t);
    ASSERT_TRUE(hull);
    EXPECT_NEAR(hull->volume, 64.0 / 720.0, 1e-14) << scale;
    EXPECT_NEAR(hull->nearest.offset, (1.0 - 0.6 * scale) / std::sqrt(6.0), 1e-14) << scale;
  }

  Wrenches cube(6, 64);
  for (int v = 0; v < 64; ++v) {
    for (int d = 0; d < 6; ++d) cube(d, v) = (v >> d) & 1 ? 1.0 : -1.0;
  }
  hull = detail::whole_hull(cube);
  ASSERT_TRUE(hull);
  EXPECT_NEAR(hull->volume, 64.0, 1e-12);
  EXPECT_NEAR(hull->nearest.offset, 1.0, 1e-14);
  // Each of the 12 facets (5-cubes) splits into at least 67 simplices (the fewest possible).
  EXPECT_GE(hull->facets, 12 * 67);

  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 6, 6> edges = Eigen::Matrix<double, 6, 6>::Random();
    Wrenches simplex(6, 7);
    simplex.col(0) = Eigen::Matrix<double, 6, 1>::Constant(2.0 + trial);  // origin outside
    simplex.rightCols<6>() = edges.colwise() + simplex.col(0);
    hull = detail::whole_hull(simplex);
    ASSERT_TRUE(hull);
    EXPECT_NEAR(hull->volume, std::abs(edges.determinant()) / 720.0, 1e-12) << trial;
    EXPECT_LT(hull->nearest.offset, 0.0);
  }
}

TEST(PolytopeVolume, InvariantUnderRigidMotion) {
  // Moving contacts and centre of mass together keeps the wrench set up to an orthogonal
  // map: the same volume and epsilon within 1e-9 relative.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> mu(0.2, 0.8);
  std::normal_distribution<double> normal(0.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Grasp grasp = shape_grasp(rng, trial % 4, 3 + trial % 4, mu(rng));
    const GraspQuality before = grasp_quality(grasp.contacts, grasp.request);
    if (before.volume == 0.0) continue;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    motion.linear() = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                          .normalized()
                          .toRotationMatrix();
    motion.translation() = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    Grasp moved = grasp;
    for (Contact& contact : moved.contacts) {
      contact.position = motion * contact.position;
      contact.normal = motion.linear() * contact.normal;
    }
    moved.request.center_of_mass = motion * grasp.request.center_of_mass;
    const GraspQuality after = grasp_quality(moved.contacts, moved.request);
    EXPECT_NEAR(after.volume, before.volume, 1e-9 * before.volume) << trial;
    EXPECT_NEAR(after.epsilon, before.epsilon, 1e-9 * before.epsilon) << trial;
    EXPECT_EQ(after.force_closure, before.force_closure) << trial;
    ++compared;
  }
  EXPECT_GT(compared, 50);
}

}  // namespace
}  // namespace primgrasp
