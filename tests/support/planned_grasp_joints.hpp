#pragma once
// The full joint vector of a grasp plan() reports, for the tests that pose the hand there.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/plan.hpp>

namespace primgrasp::testing {

/// The full joint vector of a reported grasp, rebuilt from its joints by URDF name.
inline Eigen::VectorXd joints_of(const PlannedGrasp& grasp, const HandModel& hand) {
  Eigen::VectorXd dofs(static_cast<Eigen::Index>(hand.dofs().size()));
  for (const auto& [name, value] : grasp.dofs) dofs[*hand.dof_index(name)] = value;
  Eigen::VectorXd joints = hand.joint_values(dofs);
  for (const auto& [name, value] : grasp.joints) {
    const auto j = hand.joint_index(name);
    EXPECT_TRUE(j.has_value()) << name;
    if (j) joints[*j] = value;
  }
  return joints;
}

}  // namespace primgrasp::testing
