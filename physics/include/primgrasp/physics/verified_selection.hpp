#pragma once
/// Simulation-verified selection: a robot with a simulator checks its best candidate grasps in
/// physics before it executes one. Each of the planner's top grasps is executed in the
/// lift-and-shake check on the scene the robot BELIEVES (the primitives perception found, with
/// the table; never the truth, which it does not know) under a few sampled positioning errors,
/// and the grasp held most often is chosen (ties: the planner's rank).
///
/// The planner's ranking (epsilon, then volume) stays what it is; this is a step after it.
#include <cstddef>
#include <cstdint>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/physics/positioning_error.hpp>
#include <primgrasp/planner/plan.hpp>
#include <vector>

namespace primgrasp {

/// Options of select_verified(). Lengths in metres, angles in radians.
struct VerifyRequest {
  /// The first this many grasps of the ranked list are checked, >= 1 (fewer when the list is
  /// shorter). Cost: candidates x samples lift checks (each 0.2-1 s of CPU for the Barrett).
  int candidates = 5;
  /// Positioning errors sampled per candidate, >= 1. Every candidate is checked under the
  /// same errors (sample s moves every candidate by the same offset in its palm's place), so
  /// the comparison between candidates is not muddied by luck of the draw.
  int samples = 3;
  /// The error each sample applies, in a seeded random direction: the robot's own accuracy
  /// (default 5 mm and 2 deg, the thesis robot's).
  PositioningError positioning_error;
  std::uint64_t seed = 1;  ///< the samples' directions derive from this
  /// The physics check's options; `object` names the grasped object of the believed scene.
  LiftRequest lift;
  int threads = 1;  ///< workers over the candidates x samples checks, >= 0 (0: all cores)
};

/// Throws InputError naming the field ("VerifyRequest.candidates: must be >= 1, got 0").
void validate(const VerifyRequest& request);

/// One checked candidate.
struct VerifiedCandidate {
  std::size_t rank = 0;  ///< its index in the ranked list given (0: the planner's best)
  int held = 0;          ///< samples in which the physics check held it
  /// One per sample, in sample order.
  std::vector<LiftResult> lifts;
};

struct VerifiedSelection {
  /// Index in the ranked list of the grasp chosen: the candidate held in the most samples,
  /// the lowest rank among equals (0 when none held in any). Meaningless when `candidates`
  /// is empty (no grasp was given).
  std::size_t chosen = 0;
  std::vector<VerifiedCandidate> candidates;  ///< in rank order
};

/// Checks the first request.candidates grasps of `ranked` (best first, planned for
/// believed.objects[request.lift.object] with `hand`) under request.samples sampled
/// positioning errors each, in parallel, and chooses one. Deterministic: the same at any
/// thread count. Throws InputError for a bad request or what check_grasp() refuses.
VerifiedSelection select_verified(const Scene& believed, const HandModel& hand,
                                  const std::vector<PlannedGrasp>& ranked,
                                  const VerifyRequest& request = {});

}  // namespace primgrasp
