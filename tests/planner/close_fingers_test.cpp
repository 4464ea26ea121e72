// close_fingers' step certificates on convex objects, a union of primitives and GraspIt!'s
// mug (a mesh; the last two by the lever bound and the leaps): replaying every step of many
// closings at a fine resolution, no link it moves ever comes closer than half the contact band to
// the object (the directional, link-plane and chain-plane bounds and the leaps certify the whole
// step, including a fingertip turned by both joints before its inner link latches).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <random>
#include <string>

#include "approach_to_contact.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

using testing::barrett;

/// The state after `steps` closing steps of every DOF, in a fresh world posed at `palm`
/// (close_fingers is deterministic, so this is the closing's own path; a fresh world each time,
/// since on a mesh a world's cache of nearest triangles may move the lower bounds of tolerant
/// queries, and with them the steps).
HandState after_steps(const GraspObject& model, const HandCollisionModel& hand,
                      const Eigen::Isometry3d& palm, const HandState& start,
                      const CloseRequest& request, const ClosingChains& chains, int steps) {
  ContactWorld world(model, hand);
  world.set_configuration(palm, start);
  CloseRequest r = request;
  r.max_steps_per_dof = steps;
  return close_fingers(world, start, r, chains).state;
}

/// Replays every step of the closings from `poses` random approaches to `object` at 16 samples
/// per step: no moved link comes closer than half the band. Counts the intervals replayed and
/// the samples within the band.
void replay_closings(const Object& object, int poses, std::mt19937_64& rng, int& intervals,
                     int& near) {
  const HandCollisionModel hand(barrett());
  const ClosingChains chains(hand);
  const CloseRequest request;
  const double half_band = 0.5 * request.contact_band;
  std::normal_distribution<double> g(0.0, 1.0);
  const GraspObject model(object);
  const Eigen::Vector3d centre = model.bounds().center();
  for (int pose = 0; pose < poses; ++pose) {
    const Eigen::Vector3d towards = -Eigen::Vector3d(g(rng), g(rng), 0.3 * g(rng)).normalized();
    const Eigen::Isometry3d start_pose = testing::palm_pose(
        centre - 0.2 * towards, towards, Eigen::Vector3d(g(rng), g(rng), g(rng)));
    const HandState open = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
    ContactWorld world(model, hand);
    const ApproachResult approach = approach_to_contact(world, open, start_pose, {});
    if (!approach.made_contact) continue;
    HandState before = open;
    for (int k = 1; k <= 40; ++k) {
      const HandState after =
          after_steps(model, hand, approach.palm_pose, open, request, chains, k);
      bool moved = false;
      for (int f = 0; f < static_cast<int>(barrett().dofs().size()); ++f) {
        const double from = before.dofs()[f], to = after.dofs()[f];
        if (to == from) continue;
        moved = true;
        ++intervals;
        // The step from `before`, with its latches, to the DOF value `after` reached.
        ContactWorld replay(model, hand);
        for (int sample = 0; sample <= 16; ++sample) {
          HandState s = before;
          s.set_dof(barrett(), f, from + (to - from) * sample / 16.0);
          replay.set_configuration(approach.palm_pose, s);
          for (const ClosingChains::MovedLink& m : chains.moved_links(f)) {
            const double d = replay.distance_to_object(m.link).distance;
            near += d < request.contact_band;
            EXPECT_GE(d, half_band * (1.0 - 1e-9))
                << object.name << " pose " << pose << " step " << k << " dof " << f << " link "
                << m.link << " sample " << sample;
          }
        }
      }
      if (!moved && after.dofs() == before.dofs() && k > 2) {
        // Nothing moved: latched or stopped; the closing may still latch and move on.
        bool same_latches = true;
        for (size_t j = 0; j < barrett().joints().size(); ++j)
          same_latches = same_latches &&
                         after.latched(static_cast<int>(j)) == before.latched(static_cast<int>(j));
        if (same_latches) break;
      }
      before = after;
    }
  }
}

TEST(CloseFingers, NoStepComesCloserThanHalfTheBand) {
  std::mt19937_64 rng(51);
  int intervals = 0, near = 0;
  for (const Object& object :
       {testing::upright_cylinder(), testing::standing_box(), testing::ball()})
    replay_closings(object, 10, rng, intervals, near);
  std::printf("%d intervals, %d samples in the band\n", intervals, near);
  EXPECT_GT(intervals, 100);
  EXPECT_GT(near, 10);  // the fingers do reach the band
}

/// A bottle: a cylinder and a cone frustum on it (a union of exact primitives, which the
/// directional and link-plane bounds do not hold: its steps are the lever bound's and leaps).
Object bottle() {
  Object bottle;
  bottle.name = "bottle";
  Cylinder body;
  body.center = {0, 0, 0.06};
  body.radius = 0.035;
  body.height = 0.12;
  Cone neck;  // apex above, pointing down: from r 13 mm at z 0.17 to r 35 mm at z 0.12
  neck.apex = {0, 0, 0.2};
  neck.axis = -Eigen::Vector3d::UnitZ();
  neck.half_angle = std::atan(0.4375);
  neck.offset = 0.03;
  neck.height = 0.05;
  bottle.primitives = {body, neck};
  return bottle;
}

TEST(CloseFingers, NoStepComesCloserThanHalfTheBandOnAUnionOfPrimitives) {
  std::mt19937_64 rng(52);
  int intervals = 0, near = 0;
  replay_closings(bottle(), 12, rng, intervals, near);
  std::printf("%d intervals, %d samples in the band\n", intervals, near);
  EXPECT_GT(intervals, 40);
  EXPECT_GT(near, 5);
}

TEST(CloseFingers, NoStepComesCloserThanHalfTheBandOnGraspItsMug) {
  PRIMGRASP_REQUIRE_DATA(data);
  std::mt19937_64 rng(53);
  int intervals = 0, near = 0;
  replay_closings(testing::graspit_mug(data), 12, rng, intervals, near);
  std::printf("%d intervals, %d samples in the band\n", intervals, near);
  EXPECT_GT(intervals, 40);
  EXPECT_GT(near, 5);
}

// CloseRequest::stop_at_table is exact for a caller that fails a closing on the table: over
// seeded random top approaches to a ball (r 40 mm) with the table at a random height below it
// (the fingers wrap below its equator and meet a table near it), the closing that stops
// touches the table exactly when the whole closing does, and when neither does it is the
// whole closing (DOFs and contacts).
TEST(CloseFingers, StoppingAtTheTableTouchesItExactlyWhenTheWholeClosingDoesElseClosesTheSame) {
  const HandCollisionModel hand(barrett());
  const ClosingChains chains(hand);
  const GraspObject model(testing::ball());  // r 40 mm, its bottom at z = 0
  CloseRequest whole;
  CloseRequest stopping = whole;
  stopping.stop_at_table = true;
  std::mt19937_64 rng(54);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> depth(0.0, 0.08);
  const HandState open = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  int on_table = 0, off_table = 0;
  for (int pose = 0; pose < 60; ++pose) {
    const Eigen::Vector3d towards = Eigen::Vector3d(0.3 * g(rng), 0.3 * g(rng), -1).normalized();
    const Eigen::Vector3d centre(0.01 * g(rng), 0.01 * g(rng), 0.04);
    ContactWorld free(model, hand);  // the approach meets the ball, not the table
    const ApproachResult approach =
        approach_to_contact(free, open,
                            testing::palm_pose(centre - 0.25 * towards, towards,
                                               Eigen::Vector3d(g(rng), g(rng), g(rng))),
                            {});
    if (!approach.rejected.empty() || !approach.made_contact) continue;
    Table table;
    table.offset = depth(rng);  // the plane z = -offset
    ContactWorld world(model, hand, table);
    world.set_configuration(approach.palm_pose, open);
    const CloseResult all = close_fingers(world, open, whole, chains);
    world.set_configuration(approach.palm_pose, open);
    const CloseResult stopped = close_fingers(world, open, stopping, chains);
    ASSERT_EQ(stopped.touched_table, all.touched_table) << "pose " << pose;
    if (all.touched_table) {
      ++on_table;
      EXPECT_LE(stopped.steps, all.steps) << "pose " << pose;
      continue;
    }
    ++off_table;
    EXPECT_EQ(stopped.state.dofs(), all.state.dofs()) << "pose " << pose;
    ASSERT_EQ(stopped.contacts.size(), all.contacts.size()) << "pose " << pose;
    for (std::size_t c = 0; c < all.contacts.size(); ++c)
      EXPECT_EQ(stopped.contacts[c].position, all.contacts[c].position) << "pose " << pose;
  }
  std::printf("%d closings on the table, %d off it\n", on_table, off_table);
  EXPECT_GT(on_table, 5);  // both cases are exercised
  EXPECT_GT(off_table, 5);
}

}  // namespace
}  // namespace primgrasp
