// A hand whose palm is not the URDF root and whose hand frame is offset in the palm link:
// poses still come out in the hand frame. Also passive joints and continuous joints.
#include <gtest/gtest.h>

#include <fstream>
#include <primgrasp/hands/hand_model.hpp>

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

fs::path write_hand(const std::string& name, const std::string& urdf, const std::string& json) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("primgrasp_palm_" + name);
  fs::create_directories(dir);
  std::ofstream(dir / "hand.urdf") << urdf;
  std::ofstream(dir / "hand.hand.json") << json;
  return dir / "hand.hand.json";
}

// base_link -(fixed, 0.1 m up, 90 deg about x)-> palm -(continuous about z)-> finger
//                                                  palm -(revolute, no DOF)-> flap
const char* kUrdf = R"(<robot name="offset_hand">
  <link name="base_link"/>
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="finger"><collision><origin xyz="0.02 0 0"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="flap"/>
  <joint name="mount" type="fixed"><parent link="base_link"/><child link="palm"/>
    <origin xyz="0 0 0.1" rpy="1.5707963267948966 0 0"/></joint>
  <joint name="turn" type="continuous"><parent link="palm"/><child link="finger"/>
    <origin xyz="0.03 0 0.01"/><axis xyz="0 0 1"/></joint>
  <joint name="hinge" type="revolute"><parent link="palm"/><child link="flap"/>
    <axis xyz="1 0 0"/><limit lower="0.2" upper="1.0" effort="1" velocity="1"/></joint>
</robot>)";

const char* kJson = R"({
  "name": "offset_hand", "urdf": "hand.urdf", "palm_link": "palm",
  "palm_frame": { "position": [0, 0, 0.01], "orientation": [0, 0, 0, 1] },
  "dofs": [ { "name": "turn", "joints": ["turn"] } ],
  "pregrasps": [ { "name": "pinch" } ]
})";

TEST(PalmFrame, PosesAreInTheHandFrameWhateverTheUrdfRoot) {
  const HandModel hand = HandModel::load(write_hand("offset", kUrdf, kJson));
  const auto poses = hand.link_poses(hand.joint_values(Eigen::VectorXd::Constant(1, 0.0)));
  const int palm = hand.palm_link();
  // The hand frame is 1 cm above the palm link's origin: the palm link sits at z = -0.01.
  EXPECT_LT(
      (poses[static_cast<std::size_t>(palm)].translation() - Eigen::Vector3d(0, 0, -0.01)).norm(),
      1e-12);
  EXPECT_LT((poses[static_cast<std::size_t>(palm)].linear() - Eigen::Matrix3d::Identity()).norm(),
            1e-12);
  const int finger = *hand.link_index("finger");
  EXPECT_LT(
      (poses[static_cast<std::size_t>(finger)].translation() - Eigen::Vector3d(0.03, 0, 0)).norm(),
      1e-12);
  // The continuous joint has no limits; the DOF neither.
  EXPECT_TRUE(std::isinf(hand.dofs()[0].upper));
  const auto turned = hand.link_poses(hand.joint_values(Eigen::VectorXd::Constant(1, 7.0)));
  EXPECT_NEAR(Eigen::AngleAxisd(turned[static_cast<std::size_t>(finger)].linear()).angle(),
              7.0 - 2 * M_PI, 1e-9);
}

TEST(PalmFrame, JointsNoDofDrivesRestAtZeroClampedToTheirLimits) {
  const HandModel hand = HandModel::load(write_hand("passive", kUrdf, kJson));
  const Eigen::VectorXd q = hand.joint_values(Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_NEAR(q[*hand.joint_index("hinge")], 0.2, 1e-12);
  EXPECT_NEAR(q[*hand.joint_index("turn")], 0.5, 1e-12);
  EXPECT_EQ(hand.joints()[static_cast<std::size_t>(*hand.joint_index("hinge"))].dof, -1);
  // Without fingertips in the description: every leaf link a closing DOF moves.
  ASSERT_EQ(hand.fingertips().size(), 1u);
  EXPECT_EQ(hand.fingertips()[0].link, *hand.link_index("finger"));
  // The pre-grasp left the unbounded DOF out: it opens to 0, not to -inf.
  EXPECT_EQ(hand.pregrasp(Pregrasp::Pinch).dofs[0], 0.0);
}

TEST(PalmFrame, MovingJointBelowThePalmIsRefused) {
  std::string json = kJson;
  json.replace(json.find("\"palm\""), 6, "\"finger\"");
  try {
    HandModel::load(write_hand("moving_palm", kUrdf, json));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("palm_link: joint 'turn'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace primgrasp
