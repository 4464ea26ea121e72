#pragma once
// The parallel-jaw gripper (hands/gripper/), the planner tests' hand other than the Barrett:
// one DOF, its opening, closing towards its lower limit, and one pre-grasp, pinch.
#include <primgrasp/hands/hand_model.hpp>

#include "support/test_data.hpp"

namespace primgrasp::testing {

inline const HandModel& gripper() {
  static const HandModel hand =
      HandModel::load(source_dir() / "hands" / "gripper" / "parallel_jaw.hand.json");
  return hand;
}

}  // namespace primgrasp::testing
