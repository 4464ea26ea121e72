// Flat-pad contacts (planner/src/pad_contacts): which links are pads, the patch a pad makes
// along a cylinder's side and on a box face, and the measurement behind representing it by
// its extreme points rather than a soft-finger contact.
#include "pad_contacts.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <primgrasp/planner/execute_grasp.hpp>
#include <primgrasp/planner/wrench_space.hpp>

#include "support/grasp_fixtures.hpp"
#include "support/gripper.hpp"

namespace primgrasp {
namespace {

/// The can of examples/scenes/can.json.
Object can() { return testing::object_of(Cylinder{{0, 0, 0.0505}, {0, 0, 1}, 0.033, 0.101}); }

/// The gripper's side grasp of the can: approach along +x at mid-height, the palm's x along
/// the can's axis so the pads close across it (along y).
GraspOutcome gripper_side_grasp(const Object& object, double height) {
  GraspRequest request;
  request.pregrasp = Pregrasp::Pinch;
  request.mu = 0.5;
  request.table = Table{{0, 0, 1}, 0.0};
  request.start_pose = testing::palm_pose({-0.033 - 0.08, 0, height}, {1, 0, 0}, {0, 0, 1});
  return execute_grasp(object, testing::gripper(), request);
}

/// The contacts of each link, by name.
std::map<std::string, std::vector<Contact>> by_link(const std::vector<Contact>& contacts) {
  std::map<std::string, std::vector<Contact>> links;
  for (const Contact& c : contacts) links[c.link].push_back(c);
  return links;
}

TEST(PadContacts, OnlyFingersOnPrismaticClosingJointsArePads) {
  const HandModel& gripper = testing::gripper();
  for (std::size_t l = 0; l < gripper.links().size(); ++l)
    EXPECT_EQ(is_pad_link(gripper, static_cast<int>(l)),
              gripper.links()[l].name != "gripper_palm_link")
        << gripper.links()[l].name;
  const HandModel& barrett = testing::barrett();  // revolute fingers: point contacts
  for (std::size_t l = 0; l < barrett.links().size(); ++l)
    EXPECT_FALSE(is_pad_link(barrett, static_cast<int>(l))) << barrett.links()[l].name;
}

TEST(PadContacts, PadAlongTheCanSideTouchesAlongTheAxisOverThePadWidth) {
  const Object object = can();
  const GraspOutcome outcome = gripper_side_grasp(object, 0.06);
  ASSERT_TRUE(outcome.made_contact) << outcome.rejected;
  const auto links = by_link(outcome.contacts);
  for (const char* pad : {"gripper_left_finger_link", "gripper_right_finger_link"}) {
    ASSERT_TRUE(links.count(pad)) << pad;
    double low = 1.0, high = -1.0;
    for (const Contact& c : links.at(pad)) {
      EXPECT_NEAR(signed_distance(object, c.position), 0.0, 1e-9);  // on the can
      EXPECT_NEAR(c.normal.z(), 0.0, 1e-9);                         // its side
      EXPECT_DOUBLE_EQ(c.mu, 0.5);
      low = std::min(low, c.position.z());
      high = std::max(high, c.position.z());
    }
    // The pad is 20 mm wide along the can's axis: the patch spans it, to the 1 mm sampling.
    EXPECT_NEAR(high - low, 0.02, 1e-3) << pad;
  }
  EXPECT_TRUE(outcome.quality.force_closure);
}

TEST(PadContacts, PadOnABoxFaceTouchesAtThePatchCorners) {
  // A 60 mm box (y) the pads close on flat: each pad's patch is the pad's 20 x 50 mm face
  // where it overlaps the box's face.
  const Object box = testing::object_of(Box{{0, 0, 0.05}, {0.06, 0.06, 0.1}});
  const GraspOutcome outcome = gripper_side_grasp(box, 0.05);
  ASSERT_TRUE(outcome.made_contact) << outcome.rejected;
  for (const auto& [link, contacts] : by_link(outcome.contacts)) {
    if (link == "gripper_palm_link") continue;
    EXPECT_GE(contacts.size(), 2u) << link;
    for (const Contact& c : contacts) EXPECT_NEAR(std::abs(c.normal.y()), 1.0, 1e-12) << link;
  }
  EXPECT_TRUE(outcome.quality.force_closure);
}

/// A soft-finger contact (GraspIt!'s SoftContact) of each pad: one contact at the centre of
/// its patch with torsional friction mu r, r the patch's half length, linearised as the
/// friction cone plus the pure torsion +-mu r about the normal (torques over rho, as
/// contact_wrenches()).
Eigen::Matrix<double, 6, Eigen::Dynamic> soft_finger_wrenches(const std::vector<Contact>& contacts,
                                                              const WrenchSpaceRequest& request) {
  std::vector<Contact> centres;
  std::vector<double> radii;
  for (const auto& [link, patch] : by_link(contacts)) {
    Contact centre = patch.front();
    centre.position.setZero();
    double half_length = 0.0;
    for (const Contact& c : patch)
      centre.position += c.position / static_cast<double>(patch.size());
    for (const Contact& a : patch)
      for (const Contact& b : patch)
        half_length = std::max(half_length, 0.5 * (a.position - b.position).norm());
    centres.push_back(centre);
    radii.push_back(half_length);
  }
  const Eigen::Matrix<double, 6, Eigen::Dynamic> cones = contact_wrenches(centres, request);
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches(
      6, cones.cols() + 2 * static_cast<Eigen::Index>(centres.size()));
  wrenches.leftCols(cones.cols()) = cones;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Eigen::Vector3d n = centres[i].normal.normalized();
    const Eigen::Vector3d lever =
        (centres[i].position - request.center_of_mass) / request.max_radius;
    for (int sign : {-1, 1}) {
      Eigen::Matrix<double, 6, 1> w;
      w.head<3>() = -n;
      w.tail<3>() = lever.cross(Eigen::Vector3d(-n)) +
                    sign * centres[i].mu * radii[i] / request.max_radius * n;
      wrenches.col(cones.cols() + 2 * static_cast<Eigen::Index>(i) + (sign > 0)) = w;
    }
  }
  return wrenches;
}

TEST(PadContacts, ExtremePointsScoreAtLeastTheSoftFingerContactOfTheSamePatch) {
  // The measurement pad_contacts.cpp argues from: the can's side grasp by the pads alone.
  const Object object = can();
  const GraspOutcome outcome = gripper_side_grasp(object, 0.06);
  ASSERT_TRUE(outcome.made_contact);
  std::vector<Contact> pads;
  for (const Contact& c : outcome.contacts)
    if (c.link != "gripper_palm_link") pads.push_back(c);
  WrenchSpaceRequest request;
  const MassProperties mass = mass_properties(object);
  request.center_of_mass = mass.center_of_mass;
  request.max_radius = mass.max_radius;
  std::vector<Contact> points;  // one point per pad: what the planner had before patches
  for (const auto& [link, patch] : by_link(pads)) points.push_back(patch.front());
  const GraspQuality point = grasp_quality(points, request);
  const GraspQuality extreme = grasp_quality(pads, request);
  const GraspQuality soft = wrench_hull_quality(soft_finger_wrenches(pads, request), request);
  std::cout << "can side grasp, pads only, mu 0.5: point contacts epsilon " << point.epsilon
            << " (force closure " << point.force_closure << "), soft finger " << soft.epsilon
            << " (" << soft.force_closure << "), extreme points " << extreme.epsilon << " ("
            << extreme.force_closure << ")\n";
  EXPECT_FALSE(point.force_closure);  // no torsion about the grip line
  EXPECT_TRUE(extreme.force_closure);
  EXPECT_GE(extreme.epsilon, soft.epsilon);
}

}  // namespace
}  // namespace primgrasp
