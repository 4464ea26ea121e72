// primgrasp trial TRUTH.json: the thesis's robot experiment (Table 5.2) in simulation, per
// object of a true scene: camera, perception, heuristic and planner, the robot's positioning
// error, and the lift-and-shake check on the true object.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/io/plan_json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/verified_selection.hpp>
#include <primgrasp/trial/run_trials.hpp>
#include <primgrasp/trial/truth_scene.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output.hpp"
#include "plan_lift.hpp"
#include "plan_options.hpp"
#include "plan_verify.hpp"
#include "solver_options.hpp"
#include "view_output.hpp"

namespace primgrasp::cli {

namespace {

struct TrialOptions {
  std::string truth;
  int trials = 3;
  std::string position_error = "5,2";  ///< MM,DEG
  std::string hand;                    ///< description or URDF; empty = the Barrett hand
  std::optional<double> mu;
  /// --table-clearance MM: the planner's clearance from the table; nullopt: TrialRequest's.
  std::optional<double> table_clearance_mm;
  /// --stall-torque NM: the physics check's load stall (LiftRequest::stall_torque); nullopt: off.
  std::optional<double> stall_torque;
  unsigned long long seed = 1;
  int threads = 1;
  std::optional<int> robust;  ///< --robust [N]: the planner ranks robustly on N models
  std::optional<int> verify;  ///< --verify [K]: verified selection among the planner's top K
  int verify_samples = VerifyRequest{}.samples;
  /// The physics check's solver (the settle before the camera keeps its own).
  SolverOptions solver;
  bool json = false;
  std::string output;
  ViewOptions view_output;  ///< --export, --html: the executed grasps on the true scene
};

std::string number(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

/// "MM,DEG", both finite and >= 0.
trial::PositioningError parse_position_error(const std::string& text) {
  const std::string rule =
      "--position-error: must be MM,DEG (two numbers >= 0), got '" + text + "'";
  std::istringstream in(text);
  double mm = 0, deg = 0;
  char comma = 0;
  if (!(in >> mm >> comma >> deg) || comma != ',' || !(in >> std::ws).eof() || !std::isfinite(mm) ||
      !std::isfinite(deg) || mm < 0 || deg < 0)
    throw InputError(rule);
  return {mm * 1e-3, deg * M_PI / 180.0};
}

trial::TrialRequest trial_request(const TrialOptions& options) {
  trial::TrialRequest request;
  if (options.trials < 1)
    throw InputError("--trials: must be >= 1, got " + std::to_string(options.trials));
  request.trials = options.trials;
  if (options.threads < 0)
    throw InputError("--threads: must be >= 0 (0 = all cores), got " +
                     std::to_string(options.threads));
  request.threads = options.threads;
  if (options.mu && !(std::isfinite(*options.mu) && *options.mu > 0.0))
    throw InputError("--mu: must be a positive friction coefficient, got " + number(*options.mu));
  request.plan.mu = options.mu;
  if (options.table_clearance_mm)
    request.plan.table_clearance = table_clearance_from_mm(*options.table_clearance_mm);
  if (options.stall_torque &&
      !(std::isfinite(*options.stall_torque) && *options.stall_torque > 0.0))
    throw InputError("--stall-torque: must be a torque in N m > 0, got " +
                     number(*options.stall_torque));
  request.lift.stall_torque = options.stall_torque;
  // Only the checks: the settle before the camera keeps its solver, so every solver setting
  // sees the same clouds and grasps and their verdicts can be compared one by one.
  request.lift = options.solver.applied_to(request.lift);
  request.seed = options.seed;
  request.positioning_error = parse_position_error(options.position_error);
  if (options.verify) {
    // The robot assumes its own error is the trial's; the seed is set per trial.
    request.verify = verify_request(*options.verify, options.verify_samples, options.seed, 1);
    request.verify->positioning_error = request.positioning_error;
    request.verify->lift = options.solver.applied_to(request.verify->lift);
  }
  if (options.robust) {
    if (*options.robust < 1)
      throw InputError("--robust: must be >= 1, got " + std::to_string(*options.robust));
    // The planner's spread is the trial's own positioning error: per axis a third of its
    // square, so the error's RMS length and angle are the trial's.
    RobustnessRequest& robust = request.plan.robustness;
    robust.enabled = true;
    robust.samples = *options.robust;
    robust.seed = options.seed;
    robust.position_sigma =
        Eigen::Vector3d::Constant(request.positioning_error.distance / std::sqrt(3.0));
    robust.angle_sigma = request.positioning_error.angle / std::sqrt(3.0);
    robust.spread_from_fit = false;
  }
  return request;
}

std::vector<double> to_vector(const Eigen::Vector3d& v) {
  return {json_number(v.x()), json_number(v.y()), json_number(v.z())};
}

nlohmann::json pose_json(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  return {{"position", to_vector(pose.translation())},
          {"orientation",
           {json_number(q.x()), json_number(q.y()), json_number(q.z()), json_number(q.w())}}};
}

nlohmann::json method_json(const trial::TrialGrasp& grasp, const std::string& object,
                           const HandModel& hand) {
  if (!grasp.planned) return {{"grasp", nullptr}, {"failure", grasp.failure}};
  return {{"grasp", grasp_json(*grasp.planned, object, 1, hand)},
          {"executed_pose", pose_json(grasp.executed->pose)},
          {"executed_approach", to_vector(grasp.executed->approach)},
          {"lift", lift_json(*grasp.lift)}};
}

nlohmann::json run_json(const trial::TrialRun& run, const std::string& object,
                        const HandModel& hand, bool verify) {
  nlohmann::json primitives = nlohmann::json::array();
  for (std::size_t p = 0; p < run.primitives.size(); ++p) {
    nlohmann::json primitive = primitive_to_json(run.primitives[p]);
    primitive["inliers"] = run.inliers[p];
    primitives.push_back(primitive);
  }
  nlohmann::json out = {
      {"trial", run.trial + 1},
      {"cloud_seed", run.cloud_seed},
      {"perception_seed", run.perception_seed},
      {"camera", pose_json(run.T_truth_camera)},
      {"cloud_points", run.cloud_points},
      {"settled", {{"moved_m", run.settle_moved}, {"turned_rad", run.settle_turned}}},
      {"perceived_parts", run.perceived_parts},
      {"primitives", primitives},
      {"heuristic", method_json(run.heuristic, object, hand)},
      {"planner", method_json(run.planner, object, hand)}};
  if (!run.perception_failure.empty()) out["perception_failure"] = run.perception_failure;
  if (verify) {
    out["planner_verify"] = method_json(run.verified, object, hand);
    out["planner_verify"]["rank"] = run.verified_rank + 1;
    out["planner_verify"]["candidates_held"] = run.verified_held;
  }
  return out;
}

/// The trial's methods, in the table's order.
enum class Method { Heuristic, Planner, Verified };

const trial::TrialGrasp& method_grasp(const trial::TrialRun& run, Method method) {
  return method == Method::Heuristic ? run.heuristic
         : method == Method::Planner ? run.planner
                                     : run.verified;
}

/// The pre-grasps one method used over the trials, each once, in the order first used.
std::vector<std::string> pregrasps_used(const trial::ObjectTrials& object, Method method) {
  std::vector<std::string> used;
  for (const trial::TrialRun& run : object.runs) {
    const trial::TrialGrasp& g = method_grasp(run, method);
    if (!g.planned) continue;
    const std::string name = pregrasp_name(g.planned->pregrasp);
    if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
  }
  return used;
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out.empty() ? "-" : out;
}

/// `solver_given`: the physics solver was set from the command line; its settings then go in
/// the JSON ("solver"), which is otherwise what it was.
nlohmann::json trials_json(const trial::TrialResult& result, const trial::TrialRequest& request,
                           const HandModel& hand, bool solver_given) {
  const bool verify = request.verify.has_value();
  nlohmann::json objects = nlohmann::json::array();
  for (const trial::ObjectTrials& object : result.objects) {
    nlohmann::json runs = nlohmann::json::array();
    for (const trial::TrialRun& run : object.runs)
      runs.push_back(run_json(run, object.name, hand, verify));
    nlohmann::json held = {{"heuristic", object.held_heuristic}, {"planner", object.held_planner}};
    nlohmann::json pregrasps = {{"heuristic", pregrasps_used(object, Method::Heuristic)},
                                {"planner", pregrasps_used(object, Method::Planner)}};
    if (verify) {
      held["planner_verify"] = object.held_verified;
      pregrasps["planner_verify"] = pregrasps_used(object, Method::Verified);
    }
    objects.push_back({{"name", object.name},
                       {"primitives_found", object.primitives_found},
                       {"trials", object.runs.size()},
                       {"held", held},
                       {"pregrasps", pregrasps},
                       {"runs", runs}});
  }
  nlohmann::json out = {{"hand", hand.name()},
                        {"seed", request.seed},
                        {"units", "SI"},
                        {"trials", request.trials},
                        {"position_error",
                         {{"distance", request.positioning_error.distance},
                          {"angle", request.positioning_error.angle}}},
                        {"table_clearance", request.plan.table_clearance},
                        {"objects", objects}};
  if (request.lift.stall_torque) out["stall_torque"] = *request.lift.stall_torque;
  if (solver_given) out["solver"] = solver_json(request.lift);
  if (verify)
    out["verify"] = {{"candidates", request.verify->candidates},
                     {"samples", request.verify->samples}};
  return out;
}

/// Why one method's trial failed: the physics stage, or why there was no grasp.
std::string outcome(const trial::TrialGrasp& g) {
  if (!g.planned) return g.failure;
  if (g.held()) return "held";
  return "dropped at " + lift_stage_name(g.lift->stage) + " (slip " + fixed(g.lift->slip_m, 3) +
         " m)";
}

std::string trials_text(const trial::TrialResult& result, const trial::TrialRequest& request,
                        const HandModel& hand) {
  std::ostringstream out;
  out << "hand " << hand.name() << "; " << request.trials << " trial(s) per object, positioning "
      << "error " << number(request.positioning_error.distance * 1e3) << " mm and "
      << number(request.positioning_error.angle * 180.0 / M_PI) << " deg, seed " << request.seed
      << "\n\n";
  // The planner+verify columns only with --verify: without it the table is what it was.
  const bool verify = request.verify.has_value();
  std::vector<std::string> header = {"object", "found primitives", "trials", "held: heuristic",
                                     "held: planner"};
  if (verify) header.push_back("held: planner+verify");
  header.insert(header.end(), {"heuristic pre-grasp", "planner pre-grasp"});
  if (verify) header.push_back("planner+verify pre-grasp");
  Table table(header);
  int heuristic = 0, planner = 0, verified = 0, trials = 0;
  for (const trial::ObjectTrials& object : result.objects) {
    std::vector<std::string> row = {
        object.name, joined(object.primitives_found), std::to_string(object.runs.size()),
        std::to_string(object.held_heuristic), std::to_string(object.held_planner)};
    if (verify) row.push_back(std::to_string(object.held_verified));
    row.insert(row.end(), {joined(pregrasps_used(object, Method::Heuristic)),
                           joined(pregrasps_used(object, Method::Planner))});
    if (verify) row.push_back(joined(pregrasps_used(object, Method::Verified)));
    table.add_row(row);
    heuristic += object.held_heuristic;
    planner += object.held_planner;
    verified += object.held_verified;
    trials += static_cast<int>(object.runs.size());
  }
  std::vector<std::string> total = {"all", "", std::to_string(trials), std::to_string(heuristic),
                                    std::to_string(planner)};
  if (verify) total.push_back(std::to_string(verified));
  total.resize(header.size());
  table.add_row(total);
  out << table.str();
  Table failures({"object", "trial", "method", "outcome"});
  bool any = false;
  std::vector<std::pair<const char*, Method>> methods = {{"heuristic", Method::Heuristic},
                                                         {"planner", Method::Planner}};
  if (verify) methods.emplace_back("planner+verify", Method::Verified);
  for (const trial::ObjectTrials& object : result.objects)
    for (const trial::TrialRun& run : object.runs)
      for (const auto& [name, method] : methods) {
        const trial::TrialGrasp& grasp = method_grasp(run, method);
        if (!grasp.held()) {
          std::string text = outcome(grasp);
          if (method == Method::Verified && grasp.planned)
            text += "; rank " + std::to_string(run.verified_rank + 1);
          failures.add_row({object.name, std::to_string(run.trial + 1), name, text});
          any = true;
        }
      }
  if (any) out << "\nnot held:\n" << failures.str();
  return out.str();
}

/// What --export and --html draw of a trial: the true scene and, per object, every trial's
/// executed grasp of each method (rank 2k+1 the heuristic's, 2k+2 the planner's of trial k+1),
/// with its physics outcome.
nlohmann::json executed_grasps_json(const trial::TrialResult& result, const HandModel& hand) {
  nlohmann::json objects = nlohmann::json::array();
  for (const trial::ObjectTrials& object : result.objects) {
    nlohmann::json grasps = nlohmann::json::array();
    for (const trial::TrialRun& run : object.runs) {
      int rank = 2 * run.trial + 1;
      for (const trial::TrialGrasp* grasp : {&run.heuristic, &run.planner}) {
        if (grasp->executed) {
          nlohmann::json drawn = grasp_json(*grasp->executed, object.name, rank, hand);
          if (grasp->lift) drawn["lift"] = lift_json(*grasp->lift);
          grasps.push_back(drawn);
        }
        ++rank;
      }
    }
    objects.push_back({{"name", object.name}, {"grasps", grasps}});
  }
  return {{"hand", hand.name()}, {"objects", objects}};
}

void run(const TrialOptions& options) {
  const trial::TrialRequest request = trial_request(options);
  const HandModel hand =
      options.hand.empty() ? HandModel::barrett() : HandModel::load(options.hand);
  const Scene truth = trial::load_truth_scene(options.truth);
  if (!truth.table) throw InputError(options.truth + ": a truth scene needs a table");
  if (truth.objects.empty()) throw InputError(options.truth + ": has no objects");
  const trial::TrialResult result = trial::run_trials(truth, hand, request);
  std::cerr << "primgrasp: " << options.truth << ": " << result.objects.size() << " object(s) x "
            << request.trials << " trial(s) in " << fixed(result.wall_ms / 1e3, 1) << " s\n";
  const std::string json = trials_json(result, request, hand, options.solver.any()).dump(2) + "\n";
  write_views(options.view_output, {truth, std::nullopt, executed_grasps_json(result, hand)}, hand);
  if (!options.output.empty()) write_output(options.output, json);
  write_output("-", options.json ? json : trials_text(result, request, hand));
}

}  // namespace

void add_trial_command(CLI::App& app) {
  auto options = std::make_shared<TrialOptions>();
  CLI::App* command = app.add_subcommand(
      "trial",
      "The thesis's robot experiment in simulation: per object of a true scene, camera, "
      "perception, heuristic and planner, positioning error, lift-and-shake on the true object");
  command->add_option("truth", options->truth, "scene file (.json) with the true objects")
      ->required();
  command->add_option("--trials", options->trials, "trials per object (default 3)");
  command->add_option("--position-error", options->position_error,
                      "the robot's positioning error MM,DEG (default 5,2): a translation and a "
                      "rotation of that size in random directions, per trial and method");
  command->add_option("--hand", options->hand,
                      "hand description (.hand.json) or URDF; default: the Barrett BH8-282");
  command->add_option("--mu", options->mu,
                      "friction of every contact, planning and physics (default: the material "
                      "table)");
  command->add_option("--table-clearance", options->table_clearance_mm,
                      "MM: the clearance from the table the planner's grasps keep, so the "
                      "robot's positioning error does not put the hand on it (default " +
                          number(trial::TrialRequest{}.plan.table_clearance * 1e3) +
                          "; 0: plan against the table itself)");
  command->add_option("--stall-torque", options->stall_torque,
                      "N M: the physics check's fingers also stall once the object loads a "
                      "finger's first joint with more than this for 20 ms (default: off, the "
                      "lag alone stalls them; physics/README.md, \"Closing\")");
  command->add_option("--seed", options->seed, "seed of every randomised step (default 1)");
  command->add_option("--threads", options->threads,
                      "worker threads over trials, 0 = all cores (default 1); the result is the "
                      "same at any count");
  command
      ->add_option("--robust", options->robust,
                   "the planner ranks by robustness on N perturbed models (default N 16) "
                   "spread like --position-error")
      ->expected(0, 1)
      ->default_str("16");
  command
      ->add_option("--verify", options->verify,
                   "simulation-verified selection, a third column: the planner's top K grasps "
                   "(default K 5) are checked in physics on the PERCEIVED scene under sampled "
                   "positioning errors of --position-error, and the one held most often is "
                   "executed (ties: the planner's rank)")
      ->expected(0, 1)
      ->default_str("5");
  command->add_option("--verify-samples", options->verify_samples,
                      "positioning errors sampled per candidate by --verify (default 3)");
  options->solver.add_to(command);
  command->add_flag("--json", options->json, "JSON on stdout instead of tables");
  command->add_option("-o,--output", options->output, "also write the JSON to this file");
  options->view_output.add_to(command);
  command->callback([options] { run(*options); });
}

}  // namespace primgrasp::cli
