#pragma once
/// `primgrasp plan --verify [K]`: simulation-verified selection (physics/verified_selection)
/// of each object's returned grasps on the scene that was planned (for a cloud: the primitives
/// perception found, with the table; the robot's belief, not the truth).
#include <nlohmann/json.hpp>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/physics/verified_selection.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace primgrasp::cli {

/// --verify K and --verify-samples S as a request (the robot's error: 5 mm and 2 deg; seed
/// and threads the plan's). Throws InputError naming the flag.
VerifyRequest verify_request(int candidates, int samples, std::uint64_t seed, int threads);

/// Per planned object, its selection among its returned grasps (rank order); an object without
/// grasps has no candidates.
std::vector<VerifiedSelection> verify_plans(const Scene& believed, const PlanResult& result,
                                            const HandModel& hand, const VerifyRequest& request);

/// {"rank": chosen (1-based), "samples": S, "held": [per candidate, rank order]}; null for an
/// object without grasps.
nlohmann::json verified_json(const VerifiedSelection& selection, const VerifyRequest& request);

/// "verified: rank 2 (held 3 of 3 in the planned scene; ranks 1-5 held 1 3 0 2 2)".
std::string verified_text(const VerifiedSelection& selection, const VerifyRequest& request);

}  // namespace primgrasp::cli
