// Hands as their makers publish them (PRIMGRASP_DATA/hands): the Franka Panda hand as the
// subtree of the whole arm's URDF, with mesh collision and package:// URIs, and the Allegro
// hand; with and without the project's descriptions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/triangle_mesh.hpp>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

HandLoadOptions data_packages(const fs::path& data) {
  HandLoadOptions options;
  options.package_path = {data / "hands"};
  return options;
}

fs::path panda_urdf(const fs::path& data) {
  return data / "hands/example-robot-data/robots/panda_description/urdf/panda.urdf";
}

double tip_distance(const HandModel& hand, double opening) {
  const auto poses = hand.link_poses_for_dofs(Eigen::VectorXd::Constant(1, opening));
  return (hand.fingertip_position(poses, 0) - hand.fingertip_position(poses, 1)).norm();
}

TEST(VendorHands, PandaLoadsAsTheSubtreeBelowLink8WithOneDofAndItsTcp) {
  PRIMGRASP_REQUIRE_DATA(data);
  const HandModel hand = HandModel::find("panda", data_packages(data));
  EXPECT_EQ(hand.links().front().name, "panda_link8");
  EXPECT_FALSE(hand.link_index("panda_link7").has_value());  // the arm is left out
  ASSERT_EQ(hand.dofs().size(), 1u);
  EXPECT_EQ(hand.dofs()[0].lower, 0.0);
  EXPECT_NEAR(hand.dofs()[0].upper, 0.08, 1e-12);
  EXPECT_NEAR(tip_distance(hand, 0.08), 0.08, 1e-9);
  EXPECT_NEAR(tip_distance(hand, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(tip_distance(hand, 0.05), 0.05, 1e-9);
  EXPECT_EQ(hand.flange_link(), "panda_link8");
  EXPECT_NEAR((hand.T_palm_tcp().translation() - hand.T_palm_flange().translation()).norm(), 0.1034,
              1e-9);
  // Every collision element of a finger: four boxes.
  EXPECT_EQ(
      hand.links()[static_cast<std::size_t>(*hand.link_index("panda_leftfinger"))].shapes.size(),
      4u);
}

TEST(VendorHands, PandaHandMeshCollidesInsideAndNotOutside) {
  PRIMGRASP_REQUIRE_DATA(data);
  const HandModel hand = HandModel::find("panda", data_packages(data));
  const HandLink& palm = hand.links()[static_cast<std::size_t>(hand.palm_link())];
  ASSERT_FALSE(palm.mesh.empty());
  EXPECT_TRUE(palm.shapes.empty());  // a <mesh> link collides as its mesh
  // hand.stl spans about x +-32 mm, y +-100 mm, z -26..66 mm in the panda_hand frame.
  const Eigen::AlignedBox3d box = bounds(palm.mesh);
  EXPECT_NEAR(box.max().z(), 0.066, 1e-3);
  EXPECT_NEAR(box.min().y(), -0.104, 1e-3);
  EXPECT_GT(winding_number(palm.mesh, Eigen::Vector3d(0, 0, 0.03)), 0.5);
  EXPECT_LT(winding_number(palm.mesh, Eigen::Vector3d(0, 0, 0.2)), 0.5);
  EXPECT_LT(winding_number(palm.mesh, Eigen::Vector3d(0.1, 0, 0.03)), 0.5);
}

TEST(VendorHands, PandaUrdfAloneDerivesOneClosingDofAndAPinch) {
  PRIMGRASP_REQUIRE_DATA(data);
  HandLoadOptions options = data_packages(data);
  options.root_link = "panda_link8";
  const HandModel hand = HandModel::load(panda_urdf(data), options);
  ASSERT_EQ(hand.dofs().size(), 1u);
  const HandDof& dof = hand.dofs()[0];
  EXPECT_EQ(dof.name, "panda_finger_joint1");
  // Closing brings the fingers towards the hand's axis: towards the lower limit, 0.
  EXPECT_EQ(dof.closing_sign, -1);
  EXPECT_NEAR(dof.open_value(), 0.04, 1e-12);
  ASSERT_EQ(dof.joints.size(), 2u);  // joint2 follows by its <mimic>
  EXPECT_EQ(hand.links()[static_cast<std::size_t>(hand.palm_link())].name, "panda_hand");
  ASSERT_EQ(hand.pregrasps().size(), 2u);
  EXPECT_EQ(hand.pregrasps()[0].kind, Pregrasp::Pinch);
  EXPECT_NEAR(hand.pregrasps()[0].dofs[0], 0.04, 1e-12);
  EXPECT_EQ(hand.pregrasps()[1].kind, Pregrasp::Closed);  // the fingers together
  EXPECT_NEAR(hand.pregrasp(Pregrasp::Closed).dofs[0], 0.0, 1e-12);
  EXPECT_EQ(hand.fingertips().size(), 2u);
}

TEST(VendorHands, AllegroLoadsWithSixteenDofsAndFourFingertips) {
  PRIMGRASP_REQUIRE_DATA(data);
  const HandModel hand = HandModel::find("allegro", data_packages(data));
  EXPECT_EQ(hand.dofs().size(), 16u);
  ASSERT_EQ(hand.fingertips().size(), 4u);
  // Closing the index finger's flexion joints moves its tip towards the palm side (+z of the
  // hand frame is the approach, out of the palm): the tip comes nearer the approach axis.
  Eigen::VectorXd open = hand.pregrasp(Pregrasp::Cylindrical).dofs;
  Eigen::VectorXd closed = open;
  for (int k : {1, 2, 3}) closed[k] = hand.dofs()[static_cast<std::size_t>(k)].upper;
  const Eigen::Vector3d tip_open = hand.fingertip_position(hand.link_poses_for_dofs(open), 0);
  const Eigen::Vector3d tip_closed = hand.fingertip_position(hand.link_poses_for_dofs(closed), 0);
  EXPECT_GT(tip_closed.z(), tip_open.z() - 0.05);
  EXPECT_LT(tip_closed.head<2>().norm(), tip_open.head<2>().norm());
}

TEST(VendorHands, UnresolvedMeshUriNamesTheUriAndTheFoldersSearched) {
  PRIMGRASP_REQUIRE_DATA(data);
  unsetenv("ROS_PACKAGE_PATH");
  HandLoadOptions options;
  options.package_path = {data / "nowhere"};
  options.root_link = "panda_link8";
  EXPECT_THAT([&] { HandModel::load(panda_urdf(data), options); },
              ::testing::ThrowsMessage<InputError>(AllOf(
                  HasSubstr("panda.urdf: link 'panda_hand': <collision>: <mesh filename=\"package:"
                            "//example-robot-data/robots/panda_description/meshes/collision/"
                            "hand.stl\">: cannot resolve"),
                  HasSubstr("package 'example-robot-data' not found in the package path"),
                  HasSubstr((data / "nowhere").string()))));
}

TEST(VendorHands, RootLinkNotInTheUrdfIsOneError) {
  PRIMGRASP_REQUIRE_DATA(data);
  HandLoadOptions options = data_packages(data);
  options.root_link = "panda_link9";
  EXPECT_THAT([&] { HandModel::load(panda_urdf(data), options); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("panda.urdf: root link 'panda_link9': no link of that name")));
}

TEST(VendorHands, UnknownHandNameListsTheShippedNames) {
  EXPECT_THAT([] { HandModel::find("shadow"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("hand 'shadow': no shipped hand of that name (shipped: allegro, "
                            "barrett, gripper, panda")));
  EXPECT_EQ(HandModel::find("gripper").name(), "parallel_jaw");
  EXPECT_EQ(HandModel::find("barrett").name(), "barrett_bh8_282");
}

}  // namespace
}  // namespace primgrasp
