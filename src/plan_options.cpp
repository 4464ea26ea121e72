#include "plan_options.hpp"

#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <sstream>

#include "content_hash.hpp"

namespace primgrasp::cli {

namespace {

std::string number(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

}  // namespace

void add_planning_options(CLI::App* command, PlanOptions& options) {
  command->add_option("--hand", options.hand,
                      "hand description (.hand.json) or URDF; default: the Barrett BH8-282");
  command->add_option("--method", options.method, "planner, heuristic or both (default planner)");
  command->add_option("--top-k", options.top_k, "planner grasps per object (default 10)");
  command->add_option("--density", options.density, "candidate density 1, 2 or 3 (default 2)");
  command->add_option("--mu", options.mu,
                      "friction of every contact (default: the material table)");
  command->add_option("--seed", options.seed, "seed of every randomised step (default 1)");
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

PlanRequest plan_request(const PlanOptions& options) {
  PlanRequest request;
  const std::optional<PlanMethod> method = parse_plan_method(options.method);
  if (!method)
    throw InputError("--method: must be planner, heuristic or both, got '" + options.method + "'");
  request.method = *method;
  if (options.top_k < 1)
    throw InputError("--top-k: must be >= 1, got " + std::to_string(options.top_k));
  request.top_k = options.top_k;
  if (options.density < 1 || options.density > 3)
    throw InputError("--density: must be 1, 2 or 3, got " + std::to_string(options.density));
  request.density = options.density;
  if (options.mu && !(std::isfinite(*options.mu) && *options.mu > 0.0))
    throw InputError("--mu: must be a positive friction coefficient, got " + number(*options.mu));
  request.mu = options.mu;
  if (options.threads < 0)
    throw InputError("--threads: must be >= 0 (0 = all cores), got " +
                     std::to_string(options.threads));
  request.threads = options.threads;
  request.seed = options.seed;
  request.include_without_force_closure = options.all;
  request.grasp.compute_volume = !options.no_volume;
  if (options.backoffs) {
    if (*options.backoffs < 0)
      throw InputError("--backoffs: must be >= 0, got " + std::to_string(*options.backoffs));
    request.grasp.max_backoffs = *options.backoffs;
  }
  if (options.units != "m" && options.units != "mm")
    throw InputError("--units: must be m or mm, got '" + options.units + "'");
  return request;
}

HandModel load_hand(const PlanOptions& options) {
  return options.hand.empty() ? HandModel::barrett() : HandModel::load(options.hand);
}

nlohmann::json planning_settings(const PlanOptions& options, const HandModel& hand) {
  const PlanRequest request = plan_request(options);
  nlohmann::json settings;
  settings["primgrasp"] = PRIMGRASP_VERSION;
  settings["hand"] = hand.name();
  // The hand's file decides the result as much as its name: a changed description or URDF
  // must not reuse grasps planned with the old one.
  settings["hand_file_sha256"] = options.hand.empty() ? "" : file_sha256(options.hand);
  settings["method"] = plan_method_name(request.method);
  settings["top_k"] = request.top_k;
  settings["density"] = request.density;
  settings["mu"] = request.mu ? nlohmann::json(*request.mu) : nlohmann::json(nullptr);
  settings["seed"] = request.seed;
  settings["units"] = options.units;
  settings["all"] = request.include_without_force_closure;
  settings["volume"] = request.grasp.compute_volume;
  settings["backoffs"] = request.grasp.max_backoffs;
  return settings;
}

}  // namespace primgrasp::cli
