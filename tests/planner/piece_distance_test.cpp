// ContactWorld's exact-primitive pieces loop with its closed forms (primitive_distance.hpp):
// the tolerated query brackets the exact one within the tolerance and is exact below its
// threshold, the exact query's nearest points lie on the link and the object and are the
// distance apart, and neither depends on where the object and the hand are placed together.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/planner/contact_world.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <random>
#include <string>

#include "support/grasp_fixtures.hpp"

namespace primgrasp {
namespace {

using testing::barrett;

Eigen::Isometry3d random_pose_near(std::mt19937_64& rng, const Eigen::AlignedBox3d& box,
                                   double margin) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  for (int k = 0; k < 3; ++k) {
    std::uniform_real_distribution<double> u(box.min()[k] - margin, box.max()[k] + margin);
    T.translation()[k] = u(rng);
  }
  return T;
}

/// The object moved rigidly by M.
Object moved(const Object& object, const Eigen::Isometry3d& M) {
  Object o = object;
  const Eigen::Quaterniond q(M.linear());
  for (Primitive& p : o.primitives) {
    if (auto* s = std::get_if<Sphere>(&p)) s->center = M * s->center;
    if (auto* c = std::get_if<Cylinder>(&p))
      c->center = M * c->center, c->axis = M.linear() * c->axis;
    if (auto* b = std::get_if<Box>(&p))
      b->center = M * b->center, b->orientation = q * b->orientation;
  }
  return o;
}

std::vector<Object> piece_objects() {
  Object bottle = testing::upright_cylinder();
  bottle.primitives.push_back(Sphere{{0, 0, 0.17}, 0.03});
  Object boxes = testing::standing_box();
  boxes.primitives.push_back(
      Box{{0.0, 0.0, 0.12},
          {0.03, 0.03, 0.04},
          Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()))});
  return {bottle, boxes, testing::ball()};
}

TEST(PieceDistance, ToleratedQueriesBracketTheExactOne) {
  const HandCollisionModel hand(barrett());
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  const DistanceTolerance tolerance{0.2, 2e-4};
  std::mt19937_64 rng(41);
  int compared = 0, loose = 0, exact_below = 0;
  for (const Object& object : piece_objects()) {
    const GraspObject model(object);
    ASSERT_TRUE(model.exact_primitives());
    for (int i = 0; i < 150; ++i) {
      ContactWorld world(model, hand);
      world.set_configuration(random_pose_near(rng, model.bounds(), 0.03), state);
      for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
        if (!hand.has_geometry(l)) continue;
        const std::string where = std::to_string(object.primitives.size()) + " pieces, pose " +
                                  std::to_string(i) + " link " + std::to_string(l);
        const LinkObjectDistance exact = world.distance_to_object(l);
        const LinkObjectDistance d = world.distance_to_object(l, tolerance);
        ++compared;
        EXPECT_NEAR(exact.lower, exact.distance, 1e-12) << where;
        EXPECT_LE(d.lower, exact.distance + 1e-12) << where;
        // The nearest points found are on the bodies, so the tolerated answer is no less than
        // the true distance; the exact query's is (but for GJK's tolerance, up to 1% high, on
        // the pairs without a closed form).
        EXPECT_GE(d.distance, exact.distance - 2e-2 * exact.distance - 1e-12) << where;
        if (d.distance > 0.0) {
          EXPECT_NEAR((d.p_link - d.p_object).norm(), d.distance, 1e-9) << where;
        }
        EXPECT_GE(d.lower,
                  d.distance -
                      tolerance.relative * std::max(0.0, d.distance - tolerance.exact_below) -
                      1e-12)
            << where;
        loose += d.distance > exact.distance + 1e-9;
        if (exact.distance < tolerance.exact_below) {
          ++exact_below;
          EXPECT_NEAR(d.distance, exact.distance, 1e-12) << where;
        }
        if (exact.distance > 0.0) {
          EXPECT_NEAR((exact.p_link - exact.p_object).norm(), exact.distance, 1e-9) << where;
          EXPECT_GE(exact.primitive, 0) << where;
        }
      }
    }
  }
  EXPECT_GT(compared, 3000);
  EXPECT_GT(loose, 0);  // the tolerance spares some exact answers
  EXPECT_GT(exact_below, 50);
}

TEST(PieceDistance, MovingObjectAndHandTogetherKeepsTheDistances) {
  const HandCollisionModel hand(barrett());
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Spherical).dofs);
  std::mt19937_64 rng(42);
  for (const Object& object : piece_objects()) {
    const GraspObject model(object);
    for (int i = 0; i < 40; ++i) {
      const Eigen::Isometry3d T_palm = random_pose_near(rng, model.bounds(), 0.03);
      const Eigen::Isometry3d M = random_pose_near(rng, model.bounds(), 0.5);
      const GraspObject moved_model(moved(object, M));
      ContactWorld a(model, hand), b(moved_model, hand);
      a.set_configuration(T_palm, state);
      b.set_configuration(M * T_palm, state);
      for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
        if (!hand.has_geometry(l)) continue;
        const LinkObjectDistance da = a.distance_to_object(l), db = b.distance_to_object(l);
        // GJK (pairs without a closed form) stops within its tolerance.
        EXPECT_NEAR(da.distance, db.distance, 1e-9 + 2e-3 * da.distance)
            << "pose " << i << " link " << l;
      }
    }
  }
}

}  // namespace
}  // namespace primgrasp
