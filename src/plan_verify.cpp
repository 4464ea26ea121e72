#include "plan_verify.hpp"

#include <primgrasp/objects/error.hpp>

namespace primgrasp::cli {

VerifyRequest verify_request(int candidates, int samples, std::uint64_t seed, int threads) {
  if (candidates < 1) throw InputError("--verify: must be >= 1, got " + std::to_string(candidates));
  if (samples < 1)
    throw InputError("--verify-samples: must be >= 1, got " + std::to_string(samples));
  VerifyRequest request;
  request.candidates = candidates;
  request.samples = samples;
  request.seed = seed;
  request.threads = threads;
  return request;
}

std::vector<VerifiedSelection> verify_plans(const Scene& believed, const PlanResult& result,
                                            const HandModel& hand, const VerifyRequest& request) {
  std::vector<VerifiedSelection> selections;
  for (std::size_t o = 0; o < result.objects.size(); ++o) {
    VerifyRequest object_request = request;
    object_request.lift.object = o;
    selections.push_back(select_verified(believed, hand, result.objects[o].grasps, object_request));
  }
  return selections;
}

nlohmann::json verified_json(const VerifiedSelection& selection, const VerifyRequest& request) {
  if (selection.candidates.empty()) return nullptr;
  std::vector<int> held;
  for (const VerifiedCandidate& c : selection.candidates) held.push_back(c.held);
  return {{"rank", selection.chosen + 1}, {"samples", request.samples}, {"held", held}};
}

std::string verified_text(const VerifiedSelection& selection, const VerifyRequest& request) {
  if (selection.candidates.empty()) return "verified: no grasp to check";
  std::string out = "verified: rank " + std::to_string(selection.chosen + 1) + " (held " +
                    std::to_string(selection.candidates[selection.chosen].held) + " of " +
                    std::to_string(request.samples) + " in the planned scene; ranks 1-" +
                    std::to_string(selection.candidates.size()) + " held";
  for (const VerifiedCandidate& c : selection.candidates) out += " " + std::to_string(c.held);
  return out + ")";
}

}  // namespace primgrasp::cli
