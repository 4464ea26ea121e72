#pragma once
/// Per-call state of a hand: DOF values, joint values and the breakaway latches.
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace primgrasp {

class HandModel;

/// Breakaway (Barrett TorqueSwitch): when a breakaway joint's link is blocked, latch() holds that
/// joint at its current value while the DOF advances and the other joints of the finger keep
/// following the coupling; when the DOF returns below the value it had at the latch, the
/// joint re-engages and follows the coupling again.
class HandState {
 public:
  HandState() = default;
  HandState(const HandModel& model, const Eigen::VectorXd& dofs);

  const Eigen::VectorXd& dofs() const { return dofs_; }
  const Eigen::VectorXd& joints() const { return joints_; }
  /// Sets one DOF (clamped to its limits) and updates its joints, honouring latches.
  void set_dof(const HandModel& model, int dof, double value);
  /// Latches joint `joint` at its current value.
  void latch(const HandModel& model, int joint);
  bool latched(int joint) const;

 private:
  Eigen::VectorXd dofs_;
  Eigen::VectorXd joints_;
  std::vector<std::optional<double>> latch_dof_value_;  ///< per joint: DOF value at the latch
};

}  // namespace primgrasp
