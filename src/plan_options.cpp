#include "plan_options.hpp"

#include <primgrasp/objects/error.hpp>
#include <utility>

#include "content_hash.hpp"

namespace primgrasp::cli {

namespace {

/// The flag that sets each PlanRequest field: validate() names the field, the CLI the flag.
const std::pair<const char*, const char*> kFlagOfField[] = {
    {"PlanRequest.top_k", "--top-k"},
    {"PlanRequest.density", "--density"},
    {"PlanRequest.mu", "--mu"},
    {"PlanRequest.threads", "--threads"},
    {"PlanRequest.grasp.max_backoffs", "--backoffs"},
};

/// The API's validate(), its messages naming the flag instead of the field.
void validate_flags(const PlanRequest& request) {
  try {
    validate(request);
  } catch (const InputError& error) {
    const std::string message = error.what();
    for (const auto& [field, flag] : kFlagOfField) {
      const std::string prefix = std::string(field) + ":";
      if (message.compare(0, prefix.size(), prefix) == 0)
        throw InputError(flag + message.substr(prefix.size() - 1));
    }
    throw;
  }
}

}  // namespace

PlanRequest plan_request(const PlanOptions& options) {
  PlanRequest request;
  const std::optional<PlanMethod> method = parse_plan_method(options.method);
  if (!method)
    throw InputError("--method: must be planner, heuristic or both, got '" + options.method + "'");
  request.method = *method;
  request.top_k = options.top_k;
  request.density = options.density;
  request.mu = options.mu;
  request.threads = options.threads;
  request.include_without_force_closure = options.all;
  request.grasp.compute_volume = !options.no_volume;
  if (options.backoffs) request.grasp.max_backoffs = *options.backoffs;
  if (options.units != "m" && options.units != "mm")
    throw InputError("--units: must be m or mm, got '" + options.units + "'");
  validate_flags(request);
  return request;
}

void add_planning_options(CLI::App* command, PlanOptions& options) {
  command->add_option("--hand", options.hand.hand, hand_argument_help());
  add_hand_source_options(command, options.hand);
  command->add_option("--method", options.method, "planner, heuristic or both (default planner)");
  command->add_option("--top-k", options.top_k, "planner grasps per object (default 10)");
  command->add_option("--density", options.density, "candidate density 1, 2 or 3 (default 2)");
  command->add_option("--mu", options.mu,
                      "friction of every contact (default: the material table)");
  command->add_option("--seed", options.seed,
                      "seed of perception's RANSAC (cloud INPUT) and of the tracker's particle "
                      "filter (--views); the planner is deterministic (default 1)");
  command->add_option("--threads", options.threads,
                      "worker threads, 0 = all cores (default 1; batch: 0)");
  command->add_option("--units", options.units, "lengths of the input: m (default) or mm");
  command->add_flag("--all", options.all, "keep grasps without force closure");
  command->add_flag("--no-volume", options.no_volume,
                    "rank by epsilon alone and skip the hull volume (reported as 0): the "
                    "fast path for a robot loop");
  command->add_option("--backoffs", options.backoffs,
                      "re-closings of a grasp without force closure, each 4 mm further back "
                      "(default 20, as GraspIt!); 0: close once, the cheapest plan");
}

nlohmann::json planning_settings(const PlanOptions& options, const HandModel& hand) {
  const PlanRequest request = plan_request(options);
  nlohmann::json settings;
  settings["primgrasp"] = PRIMGRASP_VERSION;
  settings["hand"] = hand.name();
  // The hand's files decide the result as much as its name: a changed description or URDF
  // must not reuse grasps planned with the old one.
  std::string hand_files;
  for (const auto& file : {hand.description_file(), hand.urdf_file()})
    if (!file.empty()) hand_files += file_sha256(file);
  settings["hand_file_sha256"] = sha256_hex(hand_files);
  settings["root_link"] = options.hand.root_link;
  settings["method"] = plan_method_name(request.method);
  settings["top_k"] = request.top_k;
  settings["density"] = request.density;
  settings["mu"] = request.mu ? nlohmann::json(*request.mu) : nlohmann::json(nullptr);
  settings["seed"] = options.seed;
  settings["units"] = options.units;
  settings["all"] = request.include_without_force_closure;
  settings["volume"] = request.grasp.compute_volume;
  settings["backoffs"] = request.grasp.max_backoffs;
  return settings;
}

}  // namespace primgrasp::cli
