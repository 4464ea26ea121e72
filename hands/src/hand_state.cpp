#include <algorithm>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/hand_state.hpp>
#include <primgrasp/objects/error.hpp>
#include <string>

namespace primgrasp {

HandState::HandState(const HandModel& model, const Eigen::VectorXd& dofs)
    : joints_(model.joint_values(dofs)), latch_dof_value_(model.joints().size()) {
  dofs_ = dofs;
  for (std::size_t d = 0; d < model.dofs().size(); ++d) {
    const HandDof& dof = model.dofs()[d];
    dofs_[static_cast<Eigen::Index>(d)] =
        std::clamp(dofs_[static_cast<Eigen::Index>(d)], dof.lower, dof.upper);
  }
}

void HandState::set_dof(const HandModel& model, int dof, double value) {
  if (dof < 0 || static_cast<std::size_t>(dof) >= model.dofs().size() ||
      dofs_.size() != static_cast<Eigen::Index>(model.dofs().size()))
    throw InputError("hand '" + model.name() + "': set_dof: no DOF " + std::to_string(dof) +
                     " (the hand has " + std::to_string(model.dofs().size()) +
                     "; is the state from this hand?)");
  const HandDof& d = model.dofs()[static_cast<std::size_t>(dof)];
  value = std::clamp(value, d.lower, d.upper);
  dofs_[dof] = value;
  // A DOF that does not close has no breakaway, but treat it like a closing one if latched.
  const double sign = d.closing_sign < 0 ? -1.0 : 1.0;
  for (const int j : d.joints) {
    auto& latch = latch_dof_value_[static_cast<std::size_t>(j)];
    if (latch) {
      // Re-engage once the finger has opened past the DOF value it had at the latch: from
      // there on the coupling gives the joint a value below the one it was held at.
      if (sign * (value - *latch) >= 0.0) continue;
      latch.reset();
    }
    joints_[j] = model.coupled_joint_value(j, value);
  }
}

void HandState::latch(const HandModel& model, int joint) {
  if (joint < 0 || static_cast<std::size_t>(joint) >= model.joints().size() ||
      latch_dof_value_.size() != model.joints().size())
    throw InputError("hand '" + model.name() + "': latch: no joint " + std::to_string(joint));
  const HandJoint& j = model.joints()[static_cast<std::size_t>(joint)];
  if (!j.breakaway)
    throw InputError("hand '" + model.name() + "': latch: joint '" + j.name +
                     "' does not break away");
  if (!latch_dof_value_[static_cast<std::size_t>(joint)])
    latch_dof_value_[static_cast<std::size_t>(joint)] = dofs_[j.dof];
}

bool HandState::latched(int joint) const {
  return joint >= 0 && static_cast<std::size_t>(joint) < latch_dof_value_.size() &&
         latch_dof_value_[static_cast<std::size_t>(joint)].has_value();
}

}  // namespace primgrasp
