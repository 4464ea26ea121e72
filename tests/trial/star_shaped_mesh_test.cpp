#include "star_shaped_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace primgrasp::trial {
namespace {

using Eigen::Vector3d;

TEST(Icosphere, CountsAreTenTimesFourToTheLevelPlusTwo) {
  for (int level = 0; level <= 4; ++level) {
    const TriangleMesh m = icosphere(level);
    const int k = 1 << (2 * level);
    EXPECT_EQ(static_cast<int>(m.vertices.size()), 10 * k + 2);
    EXPECT_EQ(static_cast<int>(m.triangles.size()), 20 * k);
    EXPECT_TRUE(is_closed(m));
    EXPECT_GT(signed_volume(m), 0.0) << "outward";
    for (const Vector3d& v : m.vertices) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  }
}

TEST(StarShapedMesh, VerticesLieOnRandomEllipsoidsAndTheVolumeConverges) {
  // An ellipsoid about its centre: exact radius r(d) = 1 / |S^-1 d|.
  std::mt19937_64 rng(3);
  // Axis ratios up to 4: the more eccentric, the more a uniform sampling of directions cuts.
  std::uniform_real_distribution<double> semi(0.05, 0.2), offset(-1, 1);
  for (int sample = 0; sample < 20; ++sample) {
    const Vector3d s(semi(rng), semi(rng), semi(rng));
    const Vector3d c(offset(rng), offset(rng), offset(rng));
    const RadialFunction r = [&](const Vector3d& d) { return 1.0 / d.cwiseQuotient(s).norm(); };
    const TriangleMesh m = star_shaped_mesh(r, c, 4);
    ASSERT_TRUE(is_closed(m));
    for (const Vector3d& v : m.vertices) EXPECT_NEAR((v - c).cwiseQuotient(s).norm(), 1.0, 1e-12);
    const double exact = 4.0 / 3.0 * M_PI * s.prod();
    // Inscribed: below the ellipsoid's volume; 4 deg between vertices loses under 1.5 %.
    EXPECT_LT(signed_volume(m), exact);
    EXPECT_GT(signed_volume(m), 0.985 * exact);
  }
}

TEST(RayExitByBisection, FindsTheSphereExit) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int sample = 0; sample < 100; ++sample) {
    const Vector3d d = Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Vector3d o = 0.05 * Vector3d(u(rng), u(rng), u(rng));
    const auto inside = [](const Vector3d& p) { return p.norm() <= 0.1; };
    const double t = ray_exit_by_bisection(inside, o, d, 1.0);
    const double b = o.dot(d), exact = -b + std::sqrt(b * b - o.squaredNorm() + 0.01);
    EXPECT_NEAR(t, exact, 2e-9);
  }
}

}  // namespace
}  // namespace primgrasp::trial
