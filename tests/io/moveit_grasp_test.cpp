// `primgrasp plan --format moveit` and moveit_grasps(): every grasp is a moveit_msgs/Grasp in
// JSON, checked field by field against the message definitions below, on every example scene
// and on a cloud; the frame, the URDF's joint names, the flange pose and the touch list.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/example_scenes.hpp"
#include "support/run_cli.hpp"

namespace {

using nlohmann::json;
using primgrasp::testing::run_cli;
using ::testing::HasSubstr;

const std::string kSource = PRIMGRASP_TEST_SOURCE_DIR;

// The message definitions checked against, as in moveit_msgs (ROS 2: Grasp.msg,
// GripperTranslation.msg), trajectory_msgs, geometry_msgs, std_msgs and builtin_interfaces,
// with comments and constants left out and every message type written with its package.
const std::map<std::string, std::string> kMessages = {
    {"moveit_msgs/Grasp",
     "string id\n"
     "trajectory_msgs/JointTrajectory pre_grasp_posture\n"
     "trajectory_msgs/JointTrajectory grasp_posture\n"
     "geometry_msgs/PoseStamped grasp_pose\n"
     "float64 grasp_quality\n"
     "moveit_msgs/GripperTranslation pre_grasp_approach\n"
     "moveit_msgs/GripperTranslation post_grasp_retreat\n"
     "moveit_msgs/GripperTranslation post_place_retreat\n"
     "float32 max_contact_force\n"
     "string[] allowed_touch_objects\n"},
    {"moveit_msgs/GripperTranslation",
     "geometry_msgs/Vector3Stamped direction\n"
     "float32 desired_distance\n"
     "float32 min_distance\n"},
    {"trajectory_msgs/JointTrajectory",
     "std_msgs/Header header\n"
     "string[] joint_names\n"
     "trajectory_msgs/JointTrajectoryPoint[] points\n"},
    {"trajectory_msgs/JointTrajectoryPoint",
     "float64[] positions\n"
     "float64[] velocities\n"
     "float64[] accelerations\n"
     "float64[] effort\n"
     "builtin_interfaces/Duration time_from_start\n"},
    {"std_msgs/Header",
     "builtin_interfaces/Time stamp\n"
     "string frame_id\n"},
    {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
    {"builtin_interfaces/Duration", "int32 sec\nuint32 nanosec\n"},
    {"geometry_msgs/PoseStamped", "std_msgs/Header header\ngeometry_msgs/Pose pose\n"},
    {"geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"},
    {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"},
    {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Vector3Stamped", "std_msgs/Header header\ngeometry_msgs/Vector3 vector\n"},
};

/// The fields of a message definition, (type, name) in order.
std::vector<std::pair<std::string, std::string>> fields_of(const std::string& type) {
  std::vector<std::pair<std::string, std::string>> fields;
  std::istringstream lines(kMessages.at(type));
  std::string field_type, name;
  while (lines >> field_type >> name) fields.emplace_back(field_type, name);
  return fields;
}

/// Every way `value` differs from the message (or primitive, or array) type `type`, each
/// naming its path; empty when it matches exactly (no field missing, none extra).
void check_type(const json& value, const std::string& type, const std::string& path,
                std::vector<std::string>& errors) {
  if (type.size() > 2 && type.compare(type.size() - 2, 2, "[]") == 0) {
    if (!value.is_array()) {
      errors.push_back(path + ": not an array");
      return;
    }
    for (std::size_t i = 0; i < value.size(); ++i)
      check_type(value[i], type.substr(0, type.size() - 2), path + "[" + std::to_string(i) + "]",
                 errors);
    return;
  }
  if (type == "string") {
    if (!value.is_string()) errors.push_back(path + ": not a string");
  } else if (type == "float64" || type == "float32") {
    if (!value.is_number()) errors.push_back(path + ": not a number");
  } else if (type == "int32") {
    if (!value.is_number_integer()) errors.push_back(path + ": not an integer");
  } else if (type == "uint32") {
    if (!value.is_number_integer() || value.get<long long>() < 0)
      errors.push_back(path + ": not an unsigned integer");
  } else {
    if (!value.is_object()) {
      errors.push_back(path + ": not an object (" + type + ")");
      return;
    }
    const auto fields = fields_of(type);
    for (const auto& [field_type, name] : fields) {
      if (!value.contains(name))
        errors.push_back(path + "." + name + ": missing");
      else
        check_type(value[name], field_type, path + "." + name, errors);
    }
    for (const auto& item : value.items()) {
      const std::string key = item.key();
      if (std::none_of(fields.begin(), fields.end(),
                       [&](const auto& f) { return f.second == key; }))
        errors.push_back(path + "." + key + ": not a field of " + type);
    }
  }
}

std::vector<std::string> grasp_errors(const json& grasp) {
  std::vector<std::string> errors;
  check_type(grasp, "moveit_msgs/Grasp", "grasp", errors);
  return errors;
}

/// The moving joints of the Barrett URDF, read with urdfdom (not through HandModel).
std::vector<std::string> urdf_moving_joints() {
  const auto urdf = urdf::parseURDFFile(kSource + "/hands/barrett/bh8_282.urdf");
  std::vector<std::string> names;
  for (const auto& [name, joint] : urdf->joints_)
    if (joint->type != urdf::Joint::FIXED) names.push_back(name);
  std::sort(names.begin(), names.end());
  return names;
}

Eigen::Isometry3d pose_of(const json& position, const json& orientation_xyzw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(position[0], position[1], position[2]);
  pose.linear() = Eigen::Quaterniond(orientation_xyzw[3], orientation_xyzw[0], orientation_xyzw[1],
                                     orientation_xyzw[2])
                      .toRotationMatrix();
  return pose;
}

Eigen::Isometry3d pose_of(const json& ros_pose) {
  const json& p = ros_pose["position"];
  const json& q = ros_pose["orientation"];
  return pose_of(json::array({p["x"], p["y"], p["z"]}),
                 json::array({q["x"], q["y"], q["z"], q["w"]}));
}

/// The first object's grasps of `plan SCENE --json` beside `plan SCENE --format moveit`, same
/// options (`extra`: more flags).
std::pair<json, json> grasps_and_messages(const std::string& scene, const std::string& extra) {
  const auto plan = run_cli("plan '" + scene + "' --json " + extra);
  const auto moveit = run_cli("plan '" + scene + "' --format moveit " + extra);
  EXPECT_EQ(plan.status, 0) << plan.err;
  EXPECT_EQ(moveit.status, 0) << moveit.err;
  if (plan.status != 0 || moveit.status != 0) return {json::array(), json::array({nullptr})};
  return {json::parse(plan.out)["objects"][0]["grasps"], json::parse(moveit.out)};
}

TEST(MoveItMessageCheck, FindsAMissingFieldAWrongTypeAndAnExtraField) {
  // The checker the tests below rely on can fail: a complete message passes, each defect
  // is named by its path.
  const auto run =
      run_cli("plan '" + kSource + "/examples/scenes/bottle.json' --format moveit --top-k 1");
  ASSERT_EQ(run.status, 0) << run.err;
  json grasp = json::parse(run.out).at(0);
  EXPECT_TRUE(grasp_errors(grasp).empty());
  json missing = grasp;
  missing["pre_grasp_approach"].erase("min_distance");
  EXPECT_THAT(grasp_errors(missing),
              ::testing::ElementsAre("grasp.pre_grasp_approach.min_distance: missing"));
  json mistyped = grasp;
  mistyped["grasp_pose"]["header"]["frame_id"] = 3;
  EXPECT_THAT(grasp_errors(mistyped),
              ::testing::ElementsAre("grasp.grasp_pose.header.frame_id: not a string"));
  json extra = grasp;
  extra["quality"] = 1.0;
  EXPECT_THAT(grasp_errors(extra),
              ::testing::ElementsAre("grasp.quality: not a field of moveit_msgs/Grasp"));
}

TEST(MoveItGrasp, EveryExampleSceneGraspIsAGraspMessageInTheTableFrame) {
  const std::vector<std::string> joints = urdf_moving_joints();
  for (const auto& file : primgrasp::testing::example_scenes()) {
    const std::string scene = file.string();
    const auto run = run_cli("plan '" + scene + "' --format moveit --top-k 3");
    ASSERT_EQ(run.status, 0) << scene << ": " << run.err;
    const json grasps = json::parse(run.out);
    ASSERT_TRUE(grasps.is_array()) << scene;
    ASSERT_FALSE(grasps.empty()) << scene;
    for (const json& grasp : grasps) {
      const std::string id = grasp["id"];
      EXPECT_THAT(grasp_errors(grasp), ::testing::IsEmpty()) << scene << " " << id;
      EXPECT_EQ(grasp["grasp_pose"]["header"]["frame_id"], "table") << id;
      const std::string object = id.substr(0, id.rfind('/'));
      EXPECT_THAT(grasp["allowed_touch_objects"], ::testing::ElementsAre(object, "table")) << id;
      for (const char* posture : {"pre_grasp_posture", "grasp_posture"}) {
        std::vector<std::string> names = grasp[posture]["joint_names"];
        std::sort(names.begin(), names.end());
        EXPECT_EQ(names, joints) << id << " " << posture;
        ASSERT_EQ(grasp[posture]["points"].size(), 1u);
        EXPECT_EQ(grasp[posture]["points"][0]["positions"].size(), joints.size());
      }
      EXPECT_EQ(grasp["grasp_posture"]["points"][0]["effort"].size(), joints.size()) << id;
      EXPECT_GT(grasp["grasp_quality"].get<double>(), 0.0) << id;  // force closure
      EXPECT_DOUBLE_EQ(grasp["pre_grasp_approach"]["desired_distance"].get<double>(), 0.08);
    }
  }
}

TEST(MoveItGrasp, CloudGraspsAreInTheCameraFrame) {
  const auto run =
      run_cli("plan '" + kSource + "/examples/clouds/bottle.pcd' --format moveit --top-k 2");
  ASSERT_EQ(run.status, 0) << run.err;
  const json grasps = json::parse(run.out);
  ASSERT_FALSE(grasps.empty());
  for (const json& grasp : grasps) {
    EXPECT_THAT(grasp_errors(grasp), ::testing::IsEmpty());
    for (const std::string& frame :
         {grasp["grasp_pose"]["header"]["frame_id"].get<std::string>(),
          grasp["pre_grasp_approach"]["direction"]["header"]["frame_id"].get<std::string>(),
          grasp["post_grasp_retreat"]["direction"]["header"]["frame_id"].get<std::string>()})
      EXPECT_EQ(frame, "camera");
    EXPECT_EQ(grasp["allowed_touch_objects"][0], "object_0");
  }
}

TEST(MoveItGrasp, FlangeAndTcpPosesAreThePalmPoseTimesTheHandsFixedTransforms) {
  // The Barrett mounts by its palm link; the gripper's TCP is 25 mm off its palm frame.
  for (const char* hand_file :
       {"hands/barrett/bh8_282.hand.json", "hands/gripper/parallel_jaw.hand.json"}) {
    const primgrasp::HandModel hand =
        primgrasp::HandModel::load(kSource + "/" + std::string(hand_file));
    const auto [grasps, messages] =
        grasps_and_messages(kSource + "/examples/scenes/cracker_box.json",
                            "--top-k 4 --hand '" + kSource + "/" + hand_file + "'");
    ASSERT_EQ(grasps.size(), messages.size());
    ASSERT_FALSE(grasps.empty()) << hand_file;
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      const json& grasp = grasps[g];
      const json& message = messages[g];
      EXPECT_EQ(grasp["id"], message["id"]);
      const Eigen::Isometry3d palm =
          pose_of(grasp["pose"]["position"], grasp["pose"]["orientation"]);
      const Eigen::Isometry3d flange = pose_of(message["grasp_pose"]["pose"]);
      const Eigen::Isometry3d tcp =
          pose_of(grasp["tcp_pose"]["position"], grasp["tcp_pose"]["orientation"]);
      // 1e-9: the JSON's doubles are exact to about 1e-16; the quaternion round trip adds roundoff.
      EXPECT_TRUE(flange.isApprox(palm * hand.T_palm_flange(), 1e-9)) << g;
      EXPECT_TRUE(tcp.isApprox(palm * hand.T_palm_tcp(), 1e-9)) << g;
      const Eigen::Isometry3d flange_in_plan =
          pose_of(grasp["flange_pose"]["position"], grasp["flange_pose"]["orientation"]);
      EXPECT_TRUE(flange_in_plan.isApprox(flange, 1e-9)) << g;
      // The approach's min distance is the distance the hand came free of collision.
      EXPECT_NEAR(message["pre_grasp_approach"]["min_distance"].get<double>(),
                  std::max(0.0, grasp["approach_travel"].get<double>()), 1e-12);
      const json& direction = message["pre_grasp_approach"]["direction"]["vector"];
      EXPECT_NEAR(direction["x"].get<double>(), grasp["approach"][0].get<double>(), 1e-12);
      EXPECT_NEAR(direction["y"].get<double>(), grasp["approach"][1].get<double>(), 1e-12);
      EXPECT_NEAR(direction["z"].get<double>(), grasp["approach"][2].get<double>(), 1e-12);
      // The retreat is the table normal (+z of the table frame).
      EXPECT_EQ(message["post_grasp_retreat"]["direction"]["vector"],
                json({{"x", 0.0}, {"y", 0.0}, {"z", 1.0}}));
    }
  }
}

TEST(MoveItGrasp, PosturesArePregraspAndContactPositionsWithTheSqueezeAsEffort) {
  const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  const auto [grasps, messages] =
      grasps_and_messages(kSource + "/examples/scenes/can.json", "--top-k 3");
  ASSERT_EQ(grasps.size(), messages.size());
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const json& closed = messages[g]["grasp_posture"];
    const json& open = messages[g]["pre_grasp_posture"];
    const Eigen::VectorXd pregrasp = hand.joint_values(
        hand.pregrasp(*primgrasp::parse_pregrasp(grasps[g]["pregrasp"].get<std::string>())).dofs);
    for (std::size_t j = 0; j < closed["joint_names"].size(); ++j) {
      const std::string name = closed["joint_names"][j];
      EXPECT_DOUBLE_EQ(closed["points"][0]["positions"][j].get<double>(),
                       grasps[g]["joints"][name].get<double>())
          << name;
      EXPECT_DOUBLE_EQ(open["points"][0]["positions"][j].get<double>(),
                       pregrasp[*hand.joint_index(name)])
          << name;
      // The Barrett's fingers close towards their upper limits with the URDF's effort limits
      // (2 N m proximal, 1 N m distal); the spread is held (0).
      const double effort = closed["points"][0]["effort"][j];
      if (name == "bh_j11_joint" || name == "bh_j21_joint")
        EXPECT_EQ(effort, 0.0) << name;
      else
        EXPECT_TRUE(effort == 2.0 || effort == 1.0) << name << " " << effort;
    }
  }
}

TEST(MoveItGrasp, TheDocsExampleIsAGraspMessage) {
  // docs/moveit.md's example cannot rot: its one JSON block is an array of Grasp messages.
  std::ifstream in(kSource + "/docs/moveit.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::size_t begin = doc.find("```json\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("```", begin + 8);
  const json example = json::parse(doc.substr(begin + 8, end - begin - 8));
  ASSERT_EQ(example.size(), 1u);
  EXPECT_THAT(grasp_errors(example[0]), ::testing::IsEmpty());
  EXPECT_EQ(example[0]["id"], "bottle/1");
}

TEST(MoveItGrasp, CompareRefusesTheMoveItFormatWithOneLine) {
  const auto run = run_cli("compare '" + kSource + "/examples/scenes/bottle.json' --format moveit");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "primgrasp: --format moveit: only plan writes MoveIt grasps, not compare\n");
  const auto bad = run_cli("plan '" + kSource + "/examples/scenes/bottle.json' --format yaml");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("--format: must be text, json or moveit, got 'yaml'"));
}

}  // namespace
