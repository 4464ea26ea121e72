#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <primgrasp/io/moveit_grasp.hpp>
#include <primgrasp/io/plan_json.hpp>
#include <primgrasp/objects/error.hpp>
#include <utility>
#include <vector>

namespace primgrasp {

namespace {

using nlohmann::json;

json header(const std::string& frame_id) {
  return {{"stamp", {{"sec", 0}, {"nanosec", 0}}}, {"frame_id", frame_id}};
}

json duration(double seconds) {
  const double whole = std::floor(seconds);
  return {{"sec", static_cast<int>(whole)},
          {"nanosec", static_cast<long long>(std::llround((seconds - whole) * 1e9))}};
}

json point(const Eigen::Vector3d& p) {
  return {{"x", json_number(p.x())}, {"y", json_number(p.y())}, {"z", json_number(p.z())}};
}

json pose_stamped(const Eigen::Isometry3d& pose, const std::string& frame_id) {
  const Eigen::Quaterniond q(pose.linear());
  return {{"header", header(frame_id)},
          {"pose",
           {{"position", point(pose.translation())},
            {"orientation",
             {{"x", json_number(q.x())},
              {"y", json_number(q.y())},
              {"z", json_number(q.z())},
              {"w", json_number(q.w())}}}}}};
}

/// trajectory_msgs/JointTrajectory with one point: `positions` (and `efforts`, when given)
/// reached at `time`.
json posture(const std::vector<std::string>& names, const std::vector<double>& positions,
             const std::vector<double>& efforts, double time, const std::string& frame_id) {
  json p = {{"positions", positions},
            {"velocities", json::array()},
            {"accelerations", json::array()},
            {"effort", efforts.empty() ? json::array() : json(efforts)},
            {"time_from_start", duration(time)}};
  return {{"header", header(frame_id)}, {"joint_names", names}, {"points", json::array({p})}};
}

/// moveit_msgs/GripperTranslation.
json gripper_translation(const Eigen::Vector3d& direction, double desired, double min,
                         const std::string& frame_id) {
  return {{"direction", {{"header", header(frame_id)}, {"vector", point(direction.normalized())}}},
          {"desired_distance", json_number(desired)},
          {"min_distance", json_number(min)}};
}

/// Effort limits of the hand's URDF joints, by name (0 for a joint without a limit).
std::vector<std::pair<std::string, double>> urdf_efforts(const HandModel& hand) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(hand.urdf_file().string());
  if (!urdf)
    throw InputError(hand.urdf_file().string() +
                     ": cannot read the URDF again for the joints' effort limits");
  std::vector<std::pair<std::string, double>> efforts;
  for (const HandJoint& joint : hand.joints()) {
    const urdf::JointConstSharedPtr urdf_joint = urdf->getJoint(joint.name);
    efforts.emplace_back(joint.name,
                         urdf_joint && urdf_joint->limits ? urdf_joint->limits->effort : 0.0);
  }
  return efforts;
}

/// The squeeze of grasp_posture, per joint of `names`: its URDF effort limit signed in the
/// direction its DOF closes it (closing_sign times the coupling's sign), 0 for a held joint.
std::vector<double> squeeze_efforts(const HandModel& hand, const std::vector<std::string>& names,
                                    const std::vector<std::pair<std::string, double>>& limits) {
  std::vector<double> efforts;
  for (const std::string& name : names) {
    const std::optional<int> j = hand.joint_index(name);
    const HandJoint& joint = hand.joints()[static_cast<std::size_t>(*j)];
    double effort = 0.0;
    if (joint.dof >= 0) {
      const HandDof& dof = hand.dofs()[static_cast<std::size_t>(joint.dof)];
      if (dof.closes())
        effort = dof.closing_sign * (joint.multiplier < 0.0 ? -1.0 : 1.0) *
                 limits[static_cast<std::size_t>(*j)].second;
    }
    efforts.push_back(json_number(effort));
  }
  return efforts;
}

json grasp_message(const PlannedGrasp& grasp, const std::string& object_name, int rank,
                   const Scene& scene, const HandModel& hand, const MoveItGraspRequest& request,
                   const std::vector<std::pair<std::string, double>>& limits) {
  const std::string frame = request.frame_id.empty() ? scene.frame : request.frame_id;
  std::vector<std::string> names;
  std::vector<double> positions;
  for (const auto& [name, value] : grasp.joints) {
    names.push_back(name);
    positions.push_back(json_number(value));
  }
  // The pre-grasp's joint values, in the order of grasp.joints (the URDF's moving joints).
  const Eigen::VectorXd open = hand.joint_values(hand.pregrasp(grasp.pregrasp).dofs);
  std::vector<double> open_positions;
  for (const std::string& name : names)
    open_positions.push_back(json_number(open[*hand.joint_index(name)]));
  const Eigen::Vector3d retreat =
      scene.table ? scene.table->normal : Eigen::Vector3d(-grasp.approach);
  json allowed = json::array({object_name});
  if (scene.table) allowed.push_back(request.table_id);
  json out;
  out["id"] = grasp_id(object_name, rank);
  out["pre_grasp_posture"] = posture(names, open_positions, {}, request.posture_time, frame);
  out["grasp_posture"] =
      posture(names, positions, squeeze_efforts(hand, names, limits), request.posture_time, frame);
  out["grasp_pose"] = pose_stamped(grasp.pose * hand.T_palm_flange(), frame);
  out["grasp_quality"] = grasp.quality.epsilon;
  out["pre_grasp_approach"] = gripper_translation(grasp.approach, request.approach_distance,
                                                  std::max(0.0, grasp.approach_travel), frame);
  out["post_grasp_retreat"] =
      gripper_translation(retreat, request.retreat_distance, request.retreat_min_distance, frame);
  out["post_place_retreat"] = gripper_translation(-grasp.approach, request.retreat_distance,
                                                  request.retreat_min_distance, frame);
  out["max_contact_force"] = request.max_contact_force;
  out["allowed_touch_objects"] = allowed;
  return out;
}

}  // namespace

json moveit_grasp(const PlannedGrasp& grasp, const std::string& object_name, int rank,
                  const Scene& scene, const HandModel& hand, const MoveItGraspRequest& request) {
  return grasp_message(grasp, object_name, rank, scene, hand, request, urdf_efforts(hand));
}

json moveit_grasps(const PlanResult& result, const Scene& scene, const HandModel& hand,
                   const MoveItGraspRequest& request) {
  const std::vector<std::pair<std::string, double>> limits = urdf_efforts(hand);
  json out = json::array();
  for (const ObjectPlan& plan : result.objects)
    for (std::size_t g = 0; g < plan.grasps.size(); ++g)
      out.push_back(grasp_message(plan.grasps[g], plan.name, static_cast<int>(g) + 1, scene, hand,
                                  request, limits));
  return out;
}

}  // namespace primgrasp
