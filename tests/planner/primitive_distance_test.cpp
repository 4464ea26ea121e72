// The closed-form shape distances (primitive_distance.hpp) on many seeded random poses: against
// brute force over the features (box-box, box-sphere), against the boxes' distances to a fine
// inscribed and a circumscribed prism of the cylinder (box-cylinder), against FCL's GJK, with
// nearest points on both shapes, invariant under rigid motions, and in analytic cases.
#include "primitive_distance.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "box_triangle_distance.hpp"

namespace primgrasp {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d random_pose(std::mt19937_64& rng, double spread) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-spread, spread);
  Isometry3d T = Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  T.translation() = Vector3d(u(rng), u(rng), u(rng));
  return T;
}

Vector3d random_half(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.003, 0.05);
  return Vector3d(u(rng), u(rng), u(rng));
}

/// Distance of x (common frame) to the box [-half, half] posed by T: >= 0.
double point_box_distance(const Vector3d& half, const Isometry3d& T, const Vector3d& x) {
  const Vector3d p = T.inverse() * x;
  return (p - p.cwiseMax(-half).cwiseMin(half)).norm();
}

/// Distance of x to the solid cylinder posed by T.
double point_cylinder_distance(double radius, double half_height, const Isometry3d& T,
                               const Vector3d& x) {
  const Vector3d p = T.inverse() * x;
  const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - radius);
  const double axial = std::max(0.0, std::abs(p.z()) - half_height);
  return std::hypot(radial, axial);
}

double point_segment_distance(const Vector3d& x, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double l = ab.squaredNorm();
  const double t = l > 0.0 ? std::clamp((x - a).dot(ab) / l, 0.0, 1.0) : 0.0;
  return (a + t * ab - x).norm();
}

/// Segment-segment distance: the interior stationary point of the 2-D convex quadratic, or
/// the least of the four endpoint-segment distances.
double segment_segment_distance(const Vector3d& p, const Vector3d& q, const Vector3d& r,
                                const Vector3d& s) {
  double best = std::min({point_segment_distance(p, r, s), point_segment_distance(q, r, s),
                          point_segment_distance(r, p, q), point_segment_distance(s, p, q)});
  const Vector3d d1 = q - p, d2 = s - r, w = p - r;
  const double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2), d = d1.dot(w), e = d2.dot(w);
  const double den = a * c - b * b;
  if (den > 1e-18 * a * c) {
    const double t1 = (b * e - c * d) / den, t2 = (a * e - b * d) / den;
    if (t1 > 0.0 && t1 < 1.0 && t2 > 0.0 && t2 < 1.0)
      best = std::min(best, (p + t1 * d1 - r - t2 * d2).norm());
  }
  return best;
}

std::vector<Vector3d> box_corners(const Vector3d& half, const Isometry3d& T) {
  std::vector<Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(T * Vector3d((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(),
                                   (i & 4 ? 1 : -1) * half.z()));
  return corners;
}

/// The 12 edges of a box as corner index pairs.
std::vector<std::pair<int, int>> box_edges() {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) edges.emplace_back(i, i | bit);
  return edges;
}

/// Two disjoint boxes' distance by brute force: every vertex against the other box and every
/// edge pair (some nearest pair of two disjoint convex polytopes is vertex-face or edge-edge).
double brute_box_box_distance(const Vector3d& ha, const Isometry3d& Ta, const Vector3d& hb,
                              const Isometry3d& Tb) {
  const std::vector<Vector3d> ca = box_corners(ha, Ta), cb = box_corners(hb, Tb);
  double best = std::numeric_limits<double>::infinity();
  for (const Vector3d& v : ca) best = std::min(best, point_box_distance(hb, Tb, v));
  for (const Vector3d& v : cb) best = std::min(best, point_box_distance(ha, Ta, v));
  for (const auto& [i, j] : box_edges())
    for (const auto& [k, l] : box_edges())
      best = std::min(best, segment_segment_distance(ca[i], ca[j], cb[k], cb[l]));
  return best;
}

/// The box's distance to the prism of `sides` sides about the cylinder's axis with corner
/// radius `corner_radius` (inscribed: the cylinder's radius; circumscribed: radius / cos(pi /
/// sides)), by the exact box-triangle distance over its triangles.
double box_prism_distance(const Vector3d& half, const Isometry3d& T_box, double corner_radius,
                          double half_height, const Isometry3d& T_cylinder, int sides) {
  const Isometry3d T = T_box.inverse() * T_cylinder;
  auto corner = [&](int i, double z) {
    const double a = 2.0 * M_PI * i / sides;
    return Vector3d(T * Vector3d(corner_radius * std::cos(a), corner_radius * std::sin(a), z));
  };
  const Vector3d top = T * Vector3d(0, 0, half_height), bottom = T * Vector3d(0, 0, -half_height);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < sides; ++i) {
    const Vector3d a0 = corner(i, -half_height), a1 = corner(i + 1, -half_height);
    const Vector3d b0 = corner(i, half_height), b1 = corner(i + 1, half_height);
    for (const auto& [p, q, r] : {std::tuple{a0, a1, b1}, std::tuple{a0, b1, b0},
                                  std::tuple{bottom, a0, a1}, std::tuple{top, b0, b1}})
      best = std::min(best, box_triangle_distance(half, p, q, r).distance);
  }
  return best;
}

/// Whether two boxes overlap, by the separating axis theorem over their 15 axes.
bool boxes_overlap(const Vector3d& ha, const Isometry3d& Ta, const Vector3d& hb,
                   const Isometry3d& Tb) {
  std::vector<Vector3d> axes;
  for (int k = 0; k < 3; ++k) {
    axes.push_back(Ta.linear().col(k));
    axes.push_back(Tb.linear().col(k));
    for (int l = 0; l < 3; ++l) axes.push_back(Ta.linear().col(k).cross(Tb.linear().col(l)));
  }
  const Vector3d t = Tb.translation() - Ta.translation();
  for (const Vector3d& n : axes) {
    if (n.squaredNorm() < 1e-20) continue;
    const double ra = (Ta.linear().transpose() * n).cwiseAbs().dot(ha);
    const double rb = (Tb.linear().transpose() * n).cwiseAbs().dot(hb);
    if (std::abs(n.dot(t)) > ra + rb) return false;
  }
  return true;
}

TEST(PrimitiveDistance, BoxSphereMatchesThePointBoxDistance) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.005, 0.04);
  int positive = 0;
  for (int i = 0; i < 500; ++i) {
    const Vector3d half = random_half(rng);
    const Isometry3d T = random_pose(rng, 0.02);
    const Vector3d centre = random_pose(rng, 0.08).translation();
    const double radius = u(rng);
    const ShapePairNearest d = box_sphere_distance(half, T, centre, radius);
    const double expected = std::max(0.0, point_box_distance(half, T, centre) - radius);
    EXPECT_NEAR(d.distance, expected, 1e-12) << i;
    EXPECT_EQ(d.lower, d.distance);
    EXPECT_NEAR((d.on_first - d.on_second).norm(), d.distance, 1e-12) << i;
    EXPECT_LT(point_box_distance(half, T, d.on_first), 1e-12) << i;
    EXPECT_LT((d.on_second - centre).norm(), radius + 1e-12) << i;
    positive += d.distance > 0.0;
  }
  EXPECT_GT(positive, 200);
}

TEST(PrimitiveDistance, CylinderSphereMatchesThePointCylinderDistance) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(0.005, 0.04);
  int positive = 0;
  for (int i = 0; i < 500; ++i) {
    const double radius = u(rng), half_height = u(rng), sphere = u(rng);
    const Isometry3d T = random_pose(rng, 0.02);
    const Vector3d centre = random_pose(rng, 0.08).translation();
    const ShapePairNearest d = cylinder_sphere_distance(radius, half_height, T, centre, sphere);
    const double expected =
        std::max(0.0, point_cylinder_distance(radius, half_height, T, centre) - sphere);
    EXPECT_NEAR(d.distance, expected, 1e-12) << i;
    EXPECT_NEAR((d.on_first - d.on_second).norm(), d.distance, 1e-12) << i;
    EXPECT_LT(point_cylinder_distance(radius, half_height, T, d.on_first), 1e-12) << i;
    EXPECT_LT((d.on_second - centre).norm(), sphere + 1e-12) << i;
    positive += d.distance > 0.0;
  }
  EXPECT_GT(positive, 200);
}

TEST(PrimitiveDistance, BoxBoxMatchesBruteForceAndFcl) {
  std::mt19937_64 rng(33);
  int positive = 0, zero = 0, tolerated = 0;
  for (int i = 0; i < 600; ++i) {
    const Vector3d ha = random_half(rng), hb = random_half(rng);
    const Isometry3d Ta = random_pose(rng, 0.05), Tb = random_pose(rng, 0.05);
    const ShapePairNearest d = box_box_distance(ha, Ta, hb, Tb);
    const ShapePairNearest by_faces = exact_box_box_distance(ha, Ta, hb, Tb);
    EXPECT_NEAR(d.distance, by_faces.distance, 1e-12) << i;
    EXPECT_NEAR(d.lower, d.distance, 1e-12) << i;
    // Within a tolerance: bounds around the exact distance, within it, exact below 1 mm.
    const ShapePairNearest loose = box_box_distance(ha, Ta, hb, Tb, 0.5, 1e-3);
    EXPECT_LE(loose.lower, by_faces.distance + 1e-12) << i;
    EXPECT_GE(loose.distance, by_faces.distance - 1e-12) << i;
    EXPECT_GE(loose.lower, loose.distance - 0.5 * std::max(0.0, loose.distance - 1e-3) - 1e-12)
        << i;
    EXPECT_NEAR((loose.on_first - loose.on_second).norm(), loose.distance, 1e-12) << i;
    tolerated += loose.distance > loose.lower + 1e-9;
    EXPECT_NEAR((d.on_first - d.on_second).norm(), d.distance, 1e-12) << i;
    if (d.distance > 0.0) {  // an intersecting pair's points are only near the overlap
      EXPECT_LT(point_box_distance(ha, Ta, d.on_first), 1e-12) << i;
      EXPECT_LT(point_box_distance(hb, Tb, d.on_second), 1e-12) << i;
    }
    // FCL's GJK answers the distance of two points of the shapes: never below the distance
    // (it ends up to 1% above it on some pairs); it tells intersecting pairs apart.
    fcl::DistanceRequestd request;
    request.gjk_solver_type = fcl::GST_INDEP;
    fcl::DistanceResultd result;
    const fcl::Boxd a(2.0 * ha), b(2.0 * hb);
    fcl::distance(&a, Ta, &b, Tb, request, result);
    EXPECT_LE(d.distance, std::max(0.0, result.min_distance) + 1e-9) << i;
    const bool overlap = boxes_overlap(ha, Ta, hb, Tb);
    EXPECT_EQ(d.distance == 0.0, overlap) << i;
    if (overlap) {
      ++zero;
      continue;
    }
    ++positive;
    EXPECT_NEAR(d.distance, brute_box_box_distance(ha, Ta, hb, Tb), 1e-12) << i;
  }
  EXPECT_GT(positive, 200);
  EXPECT_GT(zero, 50);
  EXPECT_GT(tolerated, 10);
}

TEST(PrimitiveDistance, BoxBoxInsideAndAnalytic) {
  // Face to face 10 mm apart; one box inside the other.
  Isometry3d Ta = Isometry3d::Identity(), Tb = Isometry3d::Identity();
  Tb.translation() = Vector3d(0.03, 0.001, 0.0);
  ShapePairNearest d =
      box_box_distance(Vector3d(0.01, 0.01, 0.01), Ta, Vector3d(0.01, 0.02, 0.02), Tb);
  EXPECT_NEAR(d.distance, 0.01, 1e-15);
  d = box_box_distance(Vector3d(0.01, 0.01, 0.01), Ta, Vector3d(0.05, 0.05, 0.05), Tb);
  EXPECT_EQ(d.distance, 0.0);
}

TEST(PrimitiveDistance, ParallelFacesMeetAtTheMiddleOfTheirOverlap) {
  // Face to face 5 mm apart: the tied nearest points are the middle of the overlap, wherever
  // the pair is moved to.
  std::mt19937_64 rng(36);
  const Vector3d ha(0.01, 0.01, 0.01), hb(0.05, 0.05, 0.005);
  for (const auto& [x, expected_x] : {std::pair{0.03, 0.0}, std::pair{0.055, 0.0075}}) {
    Isometry3d Tb = Isometry3d::Identity();
    Tb.translation() = Vector3d(x, 0.0, 0.02);
    for (int i = 0; i < 20; ++i) {
      const Isometry3d M = i == 0 ? Isometry3d::Identity() : random_pose(rng, 1.0);
      for (bool swapped : {false, true}) {
        const ShapePairNearest d =
            swapped ? box_box_distance(hb, M * Tb, ha, M) : box_box_distance(ha, M, hb, M * Tb);
        const Vector3d on_a = M.inverse() * (swapped ? d.on_second : d.on_first);
        const Vector3d on_b = M.inverse() * (swapped ? d.on_first : d.on_second);
        EXPECT_NEAR(d.distance, 0.005, 1e-12);
        EXPECT_LT((on_a - Vector3d(expected_x, 0.0, 0.01)).norm(), 1e-9) << x << " " << i;
        EXPECT_LT((on_b - Vector3d(expected_x, 0.0, 0.015)).norm(), 1e-9) << x << " " << i;
      }
    }
  }
}

TEST(PrimitiveDistance, BoxCylinderLiesBetweenInscribedAndCircumscribedPrisms) {
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> u(0.005, 0.04);
  constexpr int kSides = 512;
  int exact = 0, declined = 0, tolerated = 0, zero = 0;
  for (int i = 0; i < 300; ++i) {
    const Vector3d half = random_half(rng);
    const double radius = u(rng), half_height = u(rng);
    const Isometry3d Tb = random_pose(rng, 0.06), Tc = random_pose(rng, 0.06);
    const double inner =
        box_prism_distance(half, Tb, radius, half_height, Tc, kSides);  // >= the distance
    const double outer = box_prism_distance(half, Tb, radius / std::cos(M_PI / kSides), half_height,
                                            Tc, kSides);  // <= the distance
    const std::optional<ShapePairNearest> d =
        box_cylinder_distance(half, Tb, radius, half_height, Tc);
    const std::optional<ShapePairNearest> loose =
        box_cylinder_distance(half, Tb, radius, half_height, Tc, 0.5, 1e-3);
    ASSERT_TRUE(loose || !d) << i;  // a tolerance never declines what the exact query answers
    if (!loose) {
      ++declined;
      continue;
    }
    for (const ShapePairNearest& r : {*loose}) {
      EXPECT_LE(r.lower, r.distance) << i;
      EXPECT_LE(r.lower, inner + 1e-12) << i;
      EXPECT_GE(r.distance, outer - 1e-12) << i;
      EXPECT_NEAR((r.on_first - r.on_second).norm(), r.distance, 1e-12) << i;
      if (r.distance > 0.0) {
        EXPECT_LT(point_box_distance(half, Tb, r.on_first), 1e-12) << i;
        EXPECT_LT(point_cylinder_distance(radius, half_height, Tc, r.on_second), 1e-12) << i;
      }
      // Within the tolerance, exact below its threshold.
      EXPECT_GE(r.lower, r.distance - 0.5 * std::max(0.0, r.distance - 1e-3) - 1e-12) << i;
    }
    tolerated += !d;
    if (!d) continue;
    ++exact;
    zero += d->distance == 0.0;
    EXPECT_NEAR(d->lower, d->distance, 1e-12) << i;
    EXPECT_GE(d->distance, outer - 1e-12) << i;
    EXPECT_LE(d->distance, inner + 1e-12) << i;
    if (inner <= 0.0) {  // intersecting: 0, or as good as (alternating projections)
      EXPECT_LT(d->distance, 1e-11) << i;
    }
  }
  EXPECT_GT(exact, 100);
  EXPECT_GT(zero, 10);
  EXPECT_GT(declined + tolerated, 10);
}

TEST(PrimitiveDistance, RigidMotionsDoNotChangeTheDistances) {
  std::mt19937_64 rng(35);
  for (int i = 0; i < 200; ++i) {
    const Vector3d ha = random_half(rng), hb = random_half(rng);
    const Isometry3d Ta = random_pose(rng, 0.05), Tb = random_pose(rng, 0.05);
    const Isometry3d M = random_pose(rng, 1.0);
    const double r = hb.x(), h = hb.z();
    EXPECT_NEAR(box_box_distance(ha, Ta, hb, Tb).distance,
                box_box_distance(ha, M * Ta, hb, M * Tb).distance, 1e-12)
        << i;
    EXPECT_NEAR(box_sphere_distance(ha, Ta, Tb.translation(), r).distance,
                box_sphere_distance(ha, M * Ta, M * Tb.translation(), r).distance, 1e-12)
        << i;
    EXPECT_NEAR(cylinder_sphere_distance(r, h, Ta, Tb.translation(), ha.x()).distance,
                cylinder_sphere_distance(r, h, M * Ta, M * Tb.translation(), ha.x()).distance,
                1e-12)
        << i;
    const auto c = box_cylinder_distance(ha, Ta, r, h, Tb);
    const auto moved = box_cylinder_distance(ha, M * Ta, r, h, M * Tb);
    ASSERT_EQ(c.has_value(), moved.has_value()) << i;
    if (c) {
      EXPECT_NEAR(c->distance, moved->distance, 1e-12) << i;
    }
  }
}

TEST(PrimitiveDistance, BoxBesideACylinderIsExact) {
  // A box 10 mm off a cylinder's side, facing it: exact; above its cap, near its axis: the
  // slab bound makes it exact too.
  const Isometry3d Tc = Isometry3d::Identity();
  Isometry3d Tb = Isometry3d::Identity();
  Tb.translation() = Vector3d(0.04 + 0.01 + 0.005, 0.0, 0.0);
  auto d = box_cylinder_distance(Vector3d(0.005, 0.01, 0.01), Tb, 0.04, 0.05, Tc);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->distance, 0.01, 1e-15);
  Tb.translation() = Vector3d(0.0, 0.0, 0.05 + 0.01 + 0.005);
  d = box_cylinder_distance(Vector3d(0.01, 0.01, 0.005), Tb, 0.04, 0.05, Tc);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->distance, 0.01, 1e-15);
}

}  // namespace
}  // namespace primgrasp
