#pragma once
/// The result JSON of `primgrasp plan` (design.md section 2) and of `primgrasp compare`.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/plan.hpp>

#include "plan_input.hpp"

namespace primgrasp::cli {

/// Rounding noise (|v| < 1e-12, e.g. -1e-17 for a zero) written as 0.
double clean(double value);

/// One grasp: rank, method, pregrasp, pose {position, orientation [x,y,z,w]}, approach,
/// dofs, joints, quality {epsilon, volume, force_closure}, contacts [{link, position, normal}].
nlohmann::json grasp_json(const PlannedGrasp& grasp, int rank);

/// { hand, seed, units, timing_ms {perception, planning}, table, objects [{name, primitives
/// (+ inliers for clouds), grasps}] }. With `lifts` (per object, per grasp), each grasp also
/// carries "lift": lift_json() of its physics check.
nlohmann::json plan_json(const PlanInput& input, const PlanResult& result, const HandModel& hand,
                         std::uint64_t seed,
                         const std::vector<std::vector<nlohmann::json>>* lifts = nullptr);

/// { hand, seed, units, timing_ms, objects [{name, heuristic (a grasp or null),
/// heuristic_failure, planner_best (a grasp or null), planner_grasps, beat_heuristic}] }.
nlohmann::json compare_json(const PlanInput& input, const Comparison& comparison,
                            const HandModel& hand, std::uint64_t seed);

}  // namespace primgrasp::cli
