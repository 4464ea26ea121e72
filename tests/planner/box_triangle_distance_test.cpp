// The analytic box-triangle distance against a brute force over every feature pair and
// against FCL's GJK (an upper bound, equal within its tolerance on all but slivers), on many seeded
// random pairs, and in analytic cases.
#include "box_triangle_distance.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace primgrasp {
namespace {

using Eigen::Vector3d;

/// The point of segment [p, q] nearest segment [r, s] and vice versa, by sampling-free
/// minimisation: the 2-D convex quadratic over the unit square, its interior minimum or the
/// minimum over the four edges (each a clamped 1-D projection).
double segment_segment_distance(const Vector3d& p, const Vector3d& q, const Vector3d& r,
                                const Vector3d& s) {
  auto point_segment = [](const Vector3d& x, const Vector3d& a, const Vector3d& b) {
    const Vector3d ab = b - a;
    const double l = ab.squaredNorm();
    const double t = l > 0.0 ? std::clamp((x - a).dot(ab) / l, 0.0, 1.0) : 0.0;
    return (a + t * ab - x).norm();
  };
  double best = std::min({point_segment(p, r, s), point_segment(q, r, s), point_segment(r, p, q),
                          point_segment(s, p, q)});
  const Vector3d d1 = q - p, d2 = s - r, w = p - r;
  const double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2), d = d1.dot(w), e = d2.dot(w);
  const double den = a * c - b * b;
  if (den > 1e-18 * a * c) {
    const double t1 = (b * e - c * d) / den, t2 = (a * e - b * d) / den;
    if (t1 >= 0.0 && t1 <= 1.0 && t2 >= 0.0 && t2 <= 1.0)
      best = std::min(best, (p + t1 * d1 - r - t2 * d2).norm());
  }
  return best;
}

/// Distance from x to the triangle a b c: inside the prism, to the plane; else to the edges.
double point_triangle_distance(const Vector3d& x, const Vector3d& a, const Vector3d& b,
                               const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0.0) {
    const Vector3d f = x - (n.dot(x - a) / nn) * n;
    if ((b - a).cross(f - a).dot(n) >= 0 && (c - b).cross(f - b).dot(n) >= 0 &&
        (a - c).cross(f - c).dot(n) >= 0)
      return (x - f).norm();
  }
  return std::min({segment_segment_distance(x, x, a, b), segment_segment_distance(x, x, b, c),
                   segment_segment_distance(x, x, c, a)});
}

/// The brute force: every vertex-face and edge-edge pair of the two polytopes.
double brute_force_distance(const Vector3d& h, const Vector3d& a, const Vector3d& b,
                            const Vector3d& c) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vector3d* v : {&a, &b, &c})
    best = std::min(best, (*v - v->cwiseMax(-h).cwiseMin(h)).norm());
  Vector3d corners[8];
  for (int i = 0; i < 8; ++i)
    corners[i] = Vector3d(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
  for (const Vector3d& v : corners) best = std::min(best, point_triangle_distance(v, a, b, c));
  const Vector3d* tri[3] = {&a, &b, &c};
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) {
      const int j = i | (1 << k);
      if (j == i) continue;  // each box edge once: from a corner to the one across axis k
      for (int e = 0; e < 3; ++e)
        best = std::min(
            best, segment_segment_distance(corners[i], corners[j], *tri[e], *tri[(e + 1) % 3]));
    }
  return best;
}

/// Whether the triangle meets the box: what is left of it after clipping by the box's six
/// half-spaces (Sutherland-Hodgman) is not empty.
bool clipped_triangle_is_not_empty(const Vector3d& h, const Vector3d& a, const Vector3d& b,
                                   const Vector3d& c) {
  std::vector<Vector3d> polygon = {a, b, c}, next;
  for (int k = 0; k < 3; ++k)
    for (double side : {-1.0, 1.0}) {
      // Keep side * x_k <= h_k.
      next.clear();
      for (size_t i = 0; i < polygon.size(); ++i) {
        const Vector3d& p = polygon[i];
        const Vector3d& q = polygon[(i + 1) % polygon.size()];
        const double fp = side * p[k] - h[k], fq = side * q[k] - h[k];
        if (fp <= 0.0) next.push_back(p);
        if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0))
          next.push_back(p + (fp / (fp - fq)) * (q - p));
      }
      polygon.swap(next);
      if (polygon.empty()) return false;
    }
  return true;
}

/// A random pair: box half extents 2-50 mm, a triangle of size 1-100 mm around a point within
/// 80 mm; one pair in four with a triangle edge or the triangle's plane aligned to the box's
/// axes (the parallel cases).
void random_pair(std::mt19937_64& rng, Vector3d& h, Vector3d& a, Vector3d& b, Vector3d& c) {
  std::uniform_real_distribution<double> half(0.002, 0.05), around(-0.08, 0.08), size(0.001, 0.1);
  std::normal_distribution<double> g(0.0, 1.0);
  h = Vector3d(half(rng), half(rng), half(rng));
  const Vector3d centre(around(rng), around(rng), around(rng));
  const double s = size(rng);
  a = centre + s * Vector3d(g(rng), g(rng), g(rng));
  b = centre + s * Vector3d(g(rng), g(rng), g(rng));
  c = centre + s * Vector3d(g(rng), g(rng), g(rng));
  switch (rng() % 8) {
    case 0: {  // the plane parallel to a box face
      const int k = static_cast<int>(rng() % 3);
      b[k] = c[k] = a[k];
      break;
    }
    case 1: {  // an edge along a box axis
      const int k = static_cast<int>(rng() % 3);
      b = a;
      b[k] += s;
      break;
    }
    default:
      break;
  }
}

TEST(BoxTriangleDistance, MatchesTheBruteForceOverFeaturePairsOnRandomPairs) {
  std::mt19937_64 rng(11);
  int disjoint = 0;
  for (int i = 0; i < 20000; ++i) {
    Vector3d h, a, b, c;
    random_pair(rng, h, a, b, c);
    const double gap = box_triangle_gap(h, a, b, c);
    const BoxTriangleNearest d = box_triangle_distance(h, a, b, c);
    if (gap <= 0.0) {
      EXPECT_EQ(d.distance, 0.0) << i;
      EXPECT_TRUE(clipped_triangle_is_not_empty(h, a, b, c)) << "pair " << i;
      continue;
    }
    EXPECT_FALSE(clipped_triangle_is_not_empty(h, a, b, c)) << "pair " << i;
    ++disjoint;
    const double reference = brute_force_distance(h, a, b, c);
    ASSERT_NEAR(d.distance, reference, 1e-9) << "pair " << i;
    EXPECT_LE(gap, d.distance + 1e-12) << "the gap is a lower bound, pair " << i;
    // The points lie on their bodies and are `distance` apart.
    EXPECT_TRUE((d.on_box.cwiseAbs() - h).maxCoeff() <= 1e-12) << i;
    EXPECT_NEAR(point_triangle_distance(d.on_triangle, a, b, c), 0.0, 1e-9) << i;
    EXPECT_NEAR((d.on_triangle - d.on_box).norm(), d.distance, 1e-12) << i;
  }
  EXPECT_GT(disjoint, 10000);
}

TEST(BoxTriangleDistance, MatchesFclGjkOnRandomPairs) {
  const fcl::detail::GJKSolver_indep<double> solver;
  std::mt19937_64 rng(12);
  int disjoint = 0, intersecting = 0, gjk_off = 0;
  for (int i = 0; i < 5000; ++i) {
    Vector3d h, a, b, c;
    random_pair(rng, h, a, b, c);
    const fcl::Boxd box(2.0 * h);
    double fcl_distance = 0.0;
    fcl::Vector3d p1, p2;
    const bool separate = solver.shapeTriangleDistance(box, fcl::Transform3d::Identity(), a, b, c,
                                                       &fcl_distance, &p1, &p2);
    const BoxTriangleNearest d = box_triangle_distance(h, a, b, c);
    if (d.distance == 0.0) {
      ++intersecting;
      if (separate && fcl_distance >= 1e-6) ++gjk_off;
      continue;
    }
    ++disjoint;
    // GJK's answer is the distance of two points of the bodies, so never below the true
    // one; it agrees within its tolerance except on a few slivers, where it stops early or
    // even misses an intersection (the brute force and clipping test above agree with ours).
    if (!separate || std::abs(d.distance - fcl_distance) > 1e-6 * std::max(1.0, fcl_distance))
      ++gjk_off;
    else
      EXPECT_LE(d.distance, fcl_distance + 1e-12) << i;
  }
  EXPECT_LT(gjk_off, (disjoint + intersecting) / 100);
  EXPECT_GT(disjoint, 2000);
  EXPECT_GT(intersecting, 50);
}

TEST(BoxTriangleDistance, GapStopsEarlyOnlyAboveEnough) {
  // With `enough`, the gap is the full one below it, and some value no less than it above.
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-0.01, 0.05);
  for (int i = 0; i < 5000; ++i) {
    Vector3d h, a, b, c;
    random_pair(rng, h, a, b, c);
    const double full = box_triangle_gap(h, a, b, c), enough = u(rng);
    const double early = box_triangle_gap(h, a, b, c, enough);
    EXPECT_LE(early, full) << i;
    if (full < enough)
      EXPECT_EQ(early, full) << i;
    else
      EXPECT_GE(early, enough) << i;
  }
}

TEST(BoxTriangleDistance, AnalyticCases) {
  const Vector3d h(0.01, 0.02, 0.03);
  // A triangle parallel to the top face, over it: the height above the face.
  BoxTriangleNearest d = box_triangle_distance(h, Vector3d(-0.1, -0.1, 0.05),
                                               Vector3d(0.1, -0.1, 0.05), Vector3d(0, 0.1, 0.05));
  EXPECT_NEAR(d.distance, 0.02, 1e-15);
  EXPECT_NEAR(d.on_box.z(), 0.03, 1e-15);
  // Its edge across the box's edge (x = 0.01, z = 0.03), 5 mm off along the diagonal.
  const double off = 0.005 / std::sqrt(2.0);
  d = box_triangle_distance(h, Vector3d(0.01 + off, -0.1, 0.03 + off),
                            Vector3d(0.01 + off, 0.1, 0.03 + off), Vector3d(0.1, 0.0, 0.1));
  EXPECT_NEAR(d.distance, 0.005, 1e-15);
  // Edge-edge, skew: a triangle edge along x over the box's top edge along y.
  d = box_triangle_distance(h, Vector3d(-0.1, 0.02 + 0.004, 0.03 + 0.003),
                            Vector3d(0.1, 0.02 + 0.004, 0.03 + 0.003), Vector3d(0, 0.1, 0.1));
  EXPECT_NEAR(d.distance, 0.005, 1e-15);
  // A vertex near the box's corner.
  d = box_triangle_distance(h, Vector3d(0.011, 0.022, 0.032), Vector3d(0.1, 0.05, 0.05),
                            Vector3d(0.05, 0.1, 0.05));
  EXPECT_NEAR(d.distance, 3e-3, 1e-15);
  // A triangle through the box: 0.
  d = box_triangle_distance(h, Vector3d(-1, -1, 0), Vector3d(1, -1, 0), Vector3d(0, 1, 0));
  EXPECT_EQ(d.distance, 0.0);
  EXPECT_LE(box_triangle_gap(h, Vector3d(-1, -1, 0), Vector3d(1, -1, 0), Vector3d(0, 1, 0)), 0.0);
}

TEST(BoxTriangleDistance, InvariantUnderTheBoxsSymmetries) {
  // Mirroring the triangle in a box plane, or swapping its vertices' order, changes nothing.
  std::mt19937_64 rng(13);
  for (int i = 0; i < 2000; ++i) {
    Vector3d h, a, b, c;
    random_pair(rng, h, a, b, c);
    const double d = box_triangle_distance(h, a, b, c).distance;
    const Vector3d m(rng() % 2 ? 1.0 : -1.0, rng() % 2 ? 1.0 : -1.0, -1.0);
    EXPECT_NEAR(
        box_triangle_distance(h, m.cwiseProduct(a), m.cwiseProduct(b), m.cwiseProduct(c)).distance,
        d, 1e-12)
        << i;
    EXPECT_NEAR(box_triangle_distance(h, c, b, a).distance, d, 1e-12) << i;
  }
}

TEST(BoxTriangleDistance, DisjointDistanceIsExactBelowBeyond) {
  // With `beyond`, the answer is the exact one (to the bit, points too) when nearer than it,
  // and some distance no less than it otherwise.
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(0.0, 0.06);
  int below = 0, above = 0;
  for (int i = 0; i < 5000; ++i) {
    Vector3d h, a, b, c;
    random_pair(rng, h, a, b, c);
    if (box_triangle_gap(h, a, b, c) <= 0.0) continue;
    const BoxTriangleNearest full = disjoint_box_triangle_distance(h, a, b, c);
    const double beyond = rng() % 4 == 0 ? full.distance : u(rng);
    const BoxTriangleNearest early = disjoint_box_triangle_distance(h, a, b, c, beyond);
    if (full.distance < beyond) {
      ++below;
      EXPECT_EQ(early.distance, full.distance) << i;
      EXPECT_EQ(early.on_box, full.on_box) << i;
      EXPECT_EQ(early.on_triangle, full.on_triangle) << i;
    } else {
      ++above;
      EXPECT_GE(early.distance, beyond) << i;
    }
  }
  EXPECT_GT(below, 500);
  EXPECT_GT(above, 500);
}

TEST(BoxTriangleDistance, GapAndDistanceInvariantUnderPermutingTheBoxsAxes) {
  // Relabelling the axes (box extents and coordinates alike) is a rotation: the distance and
  // the gap (which tries the axes across the box's longest one first) stay the same.
  std::mt19937_64 rng(16);
  const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  auto permuted = [](const Vector3d& v, const int* p) {
    return Vector3d(v[p[0]], v[p[1]], v[p[2]]);
  };
  for (int i = 0; i < 2000; ++i) {
    Vector3d h, a, b, c;
    random_pair(rng, h, a, b, c);
    const double gap = box_triangle_gap(h, a, b, c);
    const double d = box_triangle_distance(h, a, b, c).distance;
    for (const int* p : permutations) {
      const Vector3d ph = permuted(h, p), pa = permuted(a, p), pb = permuted(b, p),
                     pc = permuted(c, p);
      const double permuted_gap = box_triangle_gap(ph, pa, pb, pc);
      EXPECT_NEAR(permuted_gap, gap, 1e-12) << i;
      EXPECT_EQ(permuted_gap > 0.0, gap > 0.0) << i;
      EXPECT_NEAR(box_triangle_distance(ph, pa, pb, pc).distance, d, 1e-12) << i;
    }
  }
}

}  // namespace
}  // namespace primgrasp
