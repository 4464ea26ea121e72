// primgrasp plan INPUT / primgrasp compare INPUT: ranked grasps per object of a scene, a mesh
// or a cloud; the thesis heuristic beside the planner.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/io/moveit_grasp.hpp>
#include <primgrasp/io/plan_input.hpp>
#include <primgrasp/io/plan_json.hpp>
#include <primgrasp/io/view_points.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/plan.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "command_views.hpp"
#include "commands.hpp"
#include "grasp_text.hpp"
#include "hand_option.hpp"
#include "output.hpp"
#include "plan_lift.hpp"
#include "plan_options.hpp"
#include "plan_verify.hpp"
#include "solver_options.hpp"
#include "view_output.hpp"

namespace primgrasp::cli {

namespace {

/// plan's and compare's flags: the planning ones, the input, the output, the checks.
struct PlanCommandOptions : PlanOptions {
  std::string input;
  std::string views;  ///< a manifest of several clouds with camera poses (particle filter)
  bool json = false;
  std::string format;  ///< text, json or moveit; empty: json with --json, else text
  std::string output;
  bool no_cloud_obstacles = false;  ///< plan a cloud against its primitives and the table alone
  bool lift = false;                ///< check every returned grasp in physics (plan only)
  std::string truth;                ///< the true scene or mesh for --lift (required for a cloud)
  std::optional<int> verify;        ///< --verify [K]: verified selection among the top K (plan)
  int verify_samples = VerifyRequest{}.samples;
  SolverOptions solver;     ///< the physics solver of --lift and --verify (plan)
  ViewOptions view_output;  ///< --export, --html
};

/// The input of plan or compare. With --views and --robust (without --pose-sigma, which sets
/// the spread by hand), the filter's particles become request's perturbed models.
PlanInput read_input(const PlanCommandOptions& options, PlanRequest& request_out) {
  if (!options.views.empty()) {
    perception::TrackerRequest request;
    request.seed = options.seed;
    request.threads = options.threads;
    PlanInput input;
    input.kind = InputKind::Cloud;
    const perception::ViewSequence sequence = perception::load_view_sequence(options.views);
    TrackedScene tracked = tracked_views_scene(sequence, request);
    input.scene = std::move(tracked.scene);
    if (request_out.robustness.enabled && options.pose_sigma.empty())
      request_out.robustness.particles = std::move(tracked.particles);
    // The views' points, as the filter weighed them, are what the camera saw: the obstacle.
    input.observed = observed_points_of_views(sequence.views, input.scene);
    std::cerr << "primgrasp: " << options.views << ": tracking found " << input.scene.objects.size()
              << " object(s)\n";
    return input;
  }
  if (options.input.empty()) throw InputError("give an INPUT or --views MANIFEST");
  PlanInput input =
      load_plan_input(options.input, options.units == "mm", options.seed, options.threads);
  if (input.kind == InputKind::Mesh)
    std::cerr << "primgrasp: " << options.input
              << ": a mesh alone: candidates from the box of its principal axes\n";
  if (input.kind == InputKind::Cloud)
    std::cerr << "primgrasp: " << options.input << ": perception found "
              << input.scene.objects.size() << " object(s) in " << fixed(input.perception_ms, 1)
              << " ms" << (input.reason.empty() ? "" : " (" + input.reason + ")") << '\n';
  return input;
}

std::vector<double> to_vector(const Eigen::Vector3d& v) {
  return {json_number(v.x()), json_number(v.y()), json_number(v.z())};
}

/// The p_force_closure and epsilon_q25 cells of a grasp ("-" for one not re-executed).
std::vector<std::string> robustness_cells(const std::optional<GraspRobustness>& robustness) {
  if (!robustness) return {"-", "-"};
  return {fixed(robustness->p_force_closure, 3), epsilon_text(robustness->epsilon_q25)};
}

std::string plan_text(const PlanInput& input, const PlanResult& result, const HandModel& hand,
                      const LiftResults* lifts) {
  std::ostringstream out;
  out << "hand " << hand.name() << "; poses of the palm in the " << input.scene.frame
      << " frame (m)\n";
  for (const ObjectPlan& object : result.objects) {
    out << '\n'
        << object.name << ": " << object.candidates << " candidates, " << object.executed
        << " executed, " << object.closings << " closings, " << object.force_closure
        << " with force closure, " << fixed(object.planning_ms, 1) << " ms\n";
    if (!object.heuristic_failure.empty())
      out << "heuristic: no grasp: " << object.heuristic_failure << '\n';
    if (object.grasps.empty()) {
      out << "no grasp: " << no_grasp_reason(object) << '\n';
      continue;
    }
    std::vector<std::string> header{"rank",   "method",   "pregrasp",   "epsilon",
                                    "volume", "approach", "roll (deg)", "position"};
    const bool robust = object.grasps.front().robustness.has_value();
    if (robust) header.insert(header.begin() + 5, {"p_force_closure", "epsilon_q25"});
    if (lifts) header.insert(header.end(), {"lift", "slip (m)"});
    Table table(header);
    const std::size_t o = std::size_t(&object - result.objects.data());
    for (std::size_t g = 0; g < object.grasps.size(); ++g) {
      const PlannedGrasp& grasp = object.grasps[g];
      std::vector<std::string> row{std::to_string(g + 1),
                                   grasp_method_name(grasp.method),
                                   pregrasp_name(grasp.pregrasp),
                                   epsilon_text(grasp.quality.epsilon),
                                   volume_text(grasp.quality.volume),
                                   fixed(to_vector(grasp.approach), 3),
                                   roll_text(grasp.pose, input.scene.table),
                                   fixed(to_vector(grasp.pose.translation()), 4)};
      if (robust) {
        const std::vector<std::string> cells = robustness_cells(grasp.robustness);
        row.insert(row.begin() + 5, cells.begin(), cells.end());
      }
      if (lifts) {
        const LiftResult& lift = (*lifts)[o][g];
        row.insert(row.end(), {lift_stage_name(lift.stage), fixed(lift.slip_m, 4)});
      }
      table.add_row(row);
    }
    out << table.str();
  }
  return out.str();
}

std::string compare_text(const PlanInput& input, const Comparison& comparison,
                         const HandModel& hand, bool robust) {
  std::ostringstream out;
  out << "hand " << hand.name() << "; heuristic and planner, poses in the " << input.scene.frame
      << " frame (m)\n\n";
  std::vector<std::string> header{
      "object",        "method",   "pregrasp",   "epsilon",  "volume",
      "force closure", "approach", "roll (deg)", "position", "planner grasps better"};
  // With --robust the robust scores follow force closure.
  const auto robust_at = header.begin() + 6;
  if (robust) header.insert(robust_at, {"p_force_closure", "epsilon_q25"});
  Table table(header);
  auto row = [&](const std::string& name, const char* method,
                 const std::optional<PlannedGrasp>& grasp, const std::string& why,
                 const std::string& better) {
    std::vector<std::string> cells;
    if (!grasp) {
      cells = {name, method, "-", "-", "-", "no", "-", "-", why, better};
    } else {
      cells = {name,
               method,
               pregrasp_name(grasp->pregrasp),
               epsilon_text(grasp->quality.epsilon),
               volume_text(grasp->quality.volume),
               grasp->quality.force_closure ? "yes" : "no",
               fixed(to_vector(grasp->approach), 3),
               roll_text(grasp->pose, input.scene.table),
               fixed(to_vector(grasp->pose.translation()), 4),
               better};
    }
    if (robust) {
      const std::vector<std::string> scores =
          robustness_cells(grasp ? grasp->robustness : std::nullopt);
      cells.insert(cells.begin() + 6, scores.begin(), scores.end());
    }
    table.add_row(cells);
  };
  for (const ObjectComparison& object : comparison.objects) {
    row(object.name, "heuristic", object.heuristic,
        object.heuristic ? "" : "(" + object.heuristic_failure + ")",
        std::to_string(object.beat_heuristic) + " of " + std::to_string(object.planner_grasps));
    row("", "planner", object.planner_best,
        "(" + (object.planner_failure.empty() ? "no force-closure grasp" : object.planner_failure) +
            ")",
        "");
  }
  out << table.str();
  return out.str();
}

/// The output format: --format, else json with --json, else text.
std::string output_format(const PlanCommandOptions& options, bool comparing) {
  const std::string format =
      options.format.empty() ? (options.json ? "json" : "text") : options.format;
  if (format != "text" && format != "json" && format != "moveit")
    throw InputError("--format: must be text, json or moveit, got '" + format + "'");
  if (options.json && format != "json") throw InputError("--json: contradicts --format " + format);
  if (comparing && format == "moveit")
    throw InputError("--format moveit: only plan writes MoveIt grasps, not compare");
  return format;
}

void run(const PlanCommandOptions& options, bool comparing) {
  const std::string format = output_format(options, comparing);
  PlanRequest request = plan_request(options);
  if (!options.truth.empty() && !options.lift) throw InputError("--truth: only with --lift");
  if (options.solver.any() && !options.lift && !options.verify)
    throw InputError(
        "--solver-iterations, --solver-residual, --time-step: only with --lift or "
        "--verify");
  // Checked before the plan's work, like the truth.
  const LiftRequest lift = options.solver.applied_to(LiftRequest{});
  std::optional<VerifyRequest> verify;
  if (options.verify) {
    verify = verify_request(*options.verify, options.verify_samples, options.seed, options.threads);
    verify->lift = options.solver.applied_to(verify->lift);
  }
  const HandModel hand = load_hand(options.hand);
  const PlanInput input = read_input(options, request);
  // A cloud's obstacle is what the camera saw; its neighbours' primitives are only a rough
  // model of the same points, so --no-cloud-obstacles leaves no obstacle at all.
  if (input.kind == InputKind::Cloud && options.no_cloud_obstacles)
    request.neighbours_as_obstacles = false;
  else
    request.observed = input.observed;
  std::string json, text;
  nlohmann::json result_json;  // plan's or compare's, drawn by --export and --html
  if (comparing) {
    const Comparison comparison = compare(input.scene, hand, request);
    result_json = compare_json(input, comparison, hand, options.seed);
    json = result_json.dump(2) + "\n";
    text = compare_text(input, comparison, hand, request.robustness.enabled);
  } else {
    // The truth is read (and a missing one reported) before the plan's work.
    const std::optional<Scene> truth =
        options.lift ? std::optional<Scene>(lift_truth(input, options.truth, options.units == "mm"))
                     : std::nullopt;
    const PlanResult result = plan(input.scene, hand, request);
    std::optional<LiftResults> lifts;
    std::vector<std::vector<nlohmann::json>> lift_jsons;
    if (truth) {
      lifts =
          lift_checks(*truth, options.truth.empty(), input, result, hand, lift, options.threads);
      for (const auto& object : *lifts) {
        lift_jsons.emplace_back();
        for (const LiftResult& lift : object) lift_jsons.back().push_back(lift_json(lift));
      }
    }
    result_json = plan_json(input, result, hand, options.seed, lifts ? &lift_jsons : nullptr);
    std::vector<VerifiedSelection> verified;
    if (verify) {
      verified = verify_plans(input.scene, result, hand, *verify);
      for (std::size_t o = 0; o < verified.size(); ++o)
        result_json["objects"][o]["verified"] = verified_json(verified[o], *verify);
    }
    if (format == "moveit") {
      MoveItGraspRequest moveit;
      moveit.approach_distance = request.standoff;
      json = moveit_grasps(result, input.scene, hand, moveit).dump(2) + "\n";
    } else {
      json = result_json.dump(2) + "\n";
    }
    text = plan_text(input, result, hand, lifts ? &*lifts : nullptr);
    if (verify) {
      text += '\n';
      for (std::size_t o = 0; o < verified.size(); ++o)
        text += result.objects[o].name + ": " + verified_text(verified[o], *verify) + '\n';
    }
  }
  ViewContent view{input.scene, std::nullopt, result_json};
  if (input.kind == InputKind::Cloud && !input.file.empty()) view.cloud_file = input.file;
  write_views(options.view_output, view, hand);
  if (!options.output.empty()) write_output(options.output, json);
  write_output("-", format == "text" ? text : json);
}

void add_options(CLI::App* command, PlanCommandOptions& options, bool planning) {
  command->add_option("input", options.input,
                      "a scene (.json), a mesh (.ply .obj .stl .dae .gltf .glb) or a cloud "
                      "(.pcd, or a .ply without faces)");
  command->add_option("--views", options.views,
                      "manifest (JSON) of several clouds with camera poses: track them with the "
                      "particle filter, then plan in the manifest's world frame");
  add_planning_options(command, options);
  command->add_flag("--json", options.json, "JSON on stdout instead of tables (--format json)");
  command->add_option("--format", options.format,
                      "text (default), json, or moveit (plan only: a JSON array of "
                      "moveit_msgs/Grasp, docs/moveit.md); -o writes the JSON of the format");
  command->add_option("-o,--output", options.output, "also write the JSON to this file");
  command->add_flag("--no-cloud-obstacles", options.no_cloud_obstacles,
                    "a cloud or --views: plan against the primitives and the table alone, not "
                    "against the observed points they do not explain nor the other objects");
  options.view_output.add_to(command);
  if (!planning) return;
  command->add_flag("--lift", options.lift,
                    "check every returned grasp in physics (Bullet lift and shake on the true "
                    "object): its outcome in the table and the JSON");
  command->add_option("--truth", options.truth,
                      "the true scene or mesh for --lift, in the input's frame (required when "
                      "the input is a cloud; default: the input scene)");
  command
      ->add_option("--verify", options.verify,
                   "simulation-verified selection: check the top K grasps (default K 5) in "
                   "physics on the planned scene (a cloud: the perceived primitives) under "
                   "sampled 5 mm / 2 deg positioning errors, and name the one held most often "
                   "(ties: the rank); the ranking itself is unchanged")
      ->expected(0, 1)
      ->default_str("5");
  command->add_option("--verify-samples", options.verify_samples,
                      "positioning errors sampled per grasp by --verify (default 3)");
  options.solver.add_to(command);
}

}  // namespace

void add_plan_commands(CLI::App& app) {
  auto plan_options = std::make_shared<PlanCommandOptions>();
  CLI::App* plan_command =
      app.add_subcommand("plan", "Ranked grasps per object of a scene, a mesh or a cloud");
  add_options(plan_command, *plan_options, true);
  plan_command->callback([plan_options] { run(*plan_options, false); });

  auto compare_options = std::make_shared<PlanCommandOptions>();
  CLI::App* compare_command = app.add_subcommand(
      "compare", "The thesis heuristic beside the planner's best grasp, per object");
  add_options(compare_command, *compare_options, false);
  compare_command->callback([compare_options] { run(*compare_options, true); });
}

}  // namespace primgrasp::cli
