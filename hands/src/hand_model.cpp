#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/hand_state.hpp>
#include <primgrasp/objects/error.hpp>

#include "hand_model_impl.hpp"

namespace primgrasp {

namespace {

std::optional<int> index_of(const std::unordered_map<std::string, int>& map,
                            const std::string& key) {
  const auto it = map.find(key);
  if (it == map.end()) return std::nullopt;
  return it->second;
}

void check_size(const Eigen::VectorXd& values, std::size_t expected, const char* what,
                const std::string& hand) {
  if (values.size() != static_cast<Eigen::Index>(expected))
    throw InputError("hand '" + hand + "': " + what + ": expected " + std::to_string(expected) +
                     " values, got " + std::to_string(values.size()));
}

/// Bitwise equality: a joint whose value has the same bits gives the same pose bits (== would
/// take -0.0 for 0.0, whose sines differ in sign).
bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

/// Pose of link k (which hangs from joints[k - 1]) from its parent's pose in `poses` and the
/// joint value q. The one place both link_poses and update_link_poses compute a pose, so their
/// results agree bit for bit.
void pose_link(const HandModel::Impl::KinematicStep& step, double q,
               std::vector<Eigen::Isometry3d>& poses, std::size_t k) {
  const Eigen::Isometry3d& parent = poses[static_cast<std::size_t>(step.parent_link)];
  Eigen::Isometry3d& pose = poses[k];
  pose.translation() = parent.translation() + parent.linear() * step.t0;
  switch (step.type) {
    case JointType::Revolute: {
      const double c = std::cos(q), s = std::sin(q);
      const Eigen::Matrix3d local = c * step.R0 + s * step.B + (1.0 - c) * step.C;
      pose.linear().noalias() = parent.linear() * local;
      break;
    }
    case JointType::Prismatic:
      pose.translation().noalias() += parent.linear() * (q * step.R0_axis);
      pose.linear().noalias() = parent.linear() * step.R0;
      break;
    case JointType::Fixed:
      pose.linear().noalias() = parent.linear() * step.R0;
      break;
  }
}

}  // namespace

double HandDof::open_value() const {
  // An unbounded DOF (a continuous joint) has no open end: 0 then.
  if (closing_sign > 0 && std::isfinite(lower)) return lower;
  if (closing_sign < 0 && std::isfinite(upper)) return upper;
  return std::clamp(0.0, lower, upper);
}

double HandDof::closed_value() const {
  if (closing_sign > 0 && std::isfinite(upper)) return upper;
  if (closing_sign < 0 && std::isfinite(lower)) return lower;
  return open_value();
}

const std::string& HandModel::name() const { return impl_->name; }
const std::vector<HandLink>& HandModel::links() const { return impl_->links; }
const std::vector<HandJoint>& HandModel::joints() const { return impl_->joints; }
const std::vector<HandDof>& HandModel::dofs() const { return impl_->dofs; }
const std::vector<PregraspPosture>& HandModel::pregrasps() const { return impl_->pregrasps; }
const std::vector<Fingertip>& HandModel::fingertips() const { return impl_->fingertips; }
const std::filesystem::path& HandModel::description_file() const { return impl_->description_file; }
const std::filesystem::path& HandModel::urdf_file() const { return impl_->urdf_file; }
int HandModel::palm_link() const { return impl_->palm_link; }
const std::string& HandModel::flange_link() const { return impl_->flange_link; }
const Eigen::Isometry3d& HandModel::T_palm_flange() const { return impl_->T_palm_flange; }
const Eigen::Isometry3d& HandModel::T_palm_tcp() const { return impl_->T_palm_tcp; }

std::optional<int> HandModel::link_index(const std::string& name) const {
  return index_of(impl_->link_by_name, name);
}
std::optional<int> HandModel::joint_index(const std::string& name) const {
  return index_of(impl_->joint_by_name, name);
}
std::optional<int> HandModel::dof_index(const std::string& name) const {
  return index_of(impl_->dof_by_name, name);
}

const PregraspPosture& HandModel::pregrasp(Pregrasp kind) const {
  for (const PregraspPosture& p : impl_->pregrasps)
    if (p.kind == kind) return p;
  std::string have;
  for (const PregraspPosture& p : impl_->pregrasps)
    have += (have.empty() ? "" : ", ") + pregrasp_name(p.kind);
  throw InputError("hand '" + impl_->name + "': has no pre-grasp '" + pregrasp_name(kind) +
                   "' (it has: " + (have.empty() ? "none" : have) + ")");
}

double HandModel::coupled_joint_value(int joint, double dof_value) const {
  const HandJoint& j = impl_->joints[static_cast<std::size_t>(joint)];
  if (j.dof < 0) return impl_->rest_value[static_cast<std::size_t>(joint)];
  const HandDof& d = impl_->dofs[static_cast<std::size_t>(j.dof)];
  const double dof = std::clamp(dof_value, d.lower, d.upper);
  return std::clamp(j.offset + j.multiplier * dof, j.lower, j.upper);
}

Eigen::VectorXd HandModel::joint_values(const Eigen::VectorXd& dofs) const {
  check_size(dofs, impl_->dofs.size(), "dofs", impl_->name);
  Eigen::VectorXd q(static_cast<Eigen::Index>(impl_->joints.size()));
  for (std::size_t j = 0; j < impl_->joints.size(); ++j) {
    const int dof = impl_->joints[j].dof;
    q[static_cast<Eigen::Index>(j)] =
        coupled_joint_value(static_cast<int>(j), dof < 0 ? 0.0 : dofs[dof]);
  }
  return q;
}

std::vector<Eigen::Isometry3d> HandModel::link_poses(const Eigen::VectorXd& joint_values) const {
  std::vector<Eigen::Isometry3d> poses;
  link_poses(joint_values, poses);
  return poses;
}

void HandModel::link_poses(const Eigen::VectorXd& joint_values,
                           std::vector<Eigen::Isometry3d>& poses) const {
  const Impl& m = *impl_;
  check_size(joint_values, m.joints.size(), "joint values", m.name);
  poses.resize(m.links.size());
  poses[0] = m.T_hand_root;
  for (std::size_t k = 1; k < m.links.size(); ++k)
    pose_link(m.steps[k - 1], joint_values[static_cast<Eigen::Index>(k - 1)], poses, k);
}

int HandModel::update_link_poses(const Eigen::VectorXd& joint_values,
                                 Eigen::VectorXd& posed_joint_values,
                                 std::vector<Eigen::Isometry3d>& poses,
                                 std::vector<unsigned char>& moved) const {
  const Impl& m = *impl_;
  check_size(joint_values, m.joints.size(), "joint values", m.name);
  const std::size_t n_links = m.links.size();
  // Without poses for known joint values every link is computed, as link_poses does.
  const bool fresh = poses.size() != n_links ||
                     posed_joint_values.size() != static_cast<Eigen::Index>(m.joints.size());
  if (fresh) {
    poses.resize(n_links);
    posed_joint_values = joint_values;
  }
  moved.assign(n_links, 0);
  // Raw pointers: the loop reads them once (pose_link's stores could alias the vectors' ends).
  unsigned char* const is_moved = moved.data();
  const double* const q = joint_values.data();
  double* const posed = posed_joint_values.data();
  const Impl::KinematicStep* const steps = m.steps.data();
  int recomputed = 0;
  if (fresh) {
    poses[0] = m.T_hand_root;
    is_moved[0] = 1;
    ++recomputed;
  }
  for (std::size_t k = 1; k < n_links; ++k) {
    const Impl::KinematicStep& step = steps[k - 1];
    const double q_k = q[k - 1];
    // Parents come first, so is_moved[parent] is final here.
    const bool joint_changed = !same_bits(q_k, posed[k - 1]);
    if (!fresh && !joint_changed && is_moved[static_cast<std::size_t>(step.parent_link)] == 0)
      continue;
    if (joint_changed) posed[k - 1] = q_k;
    pose_link(step, q_k, poses, k);
    is_moved[k] = 1;
    ++recomputed;
  }
  return recomputed;
}

std::vector<Eigen::Isometry3d> HandModel::link_poses_for_dofs(const Eigen::VectorXd& dofs) const {
  return link_poses(joint_values(dofs));
}

Eigen::Vector3d HandModel::fingertip_position(const std::vector<Eigen::Isometry3d>& poses,
                                              int tip) const {
  const Fingertip& f = impl_->fingertips[static_cast<std::size_t>(tip)];
  return poses[static_cast<std::size_t>(f.link)] * f.point;
}

HandState HandModel::state_at(const Eigen::VectorXd& dofs) const { return HandState(*this, dofs); }

}  // namespace primgrasp
