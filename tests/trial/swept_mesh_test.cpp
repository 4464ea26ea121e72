#include "swept_mesh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace primgrasp::trial {
namespace {

using Eigen::Vector3d;

/// Area of a regular N-gon of circumradius r.
double ngon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2.0 * M_PI / n); }

TEST(SweepEllipses, RandomProfilesAreClosedWithTheFrustumVolume) {
  // Between two coaxial stations of one N-gon shape the solid is a frustum of a pyramid:
  // V = h/3 (A1 + A2 + sqrt(A1 A2)), exactly, so the mesh's divergence-theorem volume must agree
  // to roundoff.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> radius(0.002, 0.08), step(0.001, 0.05);
  for (int sample = 0; sample < 50; ++sample) {
    const int n = 8 + sample % 40;
    std::vector<EllipseStation> stations = {{0.0, 0, 0}};
    double t = 0.0, expected = 0.0, previous_area = 0.0;
    const int rings = 2 + sample % 7;
    for (int k = 0; k < rings; ++k) {
      const double r = radius(rng);
      const double h = k == 0 ? 0.0 : step(rng);
      t += h;
      const double area = ngon_area(r, n);
      if (k > 0) expected += h / 3.0 * (area + previous_area + std::sqrt(area * previous_area));
      previous_area = area;
      stations.push_back({t, r, r});
    }
    stations.push_back({t, 0, 0});
    const TriangleMesh mesh =
        sweep_ellipses(stations, Vector3d(0.1, -0.2, 0.3), Vector3d(1, 2, 3), Vector3d::UnitX(), n);
    EXPECT_TRUE(is_closed(mesh)) << "sample " << sample;
    EXPECT_NEAR(signed_volume(mesh), expected, 1e-12 + 1e-9 * expected) << "sample " << sample;
    const int v = static_cast<int>(mesh.vertices.size()),
              f = static_cast<int>(mesh.triangles.size());
    EXPECT_EQ(v - count_edges(mesh) + f, 2) << "a sphere's Euler characteristic";
  }
}

TEST(SweepEllipses, EllipticSectionsScaleTheCircularVolume) {
  const std::vector<EllipseStation> round = {
      {0, 0, 0}, {0, 0.02, 0.02}, {0.1, 0.02, 0.02}, {0.1, 0, 0}};
  const std::vector<EllipseStation> flat = {
      {0, 0, 0}, {0, 0.03, 0.01}, {0.1, 0.03, 0.01}, {0.1, 0, 0}};
  const double v_round = signed_volume(
      sweep_ellipses(round, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 32));
  const double v_flat = signed_volume(
      sweep_ellipses(flat, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 32));
  EXPECT_NEAR(v_flat / v_round, 0.03 * 0.01 / (0.02 * 0.02), 1e-12);
}

TEST(SweepEllipses, LiftMovesTheSectionAlongItsSecondAxis) {
  const std::vector<EllipseStation> s = {
      {0, 0, 0, 0.5}, {0, 0.03, 0.01, 0.5}, {0.1, 0.03, 0.01, 0.5}, {0.1, 0, 0, 0.5}};
  // axis x, first axis y: the second axis is x cross y = z.
  const TriangleMesh mesh =
      sweep_ellipses(s, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 16);
  const Eigen::AlignedBox3d box = bounds(mesh);
  EXPECT_NEAR(box.min().z(), 0.49, 1e-12);
  EXPECT_NEAR(box.max().z(), 0.51, 1e-12);
  EXPECT_NEAR(box.max().y(), 0.03, 1e-12);
}

TEST(SweepRings, RejectsOpenEndsAndUnequalRingsByName) {
  const Ring square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const Ring triangle = {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}};
  try {
    sweep_rings({square, square, {Vector3d(0, 0, 1)}});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("first and the last ring must be poles"));
  }
  try {
    sweep_rings({{Vector3d(0.5, 0.5, -1)}, square, triangle, {Vector3d(0.5, 0.5, 2)}});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("ring 2 has 3 points, ring 1 has 4"));
  }
}

TEST(SweepRings, ClockwiseRingsAreReportedInsideOut) {
  const Ring clockwise = {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  Ring top = clockwise;
  for (Vector3d& p : top) p.z() = 1;
  try {
    sweep_rings({{Vector3d(0.5, 0.5, 0)}, clockwise, top, {Vector3d(0.5, 0.5, 1)}});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("inside out"));
  }
}

}  // namespace
}  // namespace primgrasp::trial
