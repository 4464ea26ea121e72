// The flange (the link a hand is mounted by) and the tool frame (TCP), both in the hand
// (palm) frame: from a link rigid with the palm, from a pose, or by default.
#include <gtest/gtest.h>

#include <fstream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

fs::path write_hand(const std::string& name, const std::string& urdf, const std::string& json) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("primgrasp_tool_frames_" + name);
  fs::create_directories(dir);
  std::ofstream(dir / "hand.urdf") << urdf;
  std::ofstream(dir / "hand.hand.json") << json;
  return dir / "hand.hand.json";
}

// mount -(fixed, 0.05 m up)-> palm -(fixed, 0.1 m up, 90 deg about z)-> tcp_link
//                             palm -(prismatic along y)-> finger
const char* kUrdf = R"(<robot name="tool_hand">
  <link name="mount"/>
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="tcp_link"/>
  <link name="finger"><collision><geometry><box size="0.01 0.01 0.05"/></geometry></collision></link>
  <joint name="mount_joint" type="fixed"><parent link="mount"/><child link="palm"/>
    <origin xyz="0 0 0.05"/></joint>
  <joint name="tcp_joint" type="fixed"><parent link="palm"/><child link="tcp_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="slide" type="prismatic"><parent link="palm"/><child link="finger"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
</robot>)";

std::string description(const std::string& extra) {
  return R"({ "name": "tool_hand", "urdf": "hand.urdf", "palm_link": "palm",
    "palm_frame": { "position": [0, 0, 0.01], "orientation": [0, 0, 0, 1] },)" +
         extra + R"(
    "dofs": [ { "name": "slide", "joints": ["slide"] } ],
    "pregrasps": [ { "name": "pinch" } ] })";
}

std::string load_error(const std::string& name, const std::string& json) {
  try {
    HandModel::load(write_hand(name, kUrdf, json));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ToolFrames, DefaultFlangeIsTheRootLinkAndTheTcpThePalmFrame) {
  const HandModel hand = HandModel::load(write_hand("default", kUrdf, description("")));
  EXPECT_EQ(hand.flange_link(), "mount");
  // The hand frame is 1 cm above the palm link, which is 5 cm above the mount.
  EXPECT_LT((hand.T_palm_flange().translation() - Eigen::Vector3d(0, 0, -0.06)).norm(), 1e-12);
  EXPECT_TRUE(hand.T_palm_flange().linear().isIdentity(1e-12));
  EXPECT_TRUE(hand.T_palm_tcp().isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

TEST(ToolFrames, FlangeAndTcpNamedByLinkArePosedInThePalmFrame) {
  const HandModel hand = HandModel::load(write_hand(
      "links", kUrdf, description(R"( "flange": "palm", "tcp": { "link": "tcp_link" },)")));
  EXPECT_EQ(hand.flange_link(), "palm");
  EXPECT_LT((hand.T_palm_flange().translation() - Eigen::Vector3d(0, 0, -0.01)).norm(), 1e-12);
  EXPECT_LT((hand.T_palm_tcp().translation() - Eigen::Vector3d(0, 0, 0.09)).norm(), 1e-12);
  // The TCP link is turned 90 deg about z: its x is the palm's y.
  EXPECT_LT((hand.T_palm_tcp().linear().col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  // The flange-to-TCP distance is what a motion planner's end-effector offset would be.
  EXPECT_NEAR((hand.T_palm_tcp().translation() - hand.T_palm_flange().translation()).norm(), 0.1,
              1e-12);
}

TEST(ToolFrames, TcpGivenAsAPoseIsTakenInThePalmFrame) {
  const HandModel hand = HandModel::load(write_hand(
      "pose", kUrdf,
      description(R"( "tcp": { "position": [0.01, 0, 0.2], "orientation": [0, 0, 1, 0] },)")));
  EXPECT_LT((hand.T_palm_tcp().translation() - Eigen::Vector3d(0.01, 0, 0.2)).norm(), 1e-12);
  EXPECT_LT((hand.T_palm_tcp().linear().col(0) + Eigen::Vector3d::UnitX()).norm(), 1e-12);
}

TEST(ToolFrames, BadFlangeOrTcpIsOneErrorNamingTheField) {
  EXPECT_NE(load_error("no_link", description(R"( "flange": "wrist",)"))
                .find("hand.hand.json: flange: no link 'wrist' in hand.urdf"),
            std::string::npos);
  EXPECT_NE(load_error("moving", description(R"( "tcp": { "link": "finger" },)"))
                .find("tcp.link: link 'finger' is not rigid with the palm (joint 'slide' moves)"),
            std::string::npos);
  EXPECT_NE(load_error("both", description(R"( "tcp": { "link": "tcp_link",
                                  "position": [0, 0, 0], "orientation": [0, 0, 0, 1] },)"))
                .find("tcp: give either a link or a position and orientation, not both"),
            std::string::npos);
  EXPECT_NE(load_error("quaternion", description(R"( "tcp": { "position": [0, 0, 0],
                                  "orientation": [0, 0, 0, 2] },)"))
                .find("tcp.orientation: must be a unit quaternion"),
            std::string::npos);
  EXPECT_NE(load_error("typo", description(R"( "tcp": { "lnk": "tcp_link" },)"))
                .find("tcp.lnk: unknown field"),
            std::string::npos);
}

TEST(ToolFrames, BundledHandsMountByThePalmAndTheGripperTcpIsBetweenThePads) {
  const HandModel barrett = HandModel::barrett();
  EXPECT_EQ(barrett.flange_link(), "bh_palm_link");
  EXPECT_TRUE(barrett.T_palm_flange().isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  EXPECT_TRUE(barrett.T_palm_tcp().isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  const fs::path gripper_file =
      barrett.description_file().parent_path().parent_path() / "gripper/parallel_jaw.hand.json";
  const HandModel gripper = HandModel::load(gripper_file);
  EXPECT_EQ(gripper.flange_link(), "gripper_palm_link");
  // Halfway up the 50 mm pads, on the closing line between them.
  EXPECT_LT((gripper.T_palm_tcp().translation() - Eigen::Vector3d(0, 0, 0.025)).norm(), 1e-12);
}

}  // namespace
}  // namespace primgrasp
