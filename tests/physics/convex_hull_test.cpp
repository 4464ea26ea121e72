// The convex hull of a mesh's vertices (physics/src/convex_hull): libqhull_r, as a closed
// outward triangle mesh over the input's own vertices.
#include "convex_hull.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

namespace primgrasp {
namespace {

/// `count` points drawn uniformly in the box [-half, half] (a mesh without triangles: the hull
/// reads only the vertices).
TriangleMesh random_points(std::mt19937& rng, int count, const Eigen::Vector3d& half) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TriangleMesh points;
  for (int i = 0; i < count; ++i)
    points.vertices.emplace_back(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
  return points;
}

Eigen::Isometry3d random_motion(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

using Key = std::tuple<double, double, double>;
Key key_of(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

TEST(ConvexHull, ClosedOutwardAndHoldsEveryPointOnSeededRandomClouds) {
  std::mt19937 rng(16);
  for (int sample = 0; sample < 200; ++sample) {
    const Eigen::Vector3d half(0.01 + 0.1 * (sample % 7), 0.02 + 0.05 * (sample % 5), 0.03);
    TriangleMesh points = random_points(rng, 4 + sample % 60, half);
    points = transformed(points, random_motion(rng));
    const std::optional<TriangleMesh> hull = physics_detail::convex_hull(points);
    ASSERT_TRUE(hull) << "sample " << sample;
    EXPECT_TRUE(is_closed(*hull)) << "sample " << sample;
    EXPECT_GT(signed_volume(*hull), 0.0) << "sample " << sample << ": triangles face outward";
    // Every input point is inside or on every face's plane; 1e-12 m is rounding at 1 m.
    double outside = 0.0;
    for (int t = 0; t < int(hull->triangles.size()); ++t) {
      const Eigen::Vector3d n = face_normal(*hull, t);
      const Eigen::Vector3d& a = hull->vertices[std::size_t(hull->triangles[t].x())];
      for (const Eigen::Vector3d& p : points.vertices) outside = std::max(outside, n.dot(p - a));
    }
    EXPECT_LT(outside, 1e-12) << "sample " << sample;
    // Its corners are input points, bit for bit.
    std::set<Key> input;
    for (const Eigen::Vector3d& p : points.vertices) input.insert(key_of(p));
    for (const Eigen::Vector3d& v : hull->vertices)
      EXPECT_TRUE(input.count(key_of(v))) << "sample " << sample << ": a corner qhull made up";
  }
}

TEST(ConvexHull, PointsInABoxWithItsCornersHaveTheBoxsVolume) {
  std::mt19937 rng(7);
  for (int sample = 0; sample < 100; ++sample) {
    const Eigen::Vector3d half(0.02 + 0.01 * (sample % 9), 0.05, 0.01 + 0.02 * (sample % 4));
    TriangleMesh points = random_points(rng, 50, half);
    for (int i = 0; i < 8; ++i)
      points.vertices.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                                   (i & 4) ? half.z() : -half.z());
    const Eigen::Isometry3d T = random_motion(rng);
    const std::optional<TriangleMesh> hull = physics_detail::convex_hull(transformed(points, T));
    ASSERT_TRUE(hull);
    const double box = 8.0 * half.prod();
    EXPECT_NEAR(signed_volume(*hull), box, 1e-9 * box) << "sample " << sample;
    EXPECT_EQ(hull->vertices.size(), 8u)
        << "sample " << sample << ": the inner points are no corners";
  }
}

TEST(ConvexHull, PointsInAPlaneOrFewerThanFourHaveNoHull) {
  TriangleMesh flat;
  for (int i = 0; i < 20; ++i) flat.vertices.emplace_back(0.01 * i, 0.03 * (i % 3), 0.0);
  EXPECT_FALSE(physics_detail::convex_hull(flat));
  TriangleMesh three;
  three.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 1}};
  EXPECT_FALSE(physics_detail::convex_hull(three));
}

}  // namespace
}  // namespace primgrasp
