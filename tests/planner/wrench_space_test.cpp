#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/wrench_space.hpp>
#include <random>
#include <thread>
#include <vector>

#include "support/random_grasps.hpp"

namespace primgrasp {
namespace {

using ::testing::HasSubstr;
using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Wrench = Eigen::Matrix<double, 6, 1>;

using testing::GraspShape;
using testing::random_motion;
using testing::random_unit;
using testing::RandomGrasp;

/// A random grasp on a sphere of radius 5 cm about the origin, the centre of mass off the
/// centre (testing::GraspShape::Sphere).
RandomGrasp random_grasp(std::mt19937_64& rng, int count, double mu) {
  return testing::random_grasp(rng, GraspShape::Sphere, count, mu);
}

/// Four contacts at the vertices of a regular tetrahedron inscribed in a sphere (radius r,
/// centre `center`), outward normals.
std::vector<Contact> tetrahedron_contacts(double r, const Eigen::Vector3d& center, double mu) {
  const double s = 1.0 / std::sqrt(3.0);
  const std::vector<Eigen::Vector3d> directions = {
      {s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
  std::vector<Contact> contacts;
  for (const Eigen::Vector3d& d : directions) {
    Contact contact;
    contact.position = center + r * d;
    contact.normal = d;
    contact.mu = mu;
    contacts.push_back(contact);
  }
  return contacts;
}

std::vector<Contact> moved(const std::vector<Contact>& contacts, const Eigen::Isometry3d& T) {
  std::vector<Contact> result = contacts;
  for (Contact& contact : result) {
    contact.position = T * contact.position;
    contact.normal = T.linear() * contact.normal;
    contact.tangent = T.linear() * contact.tangent;
  }
  return result;
}

/// Support function of the wrench set: h(u) = max_i w_i . u.
double support(const Wrenches& wrenches, const Wrench& u) {
  return (u.transpose() * wrenches).maxCoeff();
}

TEST(WrenchSpace, ConeEdgesHaveUnitNormalForceAndTorqueAboutCenterOfMass) {
  Contact contact;
  contact.position = Eigen::Vector3d(0.03, -0.02, 0.05);
  contact.normal = Eigen::Vector3d(0.0, 0.0, 2.0);  // not unit: normalised
  contact.mu = 0.7;
  WrenchSpaceRequest request;
  request.center_of_mass = Eigen::Vector3d(0.01, 0.01, 0.0);
  request.max_radius = 0.08;
  request.cone_edges = 6;
  const Wrenches wrenches = contact_wrenches({contact, contact}, request);
  ASSERT_EQ(wrenches.cols(), 12);
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d lever = (contact.position - request.center_of_mass) / 0.08;
  Eigen::Vector3d tangential_sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d f = wrenches.col(k).head<3>();
    EXPECT_NEAR(f.dot(-n), 1.0, 1e-15);  // unit normal force into the object
    EXPECT_NEAR((f + n).norm(), 0.7, 1e-15);
    EXPECT_LT((wrenches.col(k).tail<3>() - lever.cross(f)).norm(), 1e-15);
    tangential_sum += f + n;
  }
  EXPECT_LT(tangential_sum.norm(), 1e-14);  // evenly spaced edges
  // The first edge lies along the tangential part of p - c (documented choice).
  const Eigen::Vector3d first = (wrenches.col(0).head<3>() + n).normalized();
  EXPECT_LT((first - Eigen::Vector3d(0.02, -0.03, 0.0).normalized()).norm(), 1e-12);
}

TEST(WrenchSpace, ExplicitTangentSetsFirstEdge) {
  Contact contact;
  contact.normal = Eigen::Vector3d::UnitX();
  contact.position = Eigen::Vector3d(0.05, 0.0, 0.0);
  contact.tangent = Eigen::Vector3d(0.3, 0.0, 1.0);  // tangential part is +z
  contact.mu = 0.5;
  const Wrenches wrenches = contact_wrenches({contact}, {});
  EXPECT_LT((wrenches.col(0).head<3>() - Eigen::Vector3d(-1.0, 0.0, 0.5)).norm(), 1e-15);
}

TEST(WrenchSpace, TetrahedronOnSphereIsForceClosure) {
  for (double mu : {0.5, 0.3, 1.0}) {
    const std::vector<Contact> contacts = tetrahedron_contacts(0.04, Eigen::Vector3d::Zero(), mu);
    WrenchSpaceRequest request;
    request.max_radius = 0.04;
    const GraspQuality quality = grasp_quality(contacts, request);
    EXPECT_TRUE(quality.force_closure) << "mu " << mu;
    EXPECT_GT(quality.epsilon, 1e-3) << "mu " << mu;
    EXPECT_GT(quality.volume, 0.0);
    EXPECT_NEAR(quality.nearest_facet_normal.norm(), 1.0, 1e-12);
  }
}

TEST(WrenchSpace, TwoContactsNeverGiveForceClosure) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mu(0.0, 2.0);
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  for (int trial = 0; trial < 200; ++trial) {
    RandomGrasp grasp = random_grasp(rng, 2, mu(rng));
    if (trial % 2 == 0) {  // antipodal: the best two-finger grasp there is
      grasp.contacts[1].position = -grasp.contacts[0].position;
      grasp.contacts[1].normal = -grasp.contacts[0].normal;
    }
    grasp.request.cone_edges = 4 + trial % 13;
    const GraspQuality quality = grasp_quality(grasp.contacts, grasp.request);
    EXPECT_FALSE(quality.force_closure) << "trial " << trial;
    EXPECT_EQ(quality.epsilon, 0.0);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(WrenchSpace, DegenerateInputGivesZeroQualityAndPrintsNothing) {
  std::mt19937_64 rng(11);
  std::vector<std::vector<Contact>> cases;
  cases.push_back({});                                          // no contacts
  cases.push_back(random_grasp(rng, 1, 0.5).contacts);          // one cone: 3-D
  cases.push_back(tetrahedron_contacts(0.04, {0, 0, 0}, 0.0));  // frictionless: 4 wrenches
  std::vector<Contact> coplanar;  // three contacts on a plane, normals in it: flat torques
  for (int i = 0; i < 3; ++i) {
    Contact contact;
    const double angle = 2.0 * M_PI * i / 3.0;
    contact.normal = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    contact.position = 0.05 * contact.normal;
    contact.mu = 0.0;
    coplanar.push_back(contact);
  }
  cases.push_back(coplanar);
  std::vector<Contact> repeated(5, random_grasp(rng, 1, 0.4).contacts[0]);  // one point, 5 times
  cases.push_back(repeated);

  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    WrenchSpaceRequest request;
    request.max_radius = 0.05;
    const GraspQuality quality = grasp_quality(cases[i], request);
    EXPECT_FALSE(quality.force_closure) << "case " << i;
    EXPECT_EQ(quality.epsilon, 0.0) << "case " << i;
    EXPECT_EQ(quality.volume, 0.0) << "case " << i;
    EXPECT_TRUE(quality.nearest_facet_normal.isZero()) << "case " << i;
  }
  // Raw wrench sets: fewer than 7, all equal, on a 5-D hyperplane through the origin.
  EXPECT_FALSE(wrench_hull_quality(Wrenches::Identity(6, 6)).force_closure);
  EXPECT_FALSE(wrench_hull_quality(Wrenches::Ones(6, 20)).force_closure);
  Wrenches flat = Wrenches::Random(6, 30);
  flat.row(3).setZero();
  EXPECT_EQ(wrench_hull_quality(flat).volume, 0.0);
  // Nearly flat, thickness 1e-13: qhull either refuses or builds a sliver; never FC.
  flat.row(3) = 1e-13 * Eigen::RowVectorXd::Random(30);
  EXPECT_FALSE(wrench_hull_quality(flat).force_closure);
  // Thickness 1e-8 passes the flatness check and reaches qhull, which must stay silent;
  // whatever it builds is no thicker than the input.
  flat.row(3) = 1e-8 * Eigen::RowVectorXd::Random(30);
  EXPECT_LT(wrench_hull_quality(flat).epsilon, 1e-8);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(WrenchSpace, OriginOutsideGivesVolumeButNoForceClosure) {
  // All contacts on the upper half of a sphere, pushing down: the net force always points
  // down, so the origin is outside a full-dimensional hull.
  std::vector<Contact> contacts;
  for (int i = 0; i < 5; ++i) {
    Contact contact;
    const double angle = 2.0 * M_PI * i / 5.0;
    contact.normal =
        Eigen::Vector3d(0.3 * std::cos(angle), 0.3 * std::sin(angle), 1.0).normalized();
    contact.position = 0.05 * contact.normal;
    contact.mu = 0.3;
    contacts.push_back(contact);
  }
  WrenchSpaceRequest request;
  request.max_radius = 0.05;
  request.center_of_mass = Eigen::Vector3d(0.002, -0.001, 0.0);
  const GraspQuality quality = grasp_quality(contacts, request);
  EXPECT_FALSE(quality.force_closure);
  EXPECT_EQ(quality.epsilon, 0.0);
  EXPECT_GT(quality.volume, 0.0);
  EXPECT_NEAR(quality.nearest_facet_normal.norm(), 1.0, 1e-12);
}

TEST(WrenchSpace, CrossPolytopeAnalytic) {
  // Hull of +-e_i in 6-D: 64 facets s . x = 1 (s in {-1,1}^6), at distance 1/sqrt(6) from
  // the origin; volume 2^6 / 6!. Shifted by t (|t|_1 < 1) the nearest facet is at
  // (1 - |t|_1) / sqrt(6).
  Wrenches points(6, 12);
  points << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  GraspQuality quality = wrench_hull_quality(points);
  EXPECT_TRUE(quality.force_closure);
  EXPECT_NEAR(quality.epsilon, 1.0 / std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(quality.volume, 64.0 / 720.0, 1e-12);

  Wrench t;
  t << 0.1, -0.05, 0.2, 0.0, -0.15, 0.1;  // |t|_1 = 0.6
  quality = wrench_hull_quality(points.colwise() + t);
  EXPECT_TRUE(quality.force_closure);
  EXPECT_NEAR(quality.epsilon, 0.4 / std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(quality.volume, 64.0 / 720.0, 1e-12);
  // Facet s . (x - t) = 1 is at (1 + s . t) / sqrt(6): the nearest has s = -sign(t).
  Wrench s = -t.cwiseSign();
  s(3) = quality.nearest_facet_normal(3) > 0 ? 1.0 : -1.0;  // t_4 = 0: either facet is nearest
  EXPECT_LT((quality.nearest_facet_normal - s / std::sqrt(6.0)).norm(), 1e-12);

  quality = wrench_hull_quality(points.colwise() + 2.0 * t);  // |2t|_1 > 1: origin outside
  EXPECT_FALSE(quality.force_closure);
  EXPECT_NEAR(quality.volume, 64.0 / 720.0, 1e-12);
}

TEST(WrenchSpace, HypercubeAnalytic) {
  // The 64 vertices of [-1, 1]^6: epsilon 1, volume 2^6.
  Wrenches points(6, 64);
  for (int v = 0; v < 64; ++v) {
    for (int d = 0; d < 6; ++d) points(d, v) = (v >> d) & 1 ? 1.0 : -1.0;
  }
  const GraspQuality quality = wrench_hull_quality(points);
  EXPECT_TRUE(quality.force_closure);
  EXPECT_NEAR(quality.epsilon, 1.0, 1e-12);
  EXPECT_NEAR(quality.volume, 64.0, 1e-9);
  EXPECT_NEAR(quality.nearest_facet_normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);
}

TEST(WrenchSpace, EpsilonInvariantUnderRigidMotion) {
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<int> count(3, 5);
  std::uniform_real_distribution<double> mu(0.2, 1.0);
  int force_closures = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const RandomGrasp grasp = random_grasp(rng, count(rng), mu(rng));
    const GraspQuality reference = grasp_quality(grasp.contacts, grasp.request);
    force_closures += reference.force_closure;
    const Eigen::Isometry3d T = random_motion(rng);
    WrenchSpaceRequest request = grasp.request;
    request.center_of_mass = T * grasp.request.center_of_mass;
    const GraspQuality quality = grasp_quality(moved(grasp.contacts, T), request);
    ASSERT_EQ(quality.force_closure, reference.force_closure) << "trial " << trial;
    // 1e-9 relative: qhull's facet planes carry roundoff of order 1e-15 of the wrench size.
    EXPECT_NEAR(quality.epsilon, reference.epsilon, 1e-9 * reference.epsilon) << trial;
    EXPECT_NEAR(quality.volume, reference.volume, 1e-9 * reference.volume) << trial;
  }
  EXPECT_GT(force_closures, 30);  // the property was exercised on real hulls

  // Lever arms along the normals: see CentredGraspsInvariantUnderRigidMotion.
}

/// Contacts on a sphere of radius 5 cm about the centre of mass: every lever arm p - c lies
/// along the normal, so the cone orientation comes from the other contacts.
RandomGrasp centred_sphere_grasp(std::mt19937_64& rng, int count, double mu) {
  RandomGrasp grasp = random_grasp(rng, count, mu);
  const Eigen::Vector3d center(0.1, -0.2, 0.3);
  for (Contact& contact : grasp.contacts) contact.position += center;
  grasp.request.center_of_mass = center;
  grasp.request.max_radius = 0.05;
  return grasp;
}

TEST(WrenchSpace, EpsilonIndependentOfContactOrder) {
  // The cone orientation of a contact whose lever arm is along its normal comes from
  // symmetric functions of the other contacts: any permutation of the contacts gives the
  // same hull (up to roundoff), the same force closure and epsilon.
  std::mt19937_64 rng(606);
  std::uniform_int_distribution<int> count(3, 6);
  std::uniform_real_distribution<double> mu(0.2, 1.0);
  int force_closures = 0;
  for (int trial = 0; trial < 120; ++trial) {
    RandomGrasp grasp = trial % 3 == 0 ? random_grasp(rng, count(rng), mu(rng))
                                       : centred_sphere_grasp(rng, count(rng), mu(rng));
    if (trial % 4 == 1) {  // an antipodal pair: the mean of the others is along a normal
      grasp.contacts[1].position = 2.0 * grasp.request.center_of_mass - grasp.contacts[0].position;
      grasp.contacts[1].normal = -grasp.contacts[0].normal;
    }
    grasp.request.compute_volume = trial % 10 == 0;  // qhull on some, the polytope on most
    const GraspQuality reference = grasp_quality(grasp.contacts, grasp.request);
    force_closures += reference.force_closure;
    for (int shuffle = 0; shuffle < 4; ++shuffle) {
      std::vector<Contact> permuted = grasp.contacts;
      std::shuffle(permuted.begin(), permuted.end(), rng);
      const GraspQuality quality = grasp_quality(permuted, grasp.request);
      ASSERT_EQ(quality.force_closure, reference.force_closure) << "trial " << trial;
      EXPECT_NEAR(quality.epsilon, reference.epsilon, 1e-9 * reference.epsilon) << trial;
      EXPECT_NEAR(quality.volume, reference.volume, 1e-9 * reference.volume) << trial;
    }
  }
  EXPECT_GT(force_closures, 40);
}

TEST(WrenchSpace, MirroredBoxGraspsScoreAlike) {
  // A thumb at the centre of one face of a box, two fingers and a third contact on the
  // opposite face placed symmetrically: the thumb's lever arm is along its normal. The
  // mirror image of the grasp (y -> -y) is the same grasp with the fingers swapped: the
  // same epsilon (the cracker box example scored mirrored grasps 17 % apart).
  const Eigen::Vector3d half(0.03, 0.08, 0.1);
  auto contact_at = [](const Eigen::Vector3d& position, const Eigen::Vector3d& normal) {
    Contact contact;
    contact.position = position;
    contact.normal = normal;
    contact.mu = 0.4;
    return contact;
  };
  for (double offset : {0.02, 0.05}) {
    const Contact thumb = contact_at({half.x(), 0.0, 0.0}, Eigen::Vector3d::UnitX());
    const Contact left = contact_at({-half.x(), offset, 0.03}, -Eigen::Vector3d::UnitX());
    const Contact right = contact_at({-half.x(), -offset, 0.03}, -Eigen::Vector3d::UnitX());
    const Contact palm = contact_at({-half.x(), 0.0, -0.03}, -Eigen::Vector3d::UnitX());
    WrenchSpaceRequest request;
    request.max_radius = half.norm();
    request.compute_volume = false;
    const GraspQuality a = grasp_quality({thumb, left, right, palm}, request);
    const GraspQuality b = grasp_quality({thumb, right, left, palm}, request);
    const GraspQuality c = grasp_quality({palm, left, thumb, right}, request);
    ASSERT_TRUE(a.force_closure) << offset;
    EXPECT_NEAR(b.epsilon, a.epsilon, 1e-9 * a.epsilon) << offset;
    EXPECT_NEAR(c.epsilon, a.epsilon, 1e-9 * a.epsilon) << offset;
  }
}

TEST(WrenchSpace, SymmetricGraspFallsBackToCoordinateAxis) {
  // A regular tetrahedron about the centre of mass is symmetric about every contact's
  // normal: no direction moves with it, and the documented last resort (the coordinate axis
  // least aligned with the normal) applies. Still independent of the contact order.
  const std::vector<Contact> contacts = tetrahedron_contacts(0.04, Eigen::Vector3d::Zero(), 0.5);
  WrenchSpaceRequest request;
  request.max_radius = 0.04;
  const Wrenches wrenches = contact_wrenches(contacts, request);
  const Eigen::Vector3d n = contacts[0].normal;  // (1, 1, 1) / sqrt 3: ties go to x
  const Eigen::Vector3d expected = (Eigen::Vector3d::UnitX() - n.x() * n).normalized();
  EXPECT_LT(((wrenches.col(0).head<3>() + n) / 0.5 - expected).norm(), 1e-12);
  request.compute_volume = false;
  const GraspQuality reference = grasp_quality(contacts, request);
  ASSERT_TRUE(reference.force_closure);
  std::vector<Contact> permuted = contacts;
  std::mt19937_64 rng(808);
  for (int shuffle = 0; shuffle < 6; ++shuffle) {
    std::shuffle(permuted.begin(), permuted.end(), rng);
    EXPECT_NEAR(grasp_quality(permuted, request).epsilon, reference.epsilon,
                1e-9 * reference.epsilon);
  }
}

TEST(WrenchSpace, CentredGraspsInvariantUnderRigidMotion) {
  // Lever arms along the normals: the orientation from the other contacts moves with them.
  std::mt19937_64 rng(707);
  int force_closures = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomGrasp grasp = centred_sphere_grasp(rng, 3 + trial % 4, 0.3 + 0.01 * trial);
    grasp.request.compute_volume = trial % 6 == 0;
    const GraspQuality reference = grasp_quality(grasp.contacts, grasp.request);
    force_closures += reference.force_closure;
    const Eigen::Isometry3d T = random_motion(rng);
    WrenchSpaceRequest request = grasp.request;
    request.center_of_mass = T * request.center_of_mass;
    const GraspQuality quality = grasp_quality(moved(grasp.contacts, T), request);
    ASSERT_EQ(quality.force_closure, reference.force_closure) << "trial " << trial;
    EXPECT_NEAR(quality.epsilon, reference.epsilon, 1e-9 * reference.epsilon) << trial;
    EXPECT_NEAR(quality.volume, reference.volume, 1e-9 * reference.volume) << trial;
  }
  EXPECT_GT(force_closures, 20);
}

TEST(WrenchSpace, ExplicitTangentsMoveWithTheGrasp) {
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    RandomGrasp grasp = random_grasp(rng, 4, 0.6);
    for (Contact& contact : grasp.contacts) contact.tangent = random_unit(rng);
    const GraspQuality reference = grasp_quality(grasp.contacts, grasp.request);
    if (!reference.force_closure) continue;
    ++checked;
    const Eigen::Isometry3d T = random_motion(rng);
    WrenchSpaceRequest request = grasp.request;
    request.center_of_mass = T * request.center_of_mass;
    const GraspQuality quality = grasp_quality(moved(grasp.contacts, T), request);
    EXPECT_NEAR(quality.epsilon, reference.epsilon, 1e-9 * reference.epsilon);
  }
  EXPECT_GT(checked, 5);
}

TEST(WrenchSpace, EpsilonNonDecreasingInMu) {
  // A smaller cone's edges are convex combinations of a larger one's edges and its axis (the
  // mean of the edges), so the hull only grows with mu.
  std::mt19937_64 rng(99);
  int grew = 0;
  for (int trial = 0; trial < 16; ++trial) {
    RandomGrasp grasp = random_grasp(rng, 3 + trial % 2, 0.0);
    double previous_epsilon = 0.0;
    double previous_volume = 0.0;
    for (double mu = 0.1; mu <= 1.5; mu += 0.2) {
      for (Contact& contact : grasp.contacts) contact.mu = mu;
      const GraspQuality quality = grasp_quality(grasp.contacts, grasp.request);
      EXPECT_GE(quality.epsilon, previous_epsilon - 1e-12) << "trial " << trial << " mu " << mu;
      EXPECT_GE(quality.volume, previous_volume * (1.0 - 1e-9)) << "trial " << trial;
      grew += quality.epsilon > previous_epsilon + 1e-6;
      previous_epsilon = quality.epsilon;
      previous_volume = quality.volume;
    }
  }
  EXPECT_GT(grew, 15);
}

TEST(WrenchSpace, SupportFunctionConfirmsHull) {
  // Independent of qhull: the ball of radius epsilon lies in the hull, so the support
  // function h(u) is at least epsilon in every direction; along the nearest facet's normal
  // it equals epsilon (the facet's vertices are wrenches).
  std::mt19937_64 rng(31);
  std::normal_distribution<double> normal(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; checked < 4 && trial < 50; ++trial) {
    const RandomGrasp grasp = random_grasp(rng, 3 + trial % 3, 0.5);
    const GraspQuality quality = grasp_quality(grasp.contacts, grasp.request);
    if (!quality.force_closure) continue;
    ++checked;
    const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
    EXPECT_NEAR(support(wrenches, quality.nearest_facet_normal), quality.epsilon, 1e-9);
    double smallest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 100000 / 4; ++i) {
      Wrench u;
      for (int d = 0; d < 6; ++d) u(d) = normal(rng);
      smallest = std::min(smallest, support(wrenches, u.normalized()));
    }
    EXPECT_GE(smallest, quality.epsilon - 1e-12) << "trial " << trial;
  }
  EXPECT_EQ(checked, 4);
  // The tetrahedron grasp too, with all 1e5 directions.
  const std::vector<Contact> contacts = tetrahedron_contacts(0.04, Eigen::Vector3d::Zero(), 0.5);
  WrenchSpaceRequest request;
  request.max_radius = 0.04;
  const GraspQuality quality = grasp_quality(contacts, request);
  const Wrenches wrenches = contact_wrenches(contacts, request);
  EXPECT_NEAR(support(wrenches, quality.nearest_facet_normal), quality.epsilon, 1e-9);
  for (int i = 0; i < 100000; ++i) {
    Wrench u;
    for (int d = 0; d < 6; ++d) u(d) = normal(rng);
    ASSERT_GE(support(wrenches, u.normalized()), quality.epsilon - 1e-12) << "direction " << i;
  }
}

TEST(WrenchSpace, HullDistanceAnalytic) {
  // Hypercube [-1, 1]^6 shifted by 2 e_1: nearest point (1, 0, ..., 0), distance 1; shifted by
  // 2 (e_1 + e_2): nearest (1, 1, 0, ...), distance sqrt 2; unshifted: the origin is inside.
  Wrenches cube(6, 64);
  for (int v = 0; v < 64; ++v) {
    for (int d = 0; d < 6; ++d) cube(d, v) = (v >> d) & 1 ? 1.0 : -1.0;
  }
  EXPECT_EQ(wrench_hull_distance(cube), 0.0);
  Wrench shift = Wrench::Zero();
  shift(0) = 2.0;
  EXPECT_NEAR(wrench_hull_distance(cube.colwise() + shift), 1.0, 1e-12);
  shift(1) = 2.0;
  EXPECT_NEAR(wrench_hull_distance(cube.colwise() + shift), std::sqrt(2.0), 1e-12);
  // A segment from (1, -1, 0..) to (1, 1, 0..): nearest its middle.
  Wrenches segment = Wrenches::Zero(6, 2);
  segment(0, 0) = segment(0, 1) = 1.0;
  segment(1, 0) = -1.0;
  segment(1, 1) = 1.0;
  EXPECT_NEAR(wrench_hull_distance(segment), 1.0, 1e-12);
  EXPECT_EQ(wrench_hull_distance(Wrenches(6, 0)), std::numeric_limits<double>::infinity());
}

TEST(WrenchSpace, HullDistanceAgreesWithQhull) {
  // Force closure (qhull) -> distance 0; a facet plane separating the origin by o > 0 ->
  // distance >= o (the hull lies behind that plane).
  std::mt19937_64 rng(77);
  int inside = 0;
  int outside = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const RandomGrasp grasp = random_grasp(rng, 3 + trial % 2, 0.2 + 0.01 * trial);
    const GraspQuality quality = grasp_quality(grasp.contacts, grasp.request);
    const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
    const double distance = wrench_hull_distance(wrenches);
    if (quality.force_closure) {
      ++inside;
      EXPECT_EQ(distance, 0.0) << trial;
      EXPECT_FALSE(origin_outside_wrench_hull(grasp.contacts, grasp.request)) << trial;
      continue;
    }
    ASSERT_FALSE(quality.nearest_facet_normal.isZero());
    const double separation = -support(wrenches, quality.nearest_facet_normal);
    if (separation > 1e-6) {
      ++outside;
      EXPECT_GE(distance, separation - 1e-12) << trial;
      EXPECT_TRUE(origin_outside_wrench_hull(grasp.contacts, grasp.request)) << trial;
    }
  }
  EXPECT_GT(inside, 10);
  EXPECT_GT(outside, 10);
  // Degenerate sets are "outside": no force closure possible.
  EXPECT_TRUE(origin_outside_wrench_hull({}, {}));
  EXPECT_TRUE(origin_outside_wrench_hull(random_grasp(rng, 2, 0.5).contacts, {}));
}

TEST(WrenchSpace, SkippingTheHullKeepsForceClosureQuality) {
  std::mt19937_64 rng(78);
  for (int trial = 0; trial < 30; ++trial) {
    RandomGrasp grasp = random_grasp(rng, 3 + trial % 2, 0.5);
    const GraspQuality full = grasp_quality(grasp.contacts, grasp.request);
    grasp.request.skip_hull_without_force_closure = true;
    const GraspQuality fast = grasp_quality(grasp.contacts, grasp.request);
    EXPECT_EQ(fast.force_closure, full.force_closure);
    EXPECT_EQ(fast.epsilon, full.epsilon);
    if (full.force_closure) {
      EXPECT_EQ(fast.volume, full.volume);
    }
  }
}

TEST(WrenchSpace, EpsilonWithoutVolumeEqualsQhulls) {
  // The expanding polytope against qhull's whole hull: same force closure, epsilon within
  // 1e-9 relative, same nearest facet; checked by the support function too.
  std::mt19937_64 rng(404);
  std::normal_distribution<double> normal(0.0, 1.0);
  int force_closures = 0;
  for (int trial = 0; trial < 80; ++trial) {
    RandomGrasp grasp = random_grasp(rng, 3 + trial % 4, 0.2 + 0.008 * trial);
    const GraspQuality full = grasp_quality(grasp.contacts, grasp.request);
    grasp.request.compute_volume = false;
    const GraspQuality fast = grasp_quality(grasp.contacts, grasp.request);
    ASSERT_EQ(fast.force_closure, full.force_closure) << trial;
    EXPECT_EQ(fast.volume, 0.0);
    if (!full.force_closure) {
      EXPECT_EQ(fast.epsilon, 0.0);
      continue;
    }
    ++force_closures;
    EXPECT_NEAR(fast.epsilon, full.epsilon, 1e-9 * full.epsilon) << trial;
    const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
    EXPECT_NEAR(support(wrenches, fast.nearest_facet_normal), fast.epsilon, 1e-9) << trial;
    for (int i = 0; i < 2000; ++i) {
      Wrench u;
      for (int d = 0; d < 6; ++d) u(d) = normal(rng);
      ASSERT_GE(support(wrenches, u.normalized()), fast.epsilon - 1e-12) << trial;
    }
    // Under a rigid motion too.
    const Eigen::Isometry3d T = random_motion(rng);
    WrenchSpaceRequest request = grasp.request;
    request.center_of_mass = T * request.center_of_mass;
    EXPECT_NEAR(grasp_quality(moved(grasp.contacts, T), request).epsilon, fast.epsilon,
                1e-9 * fast.epsilon);
  }
  EXPECT_GT(force_closures, 30);
  // Degenerate input stays degenerate.
  WrenchSpaceRequest request;
  request.compute_volume = false;
  EXPECT_FALSE(grasp_quality({}, request).force_closure);
  EXPECT_FALSE(grasp_quality(random_grasp(rng, 2, 0.8).contacts, request).force_closure);
}

/// A grasp of one of the kinds the planner meets: random contacts on a sphere (centre of
/// mass off the centre); on a sphere about the centre of mass; on a cylinder side about its
/// axis (normals horizontal, many lever arms along the normals); all in one plane.
RandomGrasp varied_grasp(std::mt19937_64& rng, int kind, int count, double mu) {
  if (kind == 0) return random_grasp(rng, count, mu);
  if (kind == 1) return centred_sphere_grasp(rng, count, mu);
  return testing::random_grasp(rng, kind == 2 ? GraspShape::StaggeredRing : GraspShape::Ring, count,
                               mu);
}

TEST(WrenchSpace, EpsilonWithoutVolumeEqualsQhullsOnVariedGrasps) {
  // The stress form of EpsilonWithoutVolumeEqualsQhulls, over the kinds of varied_grasp()
  // with 3-6 contacts: same force closure, epsilon within 1e-9 relative, the facet supports.
  std::mt19937_64 rng(909);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  int force_closures = 0;
  int qhull_failures = 0;
  for (int trial = 0; trial < 160; ++trial) {
    RandomGrasp grasp = varied_grasp(rng, trial % 4, 3 + trial % 4, mu(rng));
    const GraspQuality full = grasp_quality(grasp.contacts, grasp.request);
    grasp.request.compute_volume = false;
    const GraspQuality fast = grasp_quality(grasp.contacts, grasp.request);
    const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
    if (fast.force_closure) {  // the facet supports the hull, whatever qhull made of it
      EXPECT_NEAR(support(wrenches, fast.nearest_facet_normal), fast.epsilon, 1e-9) << trial;
    }
    if (full.nearest_facet_normal.isZero() && wrench_hull_distance(wrenches) == 0.0) {
      ++qhull_failures;  // no hull at all (since the joggled fallback: none expected)
      continue;
    }
    ASSERT_EQ(fast.force_closure, full.force_closure) << "trial " << trial;
    if (!full.force_closure) continue;
    ++force_closures;
    EXPECT_NEAR(fast.epsilon, full.epsilon, 1e-9 * full.epsilon) << trial;
  }
  EXPECT_GT(force_closures, 40);
  EXPECT_EQ(qhull_failures, 0);
}

TEST(WrenchSpace, FastQhullOptionsGiveTheDefaultHull) {
  // qhull without merging ("Qt Q0", with the fallback) against its merged 6-D defaults: the
  // same volume and epsilon within 1e-9 relative, the same force closure, on 3-8 contacts of
  // every kind of varied_grasp(), random mu, and a few nearly coplanar sets.
  std::mt19937_64 rng(1001);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 64; ++trial) {
    const int count = trial < 56 ? 3 + trial % 4 : 7 + trial % 2;  // few large: slow
    RandomGrasp grasp = varied_grasp(rng, trial % 4, count, mu(rng));
    grasp.request.volume_method = HullVolumeMethod::qhull;
    const GraspQuality fast = grasp_quality(grasp.contacts, grasp.request);
    grasp.request.fast_qhull = false;
    const GraspQuality reference = grasp_quality(grasp.contacts, grasp.request);
    ASSERT_EQ(fast.force_closure, reference.force_closure) << "trial " << trial;
    EXPECT_NEAR(fast.volume, reference.volume, 1e-9 * reference.volume) << trial;
    EXPECT_NEAR(fast.epsilon, reference.epsilon, 1e-9 * reference.epsilon) << trial;
    compared += reference.volume > 0.0;
  }
  EXPECT_GT(compared, 50);
  // Nearly flat raw sets (thickness 1e-8 in one coordinate) and the hypercube (every facet
  // has 32 coplanar vertices): qhull without merging fails there, the fallback answers.
  Wrenches flat = Wrenches::Random(6, 30);
  flat.row(3) = 1e-8 * Eigen::RowVectorXd::Random(30);
  WrenchSpaceRequest fast_request;
  fast_request.volume_method = HullVolumeMethod::qhull;
  WrenchSpaceRequest reference_request = fast_request;
  reference_request.fast_qhull = false;
  EXPECT_NEAR(wrench_hull_quality(flat, fast_request).volume,
              wrench_hull_quality(flat, reference_request).volume,
              1e-9 * wrench_hull_quality(flat, reference_request).volume);
  Wrenches cube(6, 64);
  for (int v = 0; v < 64; ++v) {
    for (int d = 0; d < 6; ++d) cube(d, v) = (v >> d) & 1 ? 1.0 : -1.0;
  }
  EXPECT_NEAR(wrench_hull_quality(cube, fast_request).volume, 64.0, 1e-9);
  EXPECT_NEAR(wrench_hull_quality(cube, fast_request).epsilon, 1.0, 1e-12);
}

TEST(WrenchSpace, ConcurrentCallsMatchSerialCalls) {
  std::mt19937_64 rng(123);
  std::vector<RandomGrasp> grasps;
  for (int i = 0; i < 30; ++i) {
    grasps.push_back(random_grasp(rng, 2 + i % 3, 0.5));
    grasps.back().request.compute_volume = i % 2 == 0;  // both methods
  }
  std::vector<GraspQuality> serial;
  for (const RandomGrasp& grasp : grasps) {
    serial.push_back(grasp_quality(grasp.contacts, grasp.request));
  }
  constexpr int kThreads = 4;
  std::vector<std::vector<GraspQuality>> parallel(kThreads,
                                                  std::vector<GraspQuality>(grasps.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int repeat = 0; repeat < 2; ++repeat) {
        for (std::size_t k = 0; k < grasps.size(); ++k) {
          // Each thread walks the grasps in its own order (reversed or rotated).
          const std::size_t n = grasps.size();
          const std::size_t i = t % 2 == 0 ? (k + 7 * t + repeat) % n : n - 1 - k;
          parallel[t][i] = grasp_quality(grasps[i].contacts, grasps[i].request);
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) {
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      EXPECT_EQ(parallel[t][i].force_closure, serial[i].force_closure);
      EXPECT_EQ(parallel[t][i].epsilon, serial[i].epsilon);  // bit for bit
      EXPECT_EQ(parallel[t][i].volume, serial[i].volume);
      EXPECT_EQ(parallel[t][i].nearest_facet_normal, serial[i].nearest_facet_normal);
    }
  }
}

TEST(WrenchSpace, BadArgumentsThrowWithMessage) {
  const std::vector<Contact> contacts = tetrahedron_contacts(0.04, Eigen::Vector3d::Zero(), 0.5);
  WrenchSpaceRequest request;
  request.cone_edges = 2;
  EXPECT_THAT(
      [&] { grasp_quality(contacts, request); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("cone_edges: must be at least 3, got 2")));
  request = {};
  request.max_radius = 0.0;
  EXPECT_THAT([&] { grasp_quality(contacts, request); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("max_radius: must be positive")));
  std::vector<Contact> bad = contacts;
  bad[2].mu = -0.1;
  EXPECT_THAT(
      [&] { grasp_quality(bad, {}); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("contacts[2].mu: must be finite and >= 0")));
  bad = contacts;
  bad[1].normal.setZero();
  EXPECT_THAT([&] { grasp_quality(bad, {}); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("contacts[1].normal: must be finite and non-zero")));
}

}  // namespace
}  // namespace primgrasp

namespace primgrasp {
namespace {

/// A random orthogonal map of R^3: a rotation, composed with a reflection when `reflect`.
Eigen::Matrix3d random_orthogonal(std::mt19937_64& rng, bool reflect) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix3d q = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                          .normalized()
                          .toRotationMatrix();
  if (reflect) {  // a Householder reflection about a random plane
    const Eigen::Vector3d u = random_unit(rng);
    q = q * (Eigen::Matrix3d::Identity() - 2.0 * u * u.transpose());
  }
  return q;
}

TEST(WrenchSpace, CongruentGraspsShareTheHullAndAreGrouped) {
  // A grasp mapped by a rotation or a reflection about its centre of mass (then moved
  // anywhere): the same key, the same force closure, epsilon and qhull volume (1e-9
  // relative), and congruence_map() takes its wrench set onto the copy's.
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> mu(0.2, 1.0);
  int force_closures = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomGrasp grasp = trial % 2 == 0 ? random_grasp(rng, 3 + trial % 4, mu(rng))
                                       : centred_sphere_grasp(rng, 3 + trial % 4, mu(rng));
    const Eigen::Matrix3d q = random_orthogonal(rng, trial % 3 != 0);
    const Eigen::Vector3d shift = 0.1 * random_unit(rng);
    const Eigen::Vector3d c = grasp.request.center_of_mass;
    RandomGrasp copy = grasp;
    copy.request.center_of_mass = c + shift;
    for (Contact& contact : copy.contacts) {
      contact.position = c + shift + q * (contact.position - c);
      contact.normal = q * contact.normal;
    }
    const GraspQuality reference = grasp_quality(grasp.contacts, grasp.request);
    const GraspQuality quality = grasp_quality(copy.contacts, copy.request);
    force_closures += reference.force_closure;
    ASSERT_EQ(quality.force_closure, reference.force_closure) << trial;
    EXPECT_NEAR(quality.volume, reference.volume, 1e-9 * reference.volume) << trial;
    EXPECT_NEAR(quality.epsilon, reference.epsilon, 1e-9 * reference.epsilon) << trial;
    const WrenchCongruenceKey a = wrench_congruence_key(grasp.contacts, grasp.request);
    const WrenchCongruenceKey b = wrench_congruence_key(copy.contacts, copy.request);
    EXPECT_TRUE(congruent(a, b)) << trial;
    // The map takes every wrench of the grasp onto one of the copy's.
    const Wrenches mapped = congruence_map(a, b) * contact_wrenches(grasp.contacts, grasp.request);
    const Wrenches target = contact_wrenches(copy.contacts, copy.request);
    for (Eigen::Index i = 0; i < mapped.cols(); ++i) {
      EXPECT_LT((target.colwise() - mapped.col(i)).colwise().norm().minCoeff(), 1e-12) << trial;
    }
    if (reference.force_closure) {  // and its nearest facet onto the copy's nearest facet
      const Wrench normal = congruence_map(a, b) * reference.nearest_facet_normal;
      EXPECT_NEAR(support(target, normal), quality.epsilon, 1e-9) << trial;
    }
  }
  EXPECT_GT(force_closures, 15);
}

TEST(WrenchSpace, NonCongruentGraspsWithEqualEpsilonAreNotGrouped) {
  std::mt19937_64 rng(5151);
  std::uniform_real_distribution<double> mu(0.2, 1.0);
  int extended = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const RandomGrasp grasp = random_grasp(rng, 5, mu(rng));
    const GraspQuality reference = grasp_quality(grasp.contacts, grasp.request);
    if (!reference.force_closure) continue;
    const WrenchCongruenceKey key = wrench_congruence_key(grasp.contacts, grasp.request);
    // The same contacts in another order (another link order): the same epsilon and volume,
    // but not matched contact by contact, so not grouped (the grouping is conservative).
    std::vector<Contact> swapped = grasp.contacts;
    std::swap(swapped[0], swapped[1]);
    EXPECT_NEAR(grasp_quality(swapped, grasp.request).epsilon, reference.epsilon,
                1e-9 * reference.epsilon);
    EXPECT_FALSE(congruent(key, wrench_congruence_key(swapped, grasp.request))) << trial;
    // One contact replaced by another whose wrenches all lie strictly inside the nearest
    // facet's half-space: the nearest facet stays, so epsilon is equal, the volume is not.
    // The lever arm along the normal (p - c ∥ n: t1 from the other contacts) is avoided by
    // random_grasp()'s off-centre centre of mass.
    for (int attempt = 0; attempt < 200; ++attempt) {
      RandomGrasp other = grasp;
      other.contacts[4].normal = random_unit(rng);
      other.contacts[4].position = 0.05 * other.contacts[4].normal;
      const Wrenches wrenches = contact_wrenches(other.contacts, other.request);
      const Eigen::RowVectorXd heights =
          reference.nearest_facet_normal.transpose() * wrenches.rightCols(8);
      if (heights.maxCoeff() > reference.epsilon - 1e-3) continue;
      // The old contact's wrenches below that facet too, the other four contacts' facet stays
      // only if it did not use contact 4's wrenches: check the epsilon itself.
      RandomGrasp epsilon_only = other;  // the expanding polytope first: microseconds
      epsilon_only.request.compute_volume = false;
      const double epsilon = grasp_quality(epsilon_only.contacts, epsilon_only.request).epsilon;
      if (std::abs(epsilon - reference.epsilon) > 1e-8 * reference.epsilon) continue;
      const GraspQuality quality = grasp_quality(other.contacts, other.request);
      EXPECT_NEAR(quality.epsilon, reference.epsilon, 1e-9 * reference.epsilon) << trial;
      if (std::abs(quality.volume - reference.volume) < 1e-6 * reference.volume) continue;
      EXPECT_FALSE(congruent(key, wrench_congruence_key(other.contacts, other.request))) << trial;
      ++extended;
      break;
    }
  }
  EXPECT_GT(extended, 3);
}

}  // namespace
}  // namespace primgrasp

namespace primgrasp {
namespace {

TEST(WrenchSpace, QhullFailureFallsBackToTheJoggledHull) {
  // Planar 6-contact grasps (varied_grasp() kind 3) on which qhull fails with both of its
  // option sets (a 6-D topology error such as QH6271): force closure and epsilon as without
  // the volume, the volume from the joggled hull, deterministic, and equal within 1e-9
  // relative to qhull's exact volume of the same set under an orthogonal map of R^6 (which
  // keeps the volume) where qhull succeeds on that one.
  // About 1 in 300 of them: this seed meets the first at trial 50 (then 163, 198).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  int joggled = 0;
  int joggled_force_closure = 0;
  int compared = 0;
  for (int trial = 0; trial < 51; ++trial) {
    RandomGrasp grasp = varied_grasp(rng, 3, 6, mu(rng));
    grasp.request.volume_method = HullVolumeMethod::qhull;  // the polytope does not fail here
    const GraspQuality full = grasp_quality(grasp.contacts, grasp.request);
    if (!full.volume_joggled) continue;
    ++joggled;
    WrenchSpaceRequest epsilon_only = grasp.request;
    epsilon_only.compute_volume = false;
    const GraspQuality fast = grasp_quality(grasp.contacts, epsilon_only);
    ASSERT_EQ(full.force_closure, fast.force_closure) << trial;
    EXPECT_EQ(full.epsilon, fast.epsilon) << trial;
    EXPECT_FALSE(fast.volume_joggled);
    joggled_force_closure += full.force_closure;
    EXPECT_GT(full.volume, 0.0) << trial;
    EXPECT_EQ(grasp_quality(grasp.contacts, grasp.request).volume, full.volume) << trial;
    const Wrenches wrenches = contact_wrenches(grasp.contacts, grasp.request);
    for (int attempt = 0; attempt < 4; ++attempt) {
      const Eigen::Matrix<double, 6, 6> map =
          Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(Eigen::Matrix<double, 6, 6>::Random())
              .householderQ();
      const GraspQuality turned = wrench_hull_quality(map * wrenches, grasp.request);
      if (turned.volume_joggled || turned.volume == 0.0) continue;
      EXPECT_NEAR(full.volume, turned.volume, 1e-9 * turned.volume) << trial;
      EXPECT_NEAR(full.epsilon, turned.epsilon, 1e-9 * turned.epsilon) << trial;
      // The polytope's exact hull of the unturned set, where qhull failed.
      WrenchSpaceRequest polytope = grasp.request;
      polytope.volume_method = HullVolumeMethod::polytope;
      const GraspQuality exact = wrench_hull_quality(wrenches, polytope);
      EXPECT_FALSE(exact.volume_joggled);
      EXPECT_NEAR(exact.volume, turned.volume, 1e-9 * turned.volume) << trial;
      EXPECT_NEAR(exact.epsilon, turned.epsilon, 1e-9 * turned.epsilon) << trial;
      ++compared;
      break;
    }
  }
  EXPECT_GT(joggled, 0);  // the case was met
  EXPECT_GT(joggled_force_closure, 0);
  EXPECT_GT(compared, 0);
  std::cout << joggled << " joggled, " << joggled_force_closure << " force closure, " << compared
            << " compared\n";
}

}  // namespace
}  // namespace primgrasp
