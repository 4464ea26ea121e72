#pragma once
/// `primgrasp plan --lift`: every returned grasp checked in physics (the lift-and-shake of
/// primgrasp::physics) on the true scene, and its outcome as JSON.
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/io/plan_input.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace primgrasp::cli {

/// Per planned object, per grasp, its lift result.
using LiftResults = std::vector<std::vector<LiftResult>>;

/// The scene the grasps are checked on: `truth_file` (a scene or a mesh, in the input's frame)
/// when given, else the input's own scene. Throws InputError "--lift: ..." for a cloud input
/// without a truth file and "--truth: ..." for a truth that is a cloud.
Scene lift_truth(const PlanInput& input, const std::string& truth_file, bool millimetres);

/// Checks every grasp of `result` on `truth`: a planned object is the truth object of the same
/// index when the input is the truth, else the truth object whose centre of mass is nearest the
/// planned object's. Each check is `lift` with its object set.
LiftResults lift_checks(const Scene& truth, bool truth_is_input, const PlanInput& input,
                        const PlanResult& result, const HandModel& hand, const LiftRequest& lift,
                        int threads);

/// {"held", "stage", "slip_m", "slip_rad", "simulated_time", "contacts": [{link, position,
/// normal, force}]}.
nlohmann::json lift_json(const LiftResult& lift);

}  // namespace primgrasp::cli
