#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/seed_mix.hpp>
#include <primgrasp/physics/verified_selection.hpp>
#include <sstream>
#include <string>

namespace primgrasp {

namespace {

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) {
    std::ostringstream message;
    message << "VerifyRequest." << field << ": must be " << rule << ", got " << value;
    throw InputError(message.str());
  }
}

/// Every candidate under every sample's error, candidate-major: the check list of
/// check_grasps().
std::vector<PlannedGrasp> perturbed_candidates(const std::vector<PlannedGrasp>& ranked,
                                               std::size_t candidates,
                                               const VerifyRequest& request) {
  std::vector<PlannedGrasp> checks;
  checks.reserve(candidates * static_cast<std::size_t>(request.samples));
  for (std::size_t k = 0; k < candidates; ++k)
    for (int s = 0; s < request.samples; ++s)
      checks.push_back(with_sampled_positioning_error(
          ranked[k], request.positioning_error,
          mix_seed(mix_seed(request.seed) ^ static_cast<std::uint64_t>(s))));
  return checks;
}

}  // namespace

void validate(const VerifyRequest& r) {
  require(r.candidates >= 1, "candidates", ">= 1", r.candidates);
  require(r.samples >= 1, "samples", ">= 1", r.samples);
  require(r.threads >= 0, "threads", ">= 0 (0: all cores)", r.threads);
  require(std::isfinite(r.positioning_error.distance) && r.positioning_error.distance >= 0,
          "positioning_error.distance", ">= 0", r.positioning_error.distance);
  require(std::isfinite(r.positioning_error.angle) && r.positioning_error.angle >= 0,
          "positioning_error.angle", ">= 0", r.positioning_error.angle);
  validate(r.lift);
}

VerifiedSelection select_verified(const Scene& believed, const HandModel& hand,
                                  const std::vector<PlannedGrasp>& ranked,
                                  const VerifyRequest& request) {
  validate(request);
  const std::size_t n = std::min(ranked.size(), static_cast<std::size_t>(request.candidates));
  const std::size_t samples = static_cast<std::size_t>(request.samples);
  const std::vector<LiftResult> lifts = check_grasps(
      believed, hand, perturbed_candidates(ranked, n, request), request.lift, request.threads);

  VerifiedSelection selection;
  for (std::size_t k = 0; k < n; ++k) {
    VerifiedCandidate candidate;
    candidate.rank = k;
    candidate.lifts.assign(lifts.begin() + static_cast<long>(k * samples),
                           lifts.begin() + static_cast<long>((k + 1) * samples));
    for (const LiftResult& lift : candidate.lifts) candidate.held += lift.held ? 1 : 0;
    // Strictly more: among equals the planner's rank decides.
    if (candidate.held > (k == 0 ? -1 : selection.candidates[selection.chosen].held))
      selection.chosen = k;
    selection.candidates.push_back(std::move(candidate));
  }
  return selection;
}

}  // namespace primgrasp
