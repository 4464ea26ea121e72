#pragma once
/// Planned grasps as moveit_msgs/Grasp messages in JSON: exactly the message's field names and
/// nesting (ROS 2 shape: Header {stamp {sec, nanosec}, frame_id}, Duration {sec, nanosec}), so
/// a ROS node can fill the message field by field (or rosbridge / rosidl can parse it). The
/// format, with an example, is docs/moveit.md.
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>

namespace primgrasp {

/// Options of moveit_grasps(). Lengths in metres, times in seconds, forces in newtons.
struct MoveItGraspRequest {
  /// header.frame_id of every stamped field; empty (default): the scene's frame (Scene::frame:
  /// "table", "camera" (optical: +z forward, +x right, +y down), "object" or "world").
  std::string frame_id;
  /// pre_grasp_approach.desired_distance: where the candidates start, the planner's standoff
  /// (PlanRequest::standoff, default 0.08). min_distance is each grasp's approach_travel.
  double approach_distance = 0.08;
  /// post_grasp_retreat (along the table normal, or back along the approach without a table)
  /// and post_place_retreat (back along the approach): desired and minimum distance.
  double retreat_distance = 0.1;
  double retreat_min_distance = 0.05;
  /// time_from_start of the one point of each posture (MoveIt's tutorials use 0.5 s).
  double posture_time = 0.5;
  /// max_contact_force; 0 (default): no limit (MoveIt reads <= 0 as disabled). primgrasp's
  /// epsilon is for unit contact forces, it does not bound them.
  double max_contact_force = 0.0;
  /// The table's collision-object name in allowed_touch_objects (beside the object's name),
  /// when the scene has a table.
  std::string table_id = "table";
};

/// One grasp as moveit_msgs/Grasp: id (grasp_id(): "<object>/<rank>"); grasp_pose, the pose of
/// the hand's flange (the end effector's parent link: the palm pose times T_palm_flange);
/// pre_grasp_posture (the pre-grasp's joint positions) and grasp_posture (the positions at
/// contact, and as effort the squeeze: each closing joint's URDF effort limit in its closing
/// direction, 0 for held joints), both with the URDF's joint names; pre_grasp_approach along
/// the palm's +z; post_grasp_retreat along the table normal; grasp_quality = epsilon;
/// max_contact_force; allowed_touch_objects = [object, table]. Throws InputError when the
/// hand's URDF cannot be read again for its effort limits.
nlohmann::json moveit_grasp(const PlannedGrasp& grasp, const std::string& object_name, int rank,
                            const Scene& scene, const HandModel& hand,
                            const MoveItGraspRequest& request = {});

/// Every grasp of `result` (planned on `scene` with `hand`) as moveit_grasp(), object by object
/// in the scene's order, each object's best first: a JSON array.
nlohmann::json moveit_grasps(const PlanResult& result, const Scene& scene, const HandModel& hand,
                             const MoveItGraspRequest& request = {});

}  // namespace primgrasp
