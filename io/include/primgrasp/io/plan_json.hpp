#pragma once
/// The result JSONs of a plan (`primgrasp plan --json`, the Python module's to_json()) and of a
/// comparison (`primgrasp compare --json`). The formats are docs/ (the result JSON); every pose
/// is in the frame the JSON names ("frame": the scene's, or "camera": +z forward, +x right,
/// +y down, as the sensor and PCL).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/io/plan_input.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace primgrasp {

/// Rounding noise (|v| < 1e-12, e.g. -1e-17 for a zero) written as 0.
double json_number(double value);

/// The stable id of a grasp: "<object name>/<rank>" (rank from 1), e.g. "bottle/1".
std::string grasp_id(const std::string& object_name, int rank);

/// Why `plan` has no grasp, in words: its planner_failure, its heuristic_failure, or both
/// ("planner: ...; heuristic: ..."); empty when it has a grasp.
std::string no_grasp_reason(const ObjectPlan& plan);

/// One grasp: id, rank, method, pregrasp, pose (the palm) {position, orientation [x,y,z,w]},
/// tcp_pose and flange_pose (the palm pose times the hand's T_palm_tcp, T_palm_flange),
/// approach, approach_travel, dofs, joints, quality {epsilon, volume, force_closure}, contacts
/// [{link, position, normal}], and clearance_m (how near the hand came to the observed points)
/// when there was an obstacle.
nlohmann::json grasp_json(const PlannedGrasp& grasp, const std::string& object_name, int rank,
                          const HandModel& hand);

/// { hand, flange_link, seed, units, frame, timing_ms {perception, planning}, table, objects
/// [{name, primitives (+ inliers for clouds), grasps, no_grasp_reason}] }. With `lifts` (per
/// object, per grasp), each grasp also carries "lift": its physics check's outcome.
nlohmann::json plan_json(const PlanInput& input, const PlanResult& result, const HandModel& hand,
                         std::uint64_t seed,
                         const std::vector<std::vector<nlohmann::json>>* lifts = nullptr);

/// { hand, flange_link, seed, units, frame, timing_ms, objects [{name, heuristic (a grasp or null),
/// heuristic_failure, planner_best (a grasp or null), planner_grasps, beat_heuristic}] }.
nlohmann::json compare_json(const PlanInput& input, const Comparison& comparison,
                            const HandModel& hand, std::uint64_t seed);

}  // namespace primgrasp
