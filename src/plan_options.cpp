#include "plan_options.hpp"

#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <sstream>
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
    {"PlanRequest.robustness.samples", "--robust"},
};

/// "MM,DEG" as metres and radians: two finite numbers >= 0.
std::pair<double, double> parse_pose_sigma(const std::string& text) {
  const std::string usage =
      "--pose-sigma: must be MM,DEG (two numbers >= 0, e.g. 5,2), got '" + text + "'";
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw InputError(usage);
  double values[2];
  const std::string parts[2] = {text.substr(0, comma), text.substr(comma + 1)};
  for (int i = 0; i < 2; ++i) {
    std::size_t used = 0;
    try {
      values[i] = std::stod(parts[i], &used);
    } catch (const std::exception&) {
      throw InputError(usage);
    }
    if (used != parts[i].size() || parts[i].empty()) throw InputError(usage);
    if (!(std::isfinite(values[i]) && values[i] >= 0.0))
      throw InputError(std::string("--pose-sigma: ") + (i == 0 ? "MM" : "DEG") +
                       " must be finite and >= 0, got " + format_number(values[i]));
  }
  return {values[0] * 1e-3, values[1] * M_PI / 180.0};
}

/// --robust and --pose-sigma into request.robustness (its seed: --seed).
void set_robustness(const PlanOptions& options, PlanRequest& request) {
  if (!options.pose_sigma.empty() && !options.robust)
    throw InputError("--pose-sigma: needs --robust (the spread of the robust ranking)");
  if (!options.robust) return;
  RobustnessRequest& robust = request.robustness;
  robust.enabled = true;
  robust.samples = *options.robust;
  robust.seed = options.seed;
  if (options.pose_sigma.empty()) return;
  const auto [position, angle] = parse_pose_sigma(options.pose_sigma);
  robust.spread_from_fit = false;  // set by hand: also for a cloud
  robust.position_sigma = Eigen::Vector3d::Constant(position);
  robust.angle_sigma = angle;
}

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

double table_clearance_from_mm(double mm) {
  if (!(std::isfinite(mm) && mm >= 0.0))
    throw InputError("--table-clearance: must be a length in mm >= 0, got " + format_number(mm));
  return mm * 1e-3;
}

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
  set_robustness(options, request);
  if (options.table_clearance_mm)
    request.table_clearance = table_clearance_from_mm(*options.table_clearance_mm);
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
  command
      ->add_option("--robust", options.robust,
                   "rank by robustness: re-execute the grasps that can reach the top k on N "
                   "perturbed models (default N 16) and report p_force_closure and epsilon_q25")
      ->expected(0, 1)
      ->default_str("16");
  command->add_option("--pose-sigma", options.pose_sigma,
                      "with --robust: the perturbations' spread MM,DEG, standard deviation per "
                      "axis of position and of rotation (default: with --views the particle "
                      "filter's particles, a cloud's fit residuals, else 5,2: a robot's "
                      "positioning error)");
  command->add_option("--table-clearance", options.table_clearance_mm,
                      "MM: the clearance from the table the planner's grasps keep, approach and "
                      "closing, so a robot's positioning error does not put the hand on it "
                      "(default 0: the table itself, as GraspIt!)");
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
  // Only when set: the settings (and database keys) of a plan without it stay as they were.
  if (request.table_clearance > 0.0) settings["table_clearance_m"] = request.table_clearance;
  // Only with --robust: a nominal plan's settings (and database keys) stay as they were.
  if (request.robustness.enabled) {
    const RobustnessRequest& robust = request.robustness;
    settings["robust"] = {{"samples", robust.samples},
                          {"position_sigma_m", robust.position_sigma.x()},
                          {"angle_sigma_rad", robust.angle_sigma},
                          {"quantile", robust.quantile},
                          {"pool", robust.pool},
                          {"max_failed", robust.max_failed},
                          {"min_p_force_closure", robust.min_p_force_closure},
                          {"stop_error", robust.stop_error},
                          {"table_margin_m", robust.table_margin}};
  }
  return settings;
}

}  // namespace primgrasp::cli
