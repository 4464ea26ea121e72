// observed_points_of_views: the views' points registered into the world frame by their camera
// poses, the table's points dropped, each point owned by the object whose body explains it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/io/view_points.hpp>
#include <primgrasp/objects/error.hpp>
#include <random>
#include <vector>

namespace primgrasp {
namespace {

/// A scene in the table frame: a sphere (r 0.05 at z 0.1) and a cylinder beside it.
Scene two_objects() {
  Scene scene;
  scene.table = Table{};
  Object ball;
  ball.name = "ball";
  ball.primitives.push_back(Sphere{Eigen::Vector3d(0, 0, 0.1), 0.05});
  Object can;
  can.name = "can";
  Cylinder c;
  c.center = Eigen::Vector3d(0.2, 0, 0.06);
  c.axis = Eigen::Vector3d::UnitZ();
  c.radius = 0.03;
  c.height = 0.12;
  can.primitives.push_back(c);
  scene.objects = {ball, can};
  return scene;
}

/// A random rigid camera pose.
Eigen::Isometry3d random_pose(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng));
  return T;
}

/// A view that sees `world_points` from the camera at `T_world_camera` (camera-frame points).
perception::View view_of(const std::vector<Eigen::Vector3d>& world_points,
                         const Eigen::Isometry3d& T_world_camera) {
  perception::View view;
  view.T_world_camera = T_world_camera;
  for (const Eigen::Vector3d& p : world_points) {
    const Eigen::Vector3f c = (T_world_camera.inverse() * p).cast<float>();
    view.cloud.points.emplace_back(c.x(), c.y(), c.z());
  }
  view.cloud.width = static_cast<std::uint32_t>(view.cloud.points.size());
  view.cloud.height = 1;
  return view;
}

TEST(ViewPoints, PointsAreRegisteredIntoTheWorldAndOwnedByTheObjectThatExplainsThem) {
  // 200 seeded cases: a point on the ball, one on the can, one of no object, one on the table,
  // each seen by its own random camera.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Scene scene = two_objects();
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d dir =
        Eigen::Vector3d(u(rng), u(rng), std::abs(u(rng)) + 0.2).normalized();
    const Eigen::Vector3d on_ball = Eigen::Vector3d(0, 0, 0.1) + (0.05 + 0.004 * u(rng)) * dir;
    const double a = M_PI * u(rng);
    const Eigen::Vector3d on_can(0.2 + 0.03 * std::cos(a), 0.03 * std::sin(a),
                                 0.06 + 0.05 * u(rng));
    const Eigen::Vector3d loose(-0.3, 0.3 * u(rng), 0.1 + 0.05 * u(rng));
    const Eigen::Vector3d on_table(0.5 * u(rng), 0.5 * u(rng), 0.003 * u(rng));
    std::vector<perception::View> views;
    for (const Eigen::Vector3d& p : {on_ball, on_can, loose, on_table})
      views.push_back(view_of({p}, random_pose(rng)));
    const auto observed = observed_points_of_views(views, scene);
    ASSERT_EQ(observed->points.size(), 3u) << "trial " << trial << ": the table's point is dropped";
    ASSERT_EQ(observed->owner.size(), 3u);
    // The voxel grid moves a lone point by float roundoff only.
    const std::vector<std::pair<Eigen::Vector3d, int>> expected = {
        {on_ball, 0}, {on_can, 1}, {loose, -1}};
    for (const auto& [p, owner] : expected) {
      bool found = false;
      for (std::size_t i = 0; i < observed->points.size(); ++i)
        if ((observed->points[i] - p).norm() < 1e-5) {
          found = true;
          EXPECT_EQ(observed->owner[i], owner) << "trial " << trial << " point " << p.transpose();
        }
      EXPECT_TRUE(found) << "trial " << trial << ": " << p.transpose() << " not registered";
    }
  }
}

TEST(ViewPoints, OverlappingViewsOfOneSurfaceAddNoMorePointsThanOneView) {
  // A 10 x 10 cm wall on a 1 mm grid, in the middle of a layer of 2.5 mm cells (x = -0.30125).
  std::vector<Eigen::Vector3d> patch;
  for (int i = 0; i <= 100; ++i)
    for (int k = 0; k <= 100; ++k)
      patch.emplace_back(-0.30125, -0.05 + 0.001 * i, 0.05 + 0.001 * k);
  std::mt19937_64 rng(3);
  const Scene scene = two_objects();
  const auto once = observed_points_of_views({view_of(patch, random_pose(rng))}, scene);
  std::vector<perception::View> views;
  for (int v = 0; v < 4; ++v) views.push_back(view_of(patch, random_pose(rng)));
  const auto four = observed_points_of_views(views, scene);
  // 41 x 41 cells of 2.5 mm hold the 101 x 101 points; a point on a cell boundary (every 5 mm
  // of the grid) falls into either neighbour after the registration's roundoff, so the 101 mm
  // may span 42 cells a side.
  EXPECT_LE(once->points.size(), 42u * 42u) << "thinned to 2.5 mm cells";
  // Registration roundoff moves a point on a cell boundary across it: at most a row of new
  // cells along each of the patch's four edges, never a second copy of the surface.
  EXPECT_LE(four->points.size(), once->points.size() + 4u * 42u);
}

TEST(ViewPoints, ABadObstacleRequestIsRefusedNamingTheField) {
  ObstacleRequest request;
  request.resolution = 0.0;
  try {
    observed_points_of_views({}, two_objects(), request);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "ObstacleRequest.resolution: must be > 0, got 0.000000");
  }
}

}  // namespace
}  // namespace primgrasp
