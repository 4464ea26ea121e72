#include "derive_description.hpp"

#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>

namespace primgrasp {

namespace {

using nlohmann::json;

/// Poses of every link in the root link's frame for joint values q. A plain forward pass
/// (the loader has no KinematicSteps yet; this runs a few times per load, speed is no issue).
std::vector<Eigen::Isometry3d> root_poses(const HandModel::Impl& hand,
                                          const std::vector<double>& q) {
  std::vector<Eigen::Isometry3d> poses(hand.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const HandJoint& joint = hand.joints[j];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.type == JointType::Revolute)
      motion.linear() = Eigen::AngleAxisd(q[j], joint.axis).toRotationMatrix();
    else if (joint.type == JointType::Prismatic)
      motion.translation() = q[j] * joint.axis;
    poses[static_cast<std::size_t>(joint.child_link)] =
        poses[static_cast<std::size_t>(joint.parent_link)] * joint.origin * motion;
  }
  return poses;
}

/// joint = offset + multiplier * value of `driver`, following <mimic> chains (acyclic:
/// check_mimics ran); nullopt when the joint does not follow the driver.
std::optional<std::pair<double, double>> follows(const urdf::ModelInterface& urdf,
                                                 const std::string& joint,
                                                 const std::string& driver) {
  if (joint == driver) return std::make_pair(1.0, 0.0);
  const auto j = urdf.getJoint(joint);
  if (!j || !j->mimic) return std::nullopt;
  const auto base = follows(urdf, j->mimic->joint_name, driver);
  if (!base) return std::nullopt;
  return std::make_pair(j->mimic->multiplier * base->first,
                        j->mimic->offset + j->mimic->multiplier * base->second);
}

bool rigid_with_root(const HandModel::Impl& hand, int link) {
  for (int j = hand.links[static_cast<std::size_t>(link)].parent_joint; j >= 0;
       j = hand.links[static_cast<std::size_t>(
                          hand.joints[static_cast<std::size_t>(j)].parent_link)]
               .parent_joint)
    if (hand.joints[static_cast<std::size_t>(j)].type != JointType::Fixed) return false;
  return true;
}

int derive_palm(const std::filesystem::path& urdf_file, const HandModel::Impl& hand) {
  for (std::size_t k = 0; k < hand.links.size(); ++k)
    if (!hand.links[k].mesh.empty() && rigid_with_root(hand, static_cast<int>(k)))
      return static_cast<int>(k);
  throw InputError(urdf_file.string() + ": no link rigid with the root link '" +
                   hand.links.front().name + "' has collision geometry (no palm)");
}

/// Mean distance of the links' collision vertices (at joint values q) from the approach axis.
double distance_from_axis(const HandModel::Impl& hand, const std::vector<int>& links,
                          const std::vector<double>& q, const Eigen::Isometry3d& T_root_palm) {
  const std::vector<Eigen::Isometry3d> poses = root_poses(hand, q);
  const Eigen::Isometry3d T_palm_root = T_root_palm.inverse();
  double sum = 0.0;
  int count = 0;
  for (int l : links)
    for (const Eigen::Vector3d& v : hand.links[static_cast<std::size_t>(l)].mesh.vertices) {
      const Eigen::Vector3d p = T_palm_root * (poses[static_cast<std::size_t>(l)] * v);
      sum += p.head<2>().norm();
      ++count;
    }
  return count == 0 ? 0.0 : sum / count;
}

/// "positive", "negative" or "none" for the DOF of joint `driver` (hands/README.md).
std::string derive_closing(const urdf::ModelInterface& urdf, const HandModel::Impl& hand,
                           const HandJoint& driver, const Eigen::Isometry3d& T_root_palm) {
  std::vector<double> rest(hand.joints.size(), 0.0);
  for (std::size_t j = 0; j < hand.joints.size(); ++j)
    rest[j] = std::clamp(0.0, hand.joints[j].lower, hand.joints[j].upper);
  // The ends of the range; an unbounded one (a continuous joint) half a radian from rest.
  const double rest_value = std::clamp(0.0, driver.lower, driver.upper);
  const double ends[2] = {std::isfinite(driver.lower) ? driver.lower : rest_value - 0.5,
                          std::isfinite(driver.upper) ? driver.upper : rest_value + 0.5};
  // The links this DOF moves: every link below a joint that follows the driver.
  std::vector<int> moved;
  std::vector<std::pair<double, double>> coupling(hand.joints.size(), {0.0, 0.0});
  std::vector<bool> driven(hand.joints.size(), false);
  for (std::size_t j = 0; j < hand.joints.size(); ++j)
    if (const auto c = follows(urdf, hand.joints[j].name, driver.name)) {
      driven[j] = true;
      coupling[j] = *c;
    }
  for (std::size_t k = 1; k < hand.links.size(); ++k)
    for (int j = hand.links[k].parent_joint; j >= 0;
         j = hand.links[static_cast<std::size_t>(
                            hand.joints[static_cast<std::size_t>(j)].parent_link)]
                 .parent_joint)
      if (driven[static_cast<std::size_t>(j)]) {
        moved.push_back(static_cast<int>(k));
        break;
      }
  double distance[2];
  for (int e = 0; e < 2; ++e) {
    std::vector<double> q = rest;
    for (std::size_t j = 0; j < hand.joints.size(); ++j)
      if (driven[j])
        q[j] = std::clamp(coupling[j].second + coupling[j].first * ends[e], hand.joints[j].lower,
                          hand.joints[j].upper);
    distance[e] = distance_from_axis(hand, moved, q, T_root_palm);
  }
  constexpr double kNoCloser = 1e-4;  // m: a DOF that brings nothing nearer does not close
  if (std::abs(distance[0] - distance[1]) < kNoCloser) return "none";
  return distance[1] < distance[0] ? "positive" : "negative";
}

}  // namespace

json derive_description(const std::filesystem::path& urdf_file, const urdf::ModelInterface& urdf,
                        const HandModel::Impl& hand) {
  const int palm = derive_palm(urdf_file, hand);
  Eigen::Isometry3d T_root_palm = Eigen::Isometry3d::Identity();
  for (int j = hand.links[static_cast<std::size_t>(palm)].parent_joint; j >= 0;) {
    const HandJoint& joint = hand.joints[static_cast<std::size_t>(j)];
    T_root_palm = joint.origin * T_root_palm;
    j = hand.links[static_cast<std::size_t>(joint.parent_link)].parent_joint;
  }
  json out;
  out["name"] = urdf.getName();
  out["palm_link"] = hand.links[static_cast<std::size_t>(palm)].name;
  out["dofs"] = json::array();
  int closing_dofs = 0;
  for (const HandJoint& joint : hand.joints) {
    if (joint.type == JointType::Fixed || urdf.getJoint(joint.name)->mimic) continue;
    const std::string closing = derive_closing(urdf, hand, joint, T_root_palm);
    closing_dofs += closing != "none";
    out["dofs"].push_back({{"name", joint.name}, {"joints", {joint.name}}, {"closing", closing}});
  }
  if (out["dofs"].empty())
    throw InputError(urdf_file.string() + ": no movable joint below '" + hand.links.front().name +
                     "' (a hand needs one)");
  // The open posture the planner closes from, and the closed one (every DOF at its closing
  // limit: read_pregrasps' default for "closed").
  out["pregrasps"] =
      json::array({{{"name", closing_dofs == 1 ? "pinch" : "cylindrical"}}, {{"name", "closed"}}});
  return out;
}

}  // namespace primgrasp
