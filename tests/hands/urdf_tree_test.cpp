// The URDF as published: <mimic> with multiplier and offset for prismatic and revolute
// joints, several <collision> elements, relative mesh files, long chains.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <random>
#include <sstream>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

fs::path write_urdf(const std::string& name, const std::string& urdf) {
  const fs::path dir = testing::scratch_dir("urdf_tree") / name;
  fs::create_directories(dir);
  std::ofstream(dir / "hand.urdf") << urdf;
  return dir / "hand.urdf";
}

// Two prismatic jaws, the right mimicking the left with multiplier -1 (both on axis +y), and
// a revolute flap mimicking the left jaw x 2 + 0.1.
const char* kJaws = R"(<robot name="jaws">
  <link name="palm"><collision><origin xyz="0 0 -0.01"/><geometry><box size="0.1 0.1 0.02"/></geometry></collision>
    <collision><origin xyz="0 0 -0.03"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="left"><collision><origin xyz="0 0 0.02"/><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <link name="right"><collision><origin xyz="0 0 0.02"/><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <link name="flap"><collision><geometry><sphere radius="0.005"/></geometry></collision></link>
  <joint name="left_joint" type="prismatic"><parent link="palm"/><child link="left"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="right_joint" type="prismatic"><parent link="palm"/><child link="right"/>
    <axis xyz="0 1 0"/><limit lower="-0.04" upper="0" effort="1" velocity="1"/>
    <mimic joint="left_joint" multiplier="-1" offset="0"/></joint>
  <joint name="flap_joint" type="revolute"><parent link="palm"/><child link="flap"/>
    <origin xyz="0.04 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="left_joint" multiplier="2" offset="0.1"/></joint>
</robot>)";

TEST(UrdfTree, MimicWithMultiplierMinusOneMovesTheRightJawOppositeTheLeft) {
  const HandModel hand = HandModel::load(write_urdf("jaws", kJaws));
  ASSERT_EQ(hand.dofs().size(), 1u);
  const int left = *hand.link_index("left"), right = *hand.link_index("right");
  const int flap = *hand.joint_index("flap_joint");
  std::mt19937 random(7);
  std::uniform_real_distribution<double> opening(0.0, 0.04);
  for (int i = 0; i < 50; ++i) {
    const double q = opening(random);
    const Eigen::VectorXd joints = hand.joint_values(Eigen::VectorXd::Constant(1, q));
    const auto poses = hand.link_poses(joints);
    EXPECT_NEAR(poses[static_cast<std::size_t>(left)].translation().y(), q, 1e-12);
    EXPECT_NEAR(poses[static_cast<std::size_t>(right)].translation().y(), -q, 1e-12);
    EXPECT_NEAR(joints[flap], 0.1 + 2 * q, 1e-12);  // revolute mimic: offset + multiplier q
  }
  // Both collision elements of the palm are kept.
  EXPECT_EQ(hand.links()[static_cast<std::size_t>(hand.palm_link())].shapes.size(), 2u);
  // Closing brings the jaws to the axis: the DOF closes towards 0.
  EXPECT_EQ(hand.dofs()[0].closing_sign, -1);
}

TEST(UrdfTree, MimicCycleIsOneErrorNamingTheChain) {
  std::string urdf = kJaws;
  urdf.replace(urdf.find("<limit lower=\"0\" upper=\"0.04\""), 0, "<mimic joint=\"flap_joint\"/>");
  EXPECT_THAT(
      [&] { HandModel::load(write_urdf("cycle", urdf)); },
      ::testing::ThrowsMessage<InputError>(::testing::AllOf(
          ::testing::HasSubstr("hand.urdf: joint '"), ::testing::HasSubstr("mimic cycle"))));
}

TEST(UrdfTree, RelativeMeshFileCollidesAsItsShapeScaledAndPlaced) {
  const fs::path urdf = write_urdf("mesh", R"(<robot name="meshy">
  <link name="palm"><collision><origin xyz="0 0 -0.5"/>
    <geometry><mesh filename="cube.stl" scale="0.1 0.2 0.3"/></geometry></collision></link>
  <link name="finger"><collision><geometry><mesh filename="cube.stl" scale="0.01 0.01 0.01"/></geometry></collision></link>
  <joint name="j" type="prismatic"><parent link="palm"/><child link="finger"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
</robot>)");
  save_mesh(tessellate(Box{Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(),
                           Eigen::Quaterniond::Identity()}),
            urdf.parent_path() / "cube.stl", "stlb");
  const HandModel hand = HandModel::load(urdf);
  const TriangleMesh& palm = hand.links()[static_cast<std::size_t>(hand.palm_link())].mesh;
  const Eigen::AlignedBox3d box = bounds(palm);
  EXPECT_LT((box.min() - Eigen::Vector3d(-0.05, -0.1, -0.65)).norm(), 1e-6);
  EXPECT_LT((box.max() - Eigen::Vector3d(0.05, 0.1, -0.35)).norm(), 1e-6);
  EXPECT_GT(winding_number(palm, Eigen::Vector3d(0.04, 0.09, -0.4)), 0.5);
  EXPECT_LT(winding_number(palm, Eigen::Vector3d(0.06, 0, -0.5)), 0.5);
}

TEST(UrdfTree, AChainOfTwentyThousandLinksBuildsWithoutDeepRecursion) {
  std::ostringstream urdf;
  constexpr int kLinks = 20000;
  urdf << "<robot name=\"chain\">\n";
  for (int k = 0; k < kLinks; ++k)
    urdf << "<link name=\"l" << k
         << "\"><collision><geometry><sphere radius=\"0.001\"/></geometry></collision></link>\n";
  for (int k = 1; k < kLinks; ++k)
    urdf << "<joint name=\"j" << k << "\" type=\"" << (k == kLinks - 1 ? "revolute" : "fixed")
         << "\"><parent link=\"l" << k - 1 << "\"/><child link=\"l" << k
         << "\"/><origin xyz=\"0 0 0.001\"/><axis xyz=\"1 0 0\"/>"
            "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
  urdf << "</robot>\n";
  const HandModel hand = HandModel::load(write_urdf("chain", urdf.str()));
  ASSERT_EQ(hand.links().size(), static_cast<std::size_t>(kLinks));
  const auto poses = hand.link_poses_for_dofs(Eigen::VectorXd::Constant(1, 0.0));
  EXPECT_NEAR(poses.back().translation().z(), 0.001 * (kLinks - 1), 1e-9);
}

}  // namespace
}  // namespace primgrasp
