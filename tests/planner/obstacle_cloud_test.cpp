// The observed-points obstacle: FCL's distance to the octree brackets the points' own
// distance (within the voxels' reach), the unexplained points are what the primitives leave,
// and the approach and the closing treat the points as they treat the table.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <random>
#include <vector>

#include "approach_to_contact.hpp"
#include "obstacle_cloud_impl.hpp"
#include "support/grasp_fixtures.hpp"

namespace primgrasp {
namespace {

using testing::barrett;
using ::testing::HasSubstr;

/// Distance from a point to a box link shape (link frame point).
double point_box_distance(const LinkShape& s, const Eigen::Vector3d& p_link) {
  const Eigen::Vector3d local = s.origin.inverse() * p_link;
  return (local.cwiseAbs() - 0.5 * s.box_size).cwiseMax(0.0).norm();
}

constexpr double kGjkTolerance = 1e-4;

TEST(ObstacleCloud, LinkDistanceIsALowerBoundWithinAVoxelOfFclsOctreeDistance) {
  const HandModel& hand = barrett();
  const HandCollisionModel collision(hand);
  const GraspObject far_away(testing::object_of(Sphere{{10, 10, 10}, 0.01}));
  const double resolution = 0.005;
  // The voxel centres' distance less their reach: at most the reach below the voxels' own.
  const double reach = 0.5 * std::sqrt(3.0) * resolution;
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> coord(-0.12, 0.12), unit(0.0, 1.0), angle(-1.0, 1.0);
  int near = 0;
  for (int sample = 0; sample < 60; ++sample) {
    std::vector<Eigen::Vector3d> points;
    const int count = 1 + sample * 5;
    for (int i = 0; i < count; ++i) points.emplace_back(coord(rng), coord(rng), 0.1 + coord(rng));
    const ObstacleCloud obstacle(points, resolution);
    ContactWorld world(far_away, collision, std::nullopt, &obstacle);
    Eigen::VectorXd dofs(static_cast<Eigen::Index>(hand.dofs().size()));
    for (std::size_t d = 0; d < hand.dofs().size(); ++d)
      dofs[static_cast<Eigen::Index>(d)] =
          hand.dofs()[d].lower + unit(rng) * (hand.dofs()[d].upper - hand.dofs()[d].lower);
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
    palm.linear() =
        Eigen::AngleAxisd(M_PI * angle(rng),
                          Eigen::Vector3d(angle(rng), angle(rng), angle(rng)).normalized())
            .toRotationMatrix();
    world.set_configuration(palm, hand.state_at(dofs));
    for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
      if (hand.links()[l].shapes.empty()) continue;
      const double reference = world.fcl_distance_to_obstacles(l);
      const double measured = world.distance_to_obstacles(l);
      // FCL's GJK answers from above, within its tolerance (contact_world_test): 0.1 mm.
      EXPECT_LE(measured, reference + kGjkTolerance) << "sample " << sample << " link " << l;
      EXPECT_GE(measured, reference - reach - kGjkTolerance)
          << "sample " << sample << " link " << l;
      // With a cutoff: exact below it, the cutoff at or beyond.
      const double cut = world.distance_to_obstacles(l, 0.01);
      EXPECT_EQ(cut, std::min(measured, 0.01)) << "sample " << sample << " link " << l;
      near += reference < 0.02 ? 1 : 0;
    }
  }
  EXPECT_GT(near, 50) << "the samples must bring links near the points";
}

TEST(ObstacleCloud, TheGridsCulledQueryIsTheMinimumOverEveryVoxelCentreExactly) {
  // The reference: the same centres in one cell, which the cell bound never skips.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-0.1, 0.1), unit(0.0, 1.0), angle(-1.0, 1.0);
  int below_cutoff = 0;
  for (int sample = 0; sample < 300; ++sample) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 20 + sample * 3; ++i)
      points.emplace_back(coord(rng), coord(rng), coord(rng));
    const ObstacleCloud obstacle(points, 0.005);
    const VoxelCentres& grid = obstacle.impl().voxels;
    VoxelCentres one_cell = grid;
    one_cell.cell = 1e3;
    one_cell.dims = Eigen::Vector3i::Ones();
    one_cell.start = {0, static_cast<int>(grid.centres.size())};
    LinkShape shape;
    shape.type = static_cast<LinkShape::Type>(sample % 4);
    shape.box_size = Eigen::Vector3d(0.01 + 0.05 * unit(rng), 0.01 + 0.05 * unit(rng), 0.02);
    shape.radius = 0.005 + 0.02 * unit(rng);
    shape.length = 0.01 + 0.06 * unit(rng);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() =
        Eigen::AngleAxisd(M_PI * angle(rng),
                          Eigen::Vector3d(angle(rng), angle(rng), angle(rng)).normalized())
            .toRotationMatrix();
    pose.translation() = 1.5 * Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    const double cutoff = sample % 3 == 0 ? 1e9 : 0.1 * unit(rng);
    const double reference = one_cell.distance(shape, pose, cutoff);
    EXPECT_EQ(grid.distance(shape, pose, cutoff), reference) << "sample " << sample;
    below_cutoff += reference < cutoff ? 1 : 0;
  }
  EXPECT_GT(below_cutoff, 100) << "the samples must find centres below the cutoff";
}

TEST(ObstacleCloud, FclsOctreeDistanceIsWithinAVoxelDiagonalOfThePointsOwnDistance) {
  const HandModel& hand = barrett();
  const HandCollisionModel collision(hand);
  const GraspObject far_away(testing::object_of(Sphere{{10, 10, 10}, 0.01}));
  const HandState open = hand.state_at(hand.pregrasp(Pregrasp::Cylindrical).dofs);
  const double resolution = 0.005;
  const double reach = 0.5 * std::sqrt(3.0) * resolution;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> coord(-0.15, 0.15);
  int checked = 0;
  for (int sample = 0; sample < 100; ++sample) {
    const Eigen::Vector3d p(coord(rng), coord(rng), coord(rng) + 0.1);
    const ObstacleCloud obstacle({p}, resolution);
    ContactWorld world(far_away, collision, std::nullopt, &obstacle);
    world.set_configuration(Eigen::Isometry3d::Identity(), open);
    for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
      const std::vector<LinkShape>& shapes = hand.links()[l].shapes;
      if (shapes.empty()) continue;
      bool boxes = true;
      double d = std::numeric_limits<double>::infinity();
      for (const LinkShape& s : shapes) {
        boxes = boxes && s.type == LinkShape::Type::Box;
        if (boxes) d = std::min(d, point_box_distance(s, world.link_pose(l).inverse() * p));
      }
      if (!boxes) continue;
      const double reference = world.fcl_distance_to_obstacles(l);
      EXPECT_LE(reference, d + kGjkTolerance) << "sample " << sample << " link " << l;
      // The point's voxel holds it: no part of the voxel is farther from it than its diagonal.
      EXPECT_GE(reference, std::max(0.0, d - 2.0 * reach) - kGjkTolerance)
          << "sample " << sample << " link " << l;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(ObstacleCloud, AWorldWithoutPointsHasNoObstacle) {
  const HandCollisionModel collision(barrett());
  const GraspObject ball(testing::ball());
  const ObstacleCloud none({}, 0.005);
  EXPECT_TRUE(none.empty());
  ContactWorld world(ball, collision, std::nullopt, &none);
  EXPECT_FALSE(world.has_obstacles());
  EXPECT_EQ(world.distance_to_obstacles(0), std::numeric_limits<double>::infinity());
}

TEST(ObstacleCloud, BadResolutionOrPointIsAnInputErrorNamingIt) {
  try {
    ObstacleCloud({Eigen::Vector3d::Zero()}, 0.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("resolution must be > 0, got 0"));
  }
  try {
    ObstacleCloud({Eigen::Vector3d::Zero(), Eigen::Vector3d(NAN, 0, 0)}, 0.005);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("point 1 is not finite"));
  }
  ObstacleRequest request;
  request.noise_margin = -1.0;
  try {
    validate(request);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ObstacleRequest.noise_margin: must be >= 0, got -1"));
  }
}

TEST(UnexplainedPoints, OwnPointsNearTheBodyAreExplainedAndEveryOtherPointIsAnObstacle) {
  const Object can = testing::upright_cylinder();  // r 35 mm
  ObstacleRequest request;                         // noise margin 1 cm
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 2 * M_PI), height(0.01, 0.14), off(-0.03, 0.03);
  ObservedPoints observed;
  std::vector<bool> expected_obstacle;
  for (int i = 0; i < 500; ++i) {
    const double a = angle(rng), r = 0.035 + off(rng);
    observed.points.emplace_back(r * std::cos(a), r * std::sin(a), height(rng));
    const int owner = i % 3 == 0 ? 1 : (i % 3 == 1 ? 0 : -1);
    observed.owner.push_back(owner);
    expected_obstacle.push_back(owner != 0 || r - 0.035 > request.noise_margin);
  }
  const std::vector<Eigen::Vector3d> out = unexplained_points(observed, 0, can, request);
  std::size_t k = 0;
  for (std::size_t i = 0; i < observed.points.size(); ++i) {
    if (!expected_obstacle[i]) continue;
    ASSERT_LT(k, out.size());
    EXPECT_EQ(out[k++], observed.points[i]) << "point " << i;
  }
  EXPECT_EQ(k, out.size());
}

TEST(UnexplainedPoints, OwnersOfAnotherSizeAreAnInputError) {
  ObservedPoints observed;
  observed.points.assign(3, Eigen::Vector3d::Zero());
  observed.owner.assign(2, 0);
  try {
    unexplained_points(observed, 0, testing::ball(), ObstacleRequest{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("ObservedPoints.owner: must have one entry per point (3), got 2"));
  }
}

/// A wall of points (x = `x`, |y| and z within `half`) on a 2 mm grid.
std::vector<Eigen::Vector3d> wall(double x, double half, double z0) {
  std::vector<Eigen::Vector3d> points;
  for (double y = -half; y <= half; y += 0.002)
    for (double z = z0 - half; z <= z0 + half; z += 0.002) points.emplace_back(x, y, z);
  return points;
}

TEST(ObstacleApproach, PointsBetweenPalmAndObjectRefuseTheCandidateLikeTheTable) {
  const GraspObject can(testing::upright_cylinder());
  const HandCollisionModel collision(barrett());
  GraspRequest request = testing::cylinder_side_request();  // palm at x = -0.115 along +x
  request.obstacles = std::make_shared<const ObstacleCloud>(wall(-0.07, 0.06, 0.075), 0.005);
  const GraspOutcome outcome = execute_grasp(can, collision, request);
  EXPECT_THAT(outcome.rejected, HasSubstr("hand meets the observed points: link '"));
  EXPECT_FALSE(outcome.made_contact);
}

TEST(ObstacleApproach, StartingInsideThePointsIsAStartPoseCollision) {
  const GraspObject can(testing::upright_cylinder());
  const HandCollisionModel collision(barrett());
  GraspRequest request = testing::cylinder_side_request();
  const Eigen::Vector3d palm = request.start_pose.translation();
  request.obstacles =
      std::make_shared<const ObstacleCloud>(std::vector<Eigen::Vector3d>{palm}, 0.005);
  const GraspOutcome outcome = execute_grasp(can, collision, request);
  EXPECT_THAT(outcome.rejected, HasSubstr("start pose in collision: link '"));
  EXPECT_THAT(outcome.rejected, HasSubstr("' meets the observed points"));
}

TEST(ObstacleClosing, AFingerMeetingPointsStopsOutsideThemAndTheyGiveNoContact) {
  // The side grasp of the can with points beside it where the wrapping fingers pass: each
  // closing must stop with every link clear of the voxels, and report only can contacts.
  const Object can_object = testing::upright_cylinder();
  const GraspObject can(can_object);
  const HandCollisionModel collision(barrett());
  const HandModel& hand = barrett();
  const GraspRequest base = testing::cylinder_side_request();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> side(0.045, 0.07), along(-0.06, 0.06);
  int stopped = 0;
  for (int sample = 0; sample < 20; ++sample) {
    // A post of points at distance `side` from the axis, somewhere on the fingers' sweep.
    std::vector<Eigen::Vector3d> post;
    const double y = (sample % 2 == 0 ? 1 : -1) * side(rng), x = along(rng) * 0.5;
    for (double z = 0.0; z < 0.15; z += 0.002) post.emplace_back(x, y, z);
    GraspRequest request = base;
    request.obstacles = std::make_shared<const ObstacleCloud>(post, 0.005);
    const GraspOutcome outcome = execute_grasp(can, collision, request);
    if (!outcome.rejected.empty()) continue;
    ASSERT_TRUE(outcome.made_contact) << "sample " << sample;
    EXPECT_GE(outcome.clearance, 0.5 * request.contact_band - 1e-12) << "sample " << sample;
    stopped += outcome.touched_obstacle ? 1 : 0;
    for (const Contact& c : outcome.contacts)
      EXPECT_NEAR(signed_distance(can_object, c.position), 0.0, 1e-6)
          << "sample " << sample << ": a contact off the can";
    // Independently of the octree: no post point lies inside a link's box.
    ContactWorld world(can, collision, std::nullopt, request.obstacles.get());
    world.set_configuration(outcome.palm_pose, outcome.final_state);
    for (int l = 0; l < static_cast<int>(hand.links().size()); ++l)
      for (const LinkShape& s : hand.links()[l].shapes) {
        if (s.type != LinkShape::Type::Box) continue;
        for (const Eigen::Vector3d& p : post)
          EXPECT_GT(point_box_distance(s, world.link_pose(l).inverse() * p), 0.0)
              << "sample " << sample << " link " << hand.links()[l].name;
      }
  }
  EXPECT_GT(stopped, 0) << "some post stops a finger";
}

}  // namespace
}  // namespace primgrasp
