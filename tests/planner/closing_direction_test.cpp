// Closing a DOF whose closed end is its lower limit (HandDof::closing_sign -1): the parallel-jaw
// gripper's opening shrinks from 85 mm until a jaw touches, both on the exact box primitive and
// on the same box as a mesh, and execute_grasp closes it the same way.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "support/grasp_fixtures.hpp"
#include "support/gripper.hpp"

namespace primgrasp {
namespace {

using testing::gripper;

/// A box between the open jaws (they span z 0..50 mm of the palm frame, the jaws' inner faces
/// at y = +-opening / 2): `width` along y, centred at y = `offset`.
Object box_between_the_jaws(double width, double offset) {
  return testing::object_of(Box{{0.0, offset, 0.03}, {0.03, width, 0.03}}, "box");
}

/// How many links the contacts are on.
std::size_t touching_links(const std::vector<Contact>& contacts) {
  std::set<std::string> links;
  for (const Contact& c : contacts) links.insert(c.link);
  return links.size();
}

CloseResult close_on(const Object& object, const Eigen::Isometry3d& palm) {
  const HandCollisionModel hand(gripper());
  const GraspObject body(object);
  ContactWorld world(body, hand);
  const HandState open = gripper().state_at(gripper().pregrasp(Pregrasp::Pinch).dofs);
  world.set_configuration(palm, open);
  return close_fingers(world, open, {});
}

TEST(ClosingDirection, TheGripperClosesDownToTheBoxBetweenItsJaws) {
  const CloseRequest request;
  ASSERT_EQ(gripper().dofs()[0].closing_sign, -1);
  // A centred box: both jaws reach it together, the opening stops within the band of its width
  // on each side, and each jaw's flat pad touches the face in a patch: its extreme points
  // (pad_contacts), each with the normal out of the face it touches.
  for (const double width : {0.02, 0.04, 0.06}) {
    const CloseResult closed =
        close_on(box_between_the_jaws(width, 0.0), Eigen::Isometry3d::Identity());
    const double opening = closed.state.dofs()[0];
    EXPECT_GT(opening, width) << width;
    EXPECT_LT(opening, width + 2.0 * request.contact_band) << width;
    EXPECT_EQ(touching_links(closed.contacts), 2u) << width;
    EXPECT_GE(closed.contacts.size(), 4u) << width;  // at least two points a pad
    for (const Contact& c : closed.contacts) {
      EXPECT_NEAR(std::abs(c.position.y()), 0.5 * width, 1e-6);
      EXPECT_NEAR(c.normal.y(), c.position.y() > 0 ? 1.0 : -1.0, 1e-6);
    }
  }
  // Off centre by 10 mm: the nearer jaw touches first and stops the DOF (the jaws are coupled,
  // neither breaks away), 2 x 10 mm before the other would.
  const CloseResult off = close_on(box_between_the_jaws(0.04, 0.01), Eigen::Isometry3d::Identity());
  EXPECT_NEAR(off.state.dofs()[0], 0.06, 2.0 * request.contact_band);
  ASSERT_FALSE(off.contacts.empty());
  EXPECT_EQ(touching_links(off.contacts), 1u);
  for (const Contact& c : off.contacts) EXPECT_NEAR(c.position.y(), 0.03, 1e-6);
}

TEST(ClosingDirection, SameStopOnTheBoxAsAMeshAndUnderARigidMotion) {
  // The same box as a triangle mesh (the descent of its OBB tree instead of the closed forms),
  // and the whole scene moved rigidly: the opening stops at the same width, both jaws touching
  // (a pad on a mesh body keeps one point contact: pad_contacts.hpp).
  const CloseRequest request;
  const Object exact = box_between_the_jaws(0.04, 0.0);
  Object meshed = exact;
  MeshBody body;
  body.mesh = collision_mesh(exact);
  meshed.mesh = body;
  const Eigen::Isometry3d motion = Eigen::Translation3d(0.3, -0.2, 0.1) *
                                   Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  Object moved = meshed;
  moved.mesh->mesh = transformed(meshed.mesh->mesh, motion);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  const std::vector<std::pair<Object, Eigen::Isometry3d>> cases = {
      {exact, identity}, {meshed, identity}, {moved, motion}};
  for (const auto& [object, palm] : cases) {
    const CloseResult closed = close_on(object, palm);
    EXPECT_GT(closed.state.dofs()[0], 0.04);
    EXPECT_LT(closed.state.dofs()[0], 0.04 + 2.0 * request.contact_band);
    EXPECT_EQ(touching_links(closed.contacts), 2u);
  }
}

TEST(ClosingDirection, ExecuteGraspClosesTheGripperAfterItsApproach) {
  // From 80 mm above, approaching down the box's z: the palm stops on the box's top face, and
  // the jaws close on the box's sides (y = +-20 mm). Palm and jaws together hold the box in
  // force closure at the first closing.
  const CloseRequest close;
  const Object box = testing::object_of(Box{{0.0, 0.0, 0.0}, {0.03, 0.04, 0.03}}, "box");
  GraspRequest request;
  request.pregrasp = Pregrasp::Pinch;
  request.start_pose = testing::palm_pose(Eigen::Vector3d(0, 0, 0.095), -Eigen::Vector3d::UnitZ(),
                                          Eigen::Vector3d::UnitX());
  const GraspOutcome outcome = execute_grasp(box, gripper(), request);
  ASSERT_TRUE(outcome.rejected.empty()) << outcome.rejected;
  ASSERT_TRUE(outcome.made_contact);
  EXPECT_GT(outcome.dofs[0], 0.04);
  EXPECT_LT(outcome.dofs[0], 0.04 + 2.0 * close.contact_band);
  std::set<std::string> jaws_on_sides;
  for (const Contact& c : outcome.contacts)
    if (std::abs(std::abs(c.position.y()) - 0.02) < 1e-6 && std::abs(c.normal.y()) > 0.999)
      jaws_on_sides.insert(c.link);
  EXPECT_EQ(jaws_on_sides.size(), 2u);
  EXPECT_TRUE(outcome.quality.force_closure);
  EXPECT_EQ(outcome.closings, 1);
}

}  // namespace
}  // namespace primgrasp
