#pragma once
// Counts points inside the hand of a reported grasp: each link's own shapes as boxes (a
// cylinder or capsule by its bounding box), shrunk by a depth, posed from the grasp's pose
// and joints. Independent of the planner's collision world (no FCL, no octree).
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <vector>

namespace primgrasp::testing {

/// The palm pose of a grasp of the result JSON (position, orientation [x, y, z, w]).
inline Eigen::Isometry3d grasp_pose(const nlohmann::json& grasp) {
  const auto& p = grasp["pose"]["position"];
  const auto& q = grasp["pose"]["orientation"];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                  q[2].get<double>())
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  return T;
}

/// The full joint vector of a grasp of the result JSON (its "dofs", then its "joints" by name).
inline Eigen::VectorXd grasp_joints(const nlohmann::json& grasp, const HandModel& hand) {
  Eigen::VectorXd dofs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(hand.dofs().size()));
  for (const auto& [name, value] : grasp["dofs"].items())
    if (const auto d = hand.dof_index(name)) dofs[*d] = value.get<double>();
  Eigen::VectorXd joints = hand.joint_values(dofs);
  for (const auto& [name, value] : grasp["joints"].items())
    if (const auto j = hand.joint_index(name)) joints[*j] = value.get<double>();
  return joints;
}

/// Half extents of a link shape's own box (its frame).
inline Eigen::Vector3d shape_half_extents(const LinkShape& s) {
  switch (s.type) {
    case LinkShape::Type::Box:
      return 0.5 * s.box_size;
    case LinkShape::Type::Cylinder:
      return Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length);
    case LinkShape::Type::Capsule:
      return Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length + s.radius);
    case LinkShape::Type::Sphere:
      return Eigen::Vector3d::Constant(s.radius);
  }
  return Eigen::Vector3d::Zero();
}

/// How many of `points` lie deeper than `depth` inside some link box of the hand posed at
/// palm pose `T_world_palm` with `joints` (each point counted once).
inline int points_inside_hand(const HandModel& hand, const Eigen::Isometry3d& T_world_palm,
                              const Eigen::VectorXd& joints,
                              const std::vector<Eigen::Vector3d>& points, double depth) {
  struct PosedBox {
    Eigen::Isometry3d T_box_world;
    Eigen::Vector3d half;
  };
  std::vector<PosedBox> boxes;
  const std::vector<Eigen::Isometry3d> poses = hand.link_poses(joints);
  for (std::size_t l = 0; l < hand.links().size(); ++l)
    for (const LinkShape& s : hand.links()[l].shapes) {
      const Eigen::Vector3d half = shape_half_extents(s) - Eigen::Vector3d::Constant(depth);
      if ((half.array() <= 0.0).any()) continue;
      boxes.push_back({(T_world_palm * poses[l] * s.origin).inverse(), half});
    }
  int inside = 0;
  for (const Eigen::Vector3d& p : points)
    for (const PosedBox& b : boxes)
      if (((b.T_box_world * p).cwiseAbs() - b.half).maxCoeff() < 0.0) {
        ++inside;
        break;
      }
  return inside;
}

}  // namespace primgrasp::testing
