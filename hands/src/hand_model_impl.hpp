#pragma once
// Private: the shared, immutable body of a HandModel (hand_model.cpp reads it, load_hand.cpp
// builds it).
#include <primgrasp/hands/hand_model.hpp>
#include <string>
#include <unordered_map>
#include <vector>

namespace primgrasp {

struct HandModel::Impl {
  std::string name;
  std::filesystem::path description_file;
  std::filesystem::path urdf_file;
  int palm_link = 0;
  std::string flange_link;  ///< the mounting link's name
  Eigen::Isometry3d T_palm_flange = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_palm_tcp = Eigen::Isometry3d::Identity();
  /// Links parents first (depth-first from the root, children by name); links[k] for k >= 1
  /// hangs from joints[k - 1], so one forward pass over the joints gives every pose.
  std::vector<HandLink> links;
  std::vector<HandJoint> joints;
  std::vector<HandDof> dofs;
  std::vector<PregraspPosture> pregrasps;
  std::vector<Fingertip> fingertips;
  /// Pose of the root link in the hand frame (the palm frame of the description).
  Eigen::Isometry3d T_hand_root = Eigen::Isometry3d::Identity();
  /// joints[k] prepared for link_poses: a revolute joint's rotation in the parent link is
  /// R0 Rot(axis, q) = c R0 + s B + (1 - c) C with c, s = cos q, sin q (Rodrigues), so one
  /// posture costs one sin/cos pair and two 3x3 products per joint.
  struct KinematicStep {
    JointType type = JointType::Fixed;
    int parent_link = 0;
    Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();   ///< origin rotation
    Eigen::Matrix3d B = Eigen::Matrix3d::Zero();        ///< R0 [axis]x
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();        ///< R0 axis axis^T
    Eigen::Vector3d t0 = Eigen::Vector3d::Zero();       ///< origin translation
    Eigen::Vector3d R0_axis = Eigen::Vector3d::Zero();  ///< prismatic: R0 axis
  };
  std::vector<KinematicStep> steps;
  /// Value of each joint that no DOF drives.
  std::vector<double> rest_value;
  std::unordered_map<std::string, int> link_by_name;
  std::unordered_map<std::string, int> joint_by_name;
  std::unordered_map<std::string, int> dof_by_name;
};

}  // namespace primgrasp
