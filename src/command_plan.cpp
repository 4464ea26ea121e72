// primgrasp plan INPUT / primgrasp compare INPUT: ranked grasps per object of a scene, a mesh
// or a cloud; the thesis heuristic beside the planner.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/plan.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command_views.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "plan_input.hpp"
#include "plan_json.hpp"
#include "plan_options.hpp"

namespace primgrasp::cli {

namespace {

/// plan's and compare's flags: the planning ones, the input and the output.
struct PlanCommandOptions : PlanOptions {
  std::string input;
  std::string views;  ///< a manifest of several clouds with camera poses (particle filter)
  bool json = false;
  std::string output;
};

PlanInput read_input(const PlanCommandOptions& options) {
  if (!options.views.empty()) {
    perception::TrackerRequest request;
    request.seed = options.seed;
    request.threads = options.threads;
    PlanInput input;
    input.kind = InputKind::Cloud;
    input.scene = tracked_views_scene(options.views, request);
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
  return {clean(v.x()), clean(v.y()), clean(v.z())};
}

std::string plan_text(const PlanInput& input, const PlanResult& result, const HandModel& hand) {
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
      out << "no grasp\n";
      continue;
    }
    Table table({"rank", "method", "pregrasp", "epsilon", "volume", "approach", "position"});
    for (std::size_t g = 0; g < object.grasps.size(); ++g) {
      const PlannedGrasp& grasp = object.grasps[g];
      table.add_row({std::to_string(g + 1), grasp_method_name(grasp.method),
                     pregrasp_name(grasp.pregrasp), fixed(grasp.quality.epsilon),
                     fixed(grasp.quality.volume, 6), fixed(to_vector(grasp.approach), 3),
                     fixed(to_vector(grasp.pose.translation()), 4)});
    }
    out << table.str();
  }
  return out.str();
}

std::string compare_text(const PlanInput& input, const Comparison& comparison,
                         const HandModel& hand) {
  std::ostringstream out;
  out << "hand " << hand.name() << "; heuristic and planner, poses in the " << input.scene.frame
      << " frame (m)\n\n";
  Table table({"object", "method", "pregrasp", "epsilon", "volume", "force closure", "approach",
               "position", "planner grasps better"});
  auto row = [&](const std::string& name, const char* method,
                 const std::optional<PlannedGrasp>& grasp, const std::string& why,
                 const std::string& better) {
    if (!grasp) {
      table.add_row({name, method, "-", fixed(0.0), fixed(0.0, 6), "no", "-", why, better});
      return;
    }
    table.add_row({name, method, pregrasp_name(grasp->pregrasp), fixed(grasp->quality.epsilon),
                   fixed(grasp->quality.volume, 6), grasp->quality.force_closure ? "yes" : "no",
                   fixed(to_vector(grasp->approach), 3),
                   fixed(to_vector(grasp->pose.translation()), 4), better});
  };
  for (const ObjectComparison& object : comparison.objects) {
    row(object.name, "heuristic", object.heuristic,
        object.heuristic ? "" : "(" + object.heuristic_failure + ")",
        std::to_string(object.beat_heuristic) + " of " + std::to_string(object.planner_grasps));
    row("", "planner", object.planner_best, "(no force-closure grasp)", "");
  }
  out << table.str();
  return out.str();
}

void run(const PlanCommandOptions& options, bool comparing) {
  const PlanRequest request = plan_request(options);
  const HandModel hand = load_hand(options);
  const PlanInput input = read_input(options);
  std::string json, text;
  if (comparing) {
    const Comparison comparison = compare(input.scene, hand, request);
    json = compare_json(input, comparison, hand, options.seed).dump(2) + "\n";
    text = compare_text(input, comparison, hand);
  } else {
    const PlanResult result = plan(input.scene, hand, request);
    json = plan_json(input, result, hand, options.seed).dump(2) + "\n";
    text = plan_text(input, result, hand);
  }
  if (!options.output.empty()) write_output(options.output, json);
  if (options.json)
    write_output("-", json);
  else
    write_output("-", text);
}

void add_options(CLI::App* command, PlanCommandOptions& options) {
  command->add_option("input", options.input,
                      "a scene (.json), a mesh (.ply .obj .stl .dae .gltf .glb) or a cloud "
                      "(.pcd, or a .ply without faces)");
  command->add_option("--views", options.views,
                      "manifest (JSON) of several clouds with camera poses: track them with the "
                      "particle filter, then plan in the manifest's world frame");
  add_planning_options(command, options);
  command->add_flag("--json", options.json, "JSON on stdout instead of tables");
  command->add_option("-o,--output", options.output, "also write the JSON to this file");
}

}  // namespace

void add_plan_commands(CLI::App& app) {
  auto plan_options = std::make_shared<PlanCommandOptions>();
  CLI::App* plan_command =
      app.add_subcommand("plan", "Ranked grasps per object of a scene, a mesh or a cloud");
  add_options(plan_command, *plan_options);
  plan_command->callback([plan_options] { run(*plan_options, false); });

  auto compare_options = std::make_shared<PlanCommandOptions>();
  CLI::App* compare_command = app.add_subcommand(
      "compare", "The thesis heuristic beside the planner's best grasp, per object");
  add_options(compare_command, *compare_options);
  compare_command->callback([compare_options] { run(*compare_options, true); });
}

}  // namespace primgrasp::cli
