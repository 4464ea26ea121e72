// The contact simulator with the Barrett hand: approach, closing with coupling and breakaway,
// back-off, contacts and force closure (issue 4 acceptance).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "approach_to_contact.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/gripper.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

using testing::ball;
using testing::ball_top_request;
using testing::barrett;
using testing::cylinder_side_request;
using testing::deepest_penetration;
using ::testing::HasSubstr;
using testing::palm_pose;
using testing::upright_cylinder;

// The band is 0.2 mm; links stop 0.1..0.2 mm off the mesh, which lies within the 0.1 mm
// chord error inside a primitive: 0.2 mm allows for both.
constexpr double kMaxPenetration = 2e-4;

/// The fingers (by the DOF moving a link) that have a contact.
std::set<std::string> touching_fingers(const GraspOutcome& outcome, const HandModel& hand) {
  std::set<std::string> fingers;
  for (int l : outcome.contact_links) {
    const int dof = hand.links()[l].finger;
    if (dof >= 0) fingers.insert(hand.dofs()[dof].name);
  }
  return fingers;
}

void expect_contacts_on_surface(const GraspOutcome& outcome, const Object& object) {
  for (const Contact& c : outcome.contacts) {
    // Position on the surface within 1 mm.
    EXPECT_LT(std::abs(signed_distance(object, c.position)), 1e-3) << c.link;
    // Normal out of the object: 1 mm along it is 1 mm outside, 1 mm against it is not outside
    // (at an edge, where either adjacent face's normal is right, it is on the other face).
    const double eps = 1e-3;
    EXPECT_GT(signed_distance(object, c.position + eps * c.normal), 0.9 * eps) << c.link;
    EXPECT_LE(signed_distance(object, c.position - eps * c.normal), 1e-9) << c.link;
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
    EXPECT_GT(c.mu, 0.0);
  }
}

TEST(ExecuteGrasp, CylinderFromTheSideTouchesWithEveryFingerInForceClosure) {
  const Object cylinder = upright_cylinder();
  const GraspObject model(cylinder);
  const GraspOutcome outcome = execute_grasp(model, barrett(), cylinder_side_request());
  ASSERT_TRUE(outcome.rejected.empty()) << outcome.rejected;
  ASSERT_TRUE(outcome.made_contact);
  EXPECT_NEAR(outcome.travel, 0.08, 0.03);  // knuckles stand a little proud of the palm
  EXPECT_EQ(touching_fingers(outcome, barrett()), (std::set<std::string>{"f1", "f2", "f3"}));
  EXPECT_TRUE(outcome.quality.force_closure);
  EXPECT_GT(outcome.quality.epsilon, 0.0);
  EXPECT_GE(outcome.closings, 1);
  EXPECT_LE(deepest_penetration(cylinder, barrett(), outcome.palm_pose, outcome.joints),
            kMaxPenetration);
  expect_contacts_on_surface(outcome, cylinder);
  // Spread is held at the pre-grasp's value.
  EXPECT_EQ(outcome.dofs[*barrett().dof_index("spread")],
            barrett().pregrasp(Pregrasp::Cylindrical).dofs[*barrett().dof_index("spread")]);
}

TEST(ExecuteGrasp, SphereFromTheTopTouchesWithAllThreeFingers) {
  const Object sphere = ball();
  const GraspObject model(sphere);
  const GraspOutcome outcome = execute_grasp(model, barrett(), ball_top_request());
  ASSERT_TRUE(outcome.rejected.empty()) << outcome.rejected;
  ASSERT_TRUE(outcome.made_contact);
  EXPECT_EQ(touching_fingers(outcome, barrett()), (std::set<std::string>{"f1", "f2", "f3"}));
  EXPECT_LE(deepest_penetration(sphere, barrett(), outcome.palm_pose, outcome.joints),
            kMaxPenetration);
  expect_contacts_on_surface(outcome, sphere);
}

TEST(ExecuteGrasp, NoLinkPenetratesOverManyRandomSideApproaches) {
  // Seeded random heights and azimuths around the cylinder, and rolls about the approach.
  const Object cylinder = upright_cylinder();
  const GraspObject model(cylinder);
  const HandCollisionModel hand(barrett());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> azimuth(0, 2 * M_PI), height(0.03, 0.12), roll(0, M_PI);
  for (int i = 0; i < 20; ++i) {
    const double a = azimuth(rng), r = roll(rng);
    const Eigen::Vector3d inward(-std::cos(a), -std::sin(a), 0);
    const Eigen::Vector3d up(0, 0, 1);
    const Eigen::Vector3d x = std::cos(r) * up + std::sin(r) * inward.cross(up);
    GraspRequest request;
    request.pregrasp = i % 2 ? Pregrasp::Spherical : Pregrasp::Cylindrical;
    request.start_pose = palm_pose(Eigen::Vector3d(0, 0, height(rng)) - 0.12 * inward, inward, x);
    request.max_backoffs = 2;
    const GraspOutcome outcome = execute_grasp(model, hand, request);
    ASSERT_TRUE(outcome.rejected.empty()) << i << ": " << outcome.rejected;
    EXPECT_TRUE(outcome.made_contact) << i;
    EXPECT_LE(deepest_penetration(cylinder, barrett(), outcome.palm_pose, outcome.joints),
              kMaxPenetration)
        << i;
    expect_contacts_on_surface(outcome, cylinder);
  }
}

TEST(ExecuteGrasp, FingersClosingOnAThinPlateStopAtItAndStayOnTheirSide) {
  // A plate 2 mm thick taken from above by its top edge, the fingers closing across its
  // thickness: long certified steps (directional on a single box, leaps) must never carry a
  // fingertip through it. Every fingertip ends on the side it started on, touching the plate.
  const Object plate = testing::object_of(Box{{0, 0, 0.05}, {0.002, 0.2, 0.1}});
  GraspRequest request;
  request.pregrasp = Pregrasp::Cylindrical;
  request.start_pose = palm_pose({0, 0, 0.1 + 0.08}, {0, 0, -1}, {0, 1, 0});
  request.max_backoffs = 0;
  const GraspOutcome outcome = execute_grasp(plate, barrett(), request);
  ASSERT_TRUE(outcome.made_contact) << outcome.rejected;
  EXPECT_EQ(touching_fingers(outcome, barrett()), (std::set<std::string>{"f1", "f2", "f3"}));
  const HandModel& hand = barrett();
  const std::vector<Eigen::Isometry3d> open =
      hand.link_poses(hand.joint_values(hand.pregrasp(Pregrasp::Cylindrical).dofs));
  const std::vector<Eigen::Isometry3d> closed = hand.link_poses(outcome.joints);
  for (int tip = 0; tip < static_cast<int>(hand.fingertips().size()); ++tip) {
    const double x_open = (outcome.palm_pose * hand.fingertip_position(open, tip)).x();
    const double x_closed = (outcome.palm_pose * hand.fingertip_position(closed, tip)).x();
    EXPECT_GT(std::abs(x_open), 0.001) << tip;
    EXPECT_GT(x_open * x_closed, 0.0) << tip << ": " << x_open << " -> " << x_closed;
  }
  EXPECT_LE(deepest_penetration(plate, barrett(), outcome.palm_pose, outcome.joints),
            kMaxPenetration);
}

TEST(ExecuteGrasp, InnerLinksRollingRoundAThinPlateEdgeNextToTheirJointStayOnTheirSide) {
  // A plate 2 mm thick standing across the palm's edge, its edge a few mm from the inner
  // joints of f1 and f2 and too deep to be wrapped round: their inner links roll round the
  // edge, where the steps come from the plane carried by the link (the plate's corners turning
  // about the inner joint), long ones. They must stop at its face, every fingertip on the side
  // of the plate it started on.
  const double y_plate = -0.04;
  const Object plate = testing::object_of(Box{{0.07, y_plate, 0.05}, {0.2, 0.002, 0.1}});
  GraspRequest request = testing::box_side_request();
  request.max_backoffs = 0;
  const GraspOutcome outcome = execute_grasp(plate, barrett(), request);
  ASSERT_TRUE(outcome.made_contact) << outcome.rejected;
  const std::set<std::string> touching = touching_fingers(outcome, barrett());
  EXPECT_TRUE(touching.count("f1") && touching.count("f2"));
  const HandModel& hand = barrett();
  const std::vector<Eigen::Isometry3d> open =
      hand.link_poses(hand.joint_values(hand.pregrasp(Pregrasp::Cylindrical).dofs));
  const std::vector<Eigen::Isometry3d> closed = hand.link_poses(outcome.joints);
  for (int tip = 0; tip < static_cast<int>(hand.fingertips().size()); ++tip) {
    const double y_open = (outcome.palm_pose * hand.fingertip_position(open, tip)).y() - y_plate;
    const double y_closed =
        (outcome.palm_pose * hand.fingertip_position(closed, tip)).y() - y_plate;
    EXPECT_GT(std::abs(y_open), 0.001) << tip;
    EXPECT_GT(y_open * y_closed, 0.0) << tip << ": " << y_open << " -> " << y_closed;
  }
  EXPECT_LE(deepest_penetration(plate, barrett(), outcome.palm_pose, outcome.joints),
            kMaxPenetration);
}

TEST(ExecuteGrasp, NoLinkPenetratesTheBoxOverManyRandomApproaches) {
  // The directional bound applies on a single box: seeded random faces, points and rolls.
  const Object box = testing::standing_box();
  const GraspObject model(box);
  const HandCollisionModel hand(barrett());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1), roll(0, M_PI);
  const Eigen::Vector3d centre(0, 0, 0.05), half(0.03, 0.04, 0.05);
  for (int i = 0; i < 12; ++i) {
    const int axis = i % 3;
    const double side = (i / 3) % 2 ? 1.0 : -1.0;
    Eigen::Vector3d inward = Eigen::Vector3d::Zero();
    inward[axis] = -side;
    Eigen::Vector3d point = centre;
    for (int k = 0; k < 3; ++k) point[k] += k == axis ? side * half[k] : 0.5 * unit(rng) * half[k];
    const Eigen::Vector3d a = inward.unitOrthogonal(), b = inward.cross(a);
    const double r = roll(rng);
    GraspRequest request;
    request.pregrasp = i % 2 ? Pregrasp::Spherical : Pregrasp::Cylindrical;
    request.start_pose =
        palm_pose(point - 0.08 * inward, inward, std::cos(r) * a + std::sin(r) * b);
    request.max_backoffs = 1;
    const GraspOutcome outcome = execute_grasp(model, hand, request);
    ASSERT_TRUE(outcome.rejected.empty()) << i << ": " << outcome.rejected;
    EXPECT_TRUE(outcome.made_contact) << i;
    EXPECT_LE(deepest_penetration(box, barrett(), outcome.palm_pose, outcome.joints),
              kMaxPenetration)
        << i;
    expect_contacts_on_surface(outcome, box);
  }
}

TEST(ExecuteGrasp, StartPoseInCollisionIsRejected) {
  GraspRequest request = cylinder_side_request();
  request.start_pose.translation() = Eigen::Vector3d(-0.02, 0, 0.075);  // palm inside
  const GraspOutcome outcome = execute_grasp(upright_cylinder(), barrett(), request);
  EXPECT_FALSE(outcome.made_contact);
  EXPECT_THAT(outcome.rejected, HasSubstr("start pose in collision"));
  EXPECT_THAT(outcome.rejected, HasSubstr("intersects the object"));
  EXPECT_EQ(outcome.closings, 0);
}

TEST(ExecuteGrasp, HandWhollyInsideTheObjectIsRejected) {
  // No triangle is crossed: the inside test must catch it.
  Object big = testing::object_of(Box{{0, 0, 0}, {1, 1, 1}});
  GraspRequest request;
  request.start_pose = palm_pose({0, 0, 0}, {0, 0, 1}, {1, 0, 0});
  const GraspOutcome outcome = execute_grasp(big, barrett(), request);
  EXPECT_THAT(outcome.rejected, HasSubstr("start pose in collision"));
}

TEST(ExecuteGrasp, ApproachIntoTheTableIsRejected) {
  // Aimed down beside the ball: the hand misses it and would be driven into the table.
  GraspRequest request = ball_top_request();
  request.start_pose.translation() = Eigen::Vector3d(0.2, 0, 0.2);
  request.table = Table{{0, 0, 1}, 0.0};
  const GraspOutcome outcome = execute_grasp(ball(), barrett(), request);
  EXPECT_FALSE(outcome.made_contact);
  EXPECT_THAT(outcome.rejected, HasSubstr("hand touches the table"));
}

TEST(ExecuteGrasp, StartBelowTheTableIsRejected) {
  GraspRequest request = cylinder_side_request();
  request.table = Table{{0, 0, 1}, -0.1};  // the table plane at z = 0.1 cuts the palm
  const GraspOutcome outcome = execute_grasp(upright_cylinder(), barrett(), request);
  EXPECT_THAT(outcome.rejected, HasSubstr("below the table"));
}

TEST(ExecuteGrasp, TableDoesNotRejectAGraspClearOfIt) {
  GraspRequest request = cylinder_side_request();
  request.table = Table{{0, 0, 1}, 0.0};
  const GraspOutcome outcome = execute_grasp(upright_cylinder(), barrett(), request);
  EXPECT_TRUE(outcome.rejected.empty()) << outcome.rejected;
  EXPECT_TRUE(outcome.made_contact);
}

TEST(ExecuteGrasp, TableBlocksClosingFingers) {
  // A low box taken from the top: the fingertips close down past its sides onto the table,
  // which stops them; no link goes below the table.
  const Object box = testing::object_of(Box{{0, 0, 0.015}, {0.05, 0.05, 0.03}});
  GraspRequest request;
  request.pregrasp = Pregrasp::Cylindrical;
  request.start_pose = palm_pose({0, 0, 0.03 + 0.08}, {0, 0, -1}, {1, 0, 0});
  request.table = Table{{0, 0, 1}, 0.0};
  request.max_backoffs = 0;
  const GraspOutcome outcome = execute_grasp(box, barrett(), request);
  ASSERT_TRUE(outcome.made_contact) << outcome.rejected;
  EXPECT_TRUE(outcome.touched_table);
  const std::vector<Eigen::Isometry3d> T_palm_link = barrett().link_poses(outcome.joints);
  for (size_t l = 0; l < barrett().links().size(); ++l)
    for (const LinkShape& s : barrett().links()[l].shapes)
      for (const Eigen::Vector3d& p : testing::shape_surface_points(s, 1e-3))
        EXPECT_GT((outcome.palm_pose * T_palm_link[l] * p).z(), 0.0) << barrett().links()[l].name;
  EXPECT_LE(deepest_penetration(box, barrett(), outcome.palm_pose, outcome.joints),
            kMaxPenetration);
}

TEST(ExecuteGrasp, MissingTheObjectMakesNoContact) {
  GraspRequest request = cylinder_side_request();
  request.start_pose.translation().z() = 0.5;  // passes above the cylinder
  const GraspOutcome outcome = execute_grasp(upright_cylinder(), barrett(), request);
  EXPECT_TRUE(outcome.rejected.empty());
  EXPECT_FALSE(outcome.made_contact);
  EXPECT_NEAR(outcome.travel, request.max_travel, 1e-12);
  EXPECT_TRUE(outcome.contacts.empty());
}

TEST(ExecuteGrasp, SameCallTwiceGivesIdenticalOutput) {
  const GraspObject model(upright_cylinder());
  const GraspRequest request = cylinder_side_request();
  const GraspOutcome a = execute_grasp(model, barrett(), request);
  GraspOutcome b;
  // The second call from another thread: no hidden state between calls or threads.
  std::thread([&] { b = execute_grasp(model, barrett(), request); }).join();
  EXPECT_EQ(a.dofs, b.dofs);
  EXPECT_EQ(a.joints, b.joints);
  EXPECT_EQ(a.palm_pose.matrix(), b.palm_pose.matrix());
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (size_t i = 0; i < a.contacts.size(); ++i) {
    EXPECT_EQ(a.contacts[i].link, b.contacts[i].link);
    EXPECT_EQ(a.contacts[i].position, b.contacts[i].position);
    EXPECT_EQ(a.contacts[i].normal, b.contacts[i].normal);
  }
  EXPECT_EQ(a.quality.epsilon, b.quality.epsilon);
  EXPECT_EQ(a.quality.volume, b.quality.volume);
  EXPECT_EQ(a.closings, b.closings);
}

TEST(ExecuteGrasp, BreakawayOnALargeBoxFace) {
  // A box 200 mm across the fingers' closing plane, deep and tall: the palm lands on its face,
  // the inner links close onto the face near its edges and latch, the fingertips hang past
  // the edges and keep closing.
  const Object box = testing::object_of(Box{{0.15, 0, 0}, {0.3, 0.2, 0.3}});
  GraspRequest request;
  request.pregrasp = Pregrasp::Cylindrical;
  request.start_pose = palm_pose({-0.08, 0, 0}, {1, 0, 0}, {0, 0, 1});
  request.max_backoffs = 0;
  const GraspOutcome outcome = execute_grasp(box, barrett(), request);
  ASSERT_TRUE(outcome.made_contact) << outcome.rejected;
  const HandModel& hand = barrett();
  int latched = 0;
  for (const char* finger : {"f1", "f2", "f3"}) {
    const HandDof& dof = hand.dofs()[*hand.dof_index(finger)];
    const int inner = dof.joints[0], outer = dof.joints[1];
    if (!outcome.final_state.latched(inner)) continue;
    ++latched;
    const HandJoint& o = hand.joints()[outer];
    // Beyond the coupled value: the outer kept closing after the inner stopped.
    EXPECT_GT(outcome.joints[outer], o.offset + outcome.joints[inner] / 3.0 + 1e-3) << finger;
    EXPECT_GT(outcome.dofs[*hand.dof_index(finger)], outcome.joints[inner] + 1e-3) << finger;
  }
  EXPECT_EQ(latched, 3);
  EXPECT_LE(deepest_penetration(box, barrett(), outcome.palm_pose, outcome.joints),
            kMaxPenetration);
}

TEST(ExecuteGrasp, BackOffWithoutForceClosureClosesAgain) {
  // On a ball from the top with the cylindrical pre-grasp and mu tiny the grasp has no force
  // closure: every back-off is tried.
  GraspRequest request = ball_top_request();
  request.max_backoffs = 3;
  request.backoff_step = 4e-3;
  request.mu = 1e-3;
  request.pregrasp = Pregrasp::Hook;
  const GraspOutcome outcome = execute_grasp(ball(), barrett(), request);
  ASSERT_TRUE(outcome.made_contact);
  EXPECT_FALSE(outcome.quality.force_closure);
  EXPECT_EQ(outcome.closings, 4);
  EXPECT_EQ(outcome.backoffs, 0);  // without force closure the first closing is reported
  for (const Contact& c : outcome.contacts) EXPECT_EQ(c.mu, 1e-3);
}

/// The back-off closings of `request` replayed by hand (the approach to contact, then each
/// back-off pose closed from the open hand): whether GraspIt!'s stop rule holds after each,
/// back-off 1 first; `travel`: the approach's.
std::vector<bool> exhausted_per_backoff(const GraspObject& model, const HandModel& hand,
                                        const GraspRequest& request, int backoffs, double& travel) {
  const HandCollisionModel collision(hand);
  ContactWorld world(model, collision, request.table);
  const HandState open = hand.state_at(hand.pregrasp(request.pregrasp).dofs);
  const ApproachResult approach = approach_to_contact(world, open, request.start_pose);
  travel = approach.travel;
  std::vector<bool> exhausted;
  for (int b = 1; b <= backoffs; ++b) {
    Eigen::Isometry3d pose = approach.palm_pose;
    pose.translation() -= b * request.backoff_step * pose.linear().col(2);
    world.set_configuration(pose, open);
    exhausted.push_back(
        backoff_exhausted(hand, close_fingers(world, open, close_request_for(request))));
  }
  return exhausted;
}

TEST(ExecuteGrasp, BackingOffStopsAtTheFirstBackOffClosingThatTouchesNothing) {
  // GraspIt!'s stop rule (grasp_tester.cpp iteration()). The hook on a ball from the top with
  // mu tiny never reaches force closure, so the hand backs off until its fingers close on air
  // above the ball: there it stops, before its back-offs or its way back run out, and every
  // earlier back-off closing touched the ball.
  GraspRequest request = ball_top_request();
  request.start_pose.translation().z() = 0.08 + 0.19;  // room to back off
  request.pregrasp = Pregrasp::Hook;
  request.mu = 1e-3;
  request.max_backoffs = 40;
  const GraspObject model(ball());
  const GraspOutcome outcome = execute_grasp(model, barrett(), request);
  ASSERT_TRUE(outcome.made_contact);
  ASSERT_FALSE(outcome.quality.force_closure);
  const int last = outcome.closings - 1;  // the last back-off tried
  EXPECT_GE(last, 1);
  EXPECT_LT(last, request.max_backoffs);
  double travel = 0.0;
  const std::vector<bool> exhausted =
      exhausted_per_backoff(model, barrett(), request, last, travel);
  EXPECT_LE((last + 1) * request.backoff_step, travel);  // not stopped by the way back
  for (int b = 1; b <= last; ++b) EXPECT_EQ(exhausted[b - 1], b == last) << b;
}

TEST(ExecuteGrasp, BarrettGivesUpBackingOffOnlyWithTwoFingersClosedToTheirLimit) {
  // A closing that touched nothing with its fingers stopped short (by the table or the
  // observed points) is not the end for the Barrett: only 2 or 3 fingers at their limit are.
  // Any other hand gives up on any closing that touched nothing; a contact never gives up.
  const HandModel& hand = barrett();
  Eigen::VectorXd dofs = hand.pregrasp(Pregrasp::Cylindrical).dofs;
  std::vector<int> fingers;
  for (std::size_t d = 0; d < hand.dofs().size(); ++d)
    if (hand.dofs()[d].closes()) fingers.push_back(static_cast<int>(d));
  ASSERT_EQ(fingers.size(), 3u);
  for (int d : fingers) dofs[d] = 0.5 * (hand.dofs()[d].lower + hand.dofs()[d].upper);
  for (int at_limit = 0; at_limit <= 3; ++at_limit) {
    Eigen::VectorXd closed_dofs = dofs;
    for (int f = 0; f < at_limit; ++f) closed_dofs[fingers[f]] = hand.dofs()[fingers[f]].upper;
    CloseResult closed;
    closed.state = hand.state_at(closed_dofs);
    EXPECT_EQ(backoff_exhausted(hand, closed), at_limit >= 2) << at_limit;
    closed.contacts.push_back(Contact{});
    EXPECT_FALSE(backoff_exhausted(hand, closed)) << at_limit;
  }
  CloseResult gripper_closed;
  gripper_closed.state = testing::gripper().state_at(testing::gripper().pregrasps().front().dofs);
  EXPECT_TRUE(backoff_exhausted(testing::gripper(), gripper_closed));
}

TEST(ExecuteGrasp, BadRequestThrowsNamingTheField) {
  const GraspObject model(ball());
  GraspRequest request = ball_top_request();
  request.contact_band = -1;
  try {
    execute_grasp(model, barrett(), request);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("GraspRequest.contact_band"));
    EXPECT_THAT(e.what(), HasSubstr("-1"));
  }
  request = ball_top_request();
  request.max_backoffs = -2;
  EXPECT_THROW(
      try { execute_grasp(model, barrett(), request); } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("max_backoffs: must be >= 0, got -2"));
        throw;
      },
      InputError);
  request = ball_top_request();
  request.pregrasp_dofs = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(
      try { execute_grasp(model, barrett(), request); } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("pregrasp_dofs: must have 4 values"));
        throw;
      },
      InputError);
}

TEST(ExecuteGrasp, GraspItMugFromTheSide) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Object mug = testing::graspit_mug(data);
  const GraspObject model(mug);
  const GraspOutcome outcome = execute_grasp(model, barrett(), testing::mug_side_request());
  ASSERT_TRUE(outcome.made_contact) << outcome.rejected;
  EXPECT_FALSE(outcome.contacts.empty());
  for (const Contact& c : outcome.contacts) {
    EXPECT_LT(std::abs(signed_distance(mug, c.position)), 1e-3) << c.link;
    EXPECT_NEAR(c.mu, 0.3,
                1e-12 + (c.link == "bh_palm_link" ? 0.1 : 0.0));  // wood / plastic on glass
  }
}

TEST(ExecuteGrasp, DistanceToleranceOutsideZeroToOneIsRefusedNamingTheField) {
  const GraspObject model(upright_cylinder());
  const HandCollisionModel hand(barrett());
  ContactWorld world(model, hand);
  const HandState open = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  const Eigen::Isometry3d start = palm_pose({0.2, 0, 0.075}, {-1, 0, 0}, {0, 0, 1});
  for (double bad : {-0.1, 1.0, std::nan("")}) {
    CloseRequest close;
    close.distance_tolerance = bad;
    EXPECT_THROW(
        {
          try {
            close_fingers(world, open, close);
          } catch (const InputError& e) {
            EXPECT_THAT(e.what(), HasSubstr("CloseRequest.distance_tolerance: must be in [0, 1)"));
            throw;
          }
        },
        InputError);
    ApproachRequest approach;
    approach.distance_tolerance = bad;
    EXPECT_THROW(
        {
          try {
            approach_to_contact(world, open, start, approach);
          } catch (const InputError& e) {
            EXPECT_THAT(e.what(),
                        HasSubstr("ApproachRequest.distance_tolerance: must be in [0, 1)"));
            throw;
          }
        },
        InputError);
  }
}

TEST(ExecuteGrasp, MugClosingsWithLowerBoundStepsStopInTheBandAsExactOnesDo) {
  // Closing with the tolerated queries (the default) and with exact ones, from seeded random
  // side approaches to the mug: both end with every contact link in the band and no link in
  // the mug, touching with the same links but for a rare marginal link.
  PRIMGRASP_REQUIRE_DATA(data);
  const Object mug = testing::graspit_mug(data);
  const GraspObject model(mug);
  const HandCollisionModel hand(barrett());
  const ClosingChains chains(hand);
  const HandState open = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> azimuth(0, 2 * M_PI), height(-0.03, 0.03), roll(0, M_PI);
  int closings = 0, same_links = 0;
  for (int i = 0; i < 12; ++i) {
    const double a = azimuth(rng), r = roll(rng);
    // The mug's axis is y: approach in the x-z plane.
    const Eigen::Vector3d inward(-std::cos(a), 0, -std::sin(a)), axis(0, 1, 0);
    const Eigen::Vector3d x = std::cos(r) * axis + std::sin(r) * inward.cross(axis);
    const Eigen::Isometry3d start =
        palm_pose(Eigen::Vector3d(0, height(rng), 0) - 0.15 * inward, inward, x);
    std::set<int> links[2];
    for (int exact = 0; exact < 2; ++exact) {
      ContactWorld world(model, hand);
      const ApproachResult approach = approach_to_contact(world, open, start);
      if (!approach.made_contact) break;
      CloseRequest request;
      request.distance_tolerance = exact ? 0.0 : 0.2;
      const CloseResult closed = close_fingers(world, open, request, chains);
      ++closings;
      const std::string where = std::to_string(i) + (exact ? " exact" : " tolerated");
      for (int l : closed.contact_links) {
        const double d = world.distance_to_object(l).distance;
        EXPECT_GT(d, 0.0) << where;
        EXPECT_LT(d, request.contact_band) << where;
        links[exact].insert(l);
      }
      // No link meets the mesh or lies inside the mug.
      for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
        if (hand.has_geometry(l)) {
          EXPECT_FALSE(world.collides_with_object(l)) << where << " link " << l;
        }
      }
    }
    same_links += links[0] == links[1];
  }
  EXPECT_GT(closings, 12);
  EXPECT_GE(same_links, 9);
}

}  // namespace
}  // namespace primgrasp
