// primgrasp view RESULT.json --html FILE.html: the viewer of a saved `plan --json`,
// `compare --json` or `extract --json` result.
#include <fstream>
#include <memory>
#include <primgrasp/io/plan_input.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <string>

#include "commands.hpp"
#include "view_output.hpp"

namespace primgrasp::cli {

namespace {

struct ViewCommandOptions {
  std::string result;
  std::string hand;
  ViewOptions views;
};

nlohmann::json read_result(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open for reading");
  try {
    return nlohmann::json::parse(in, nullptr, true, false);
  } catch (const nlohmann::json::exception&) {
    throw InputError(file + ": not a JSON result of plan, compare or extract");
  }
}

/// The objects as the result describes them (primitives), on the result's table: what was
/// planned for a cloud, without running perception again.
Scene scene_of_result(const nlohmann::json& result, const std::string& file) {
  Scene scene;
  scene.frame = "camera";
  if (result.contains("table") && !result.at("table").is_null()) {
    Table table;
    const auto& normal = result.at("table").at("normal");
    table.normal = {normal.at(0).get<double>(), normal.at(1).get<double>(),
                    normal.at(2).get<double>()};
    table.offset = result.at("table").at("offset").get<double>();
    scene.table = table;
  }
  for (std::size_t o = 0; o < result.at("objects").size(); ++o) {
    const auto& json = result.at("objects").at(o);
    Object object;
    object.name = json.at("name").get<std::string>();
    if (json.contains("primitives"))
      for (std::size_t p = 0; p < json.at("primitives").size(); ++p) {
        nlohmann::json primitive = json.at("primitives").at(p);
        primitive.erase("inliers");
        object.primitives.push_back(primitive_from_json(
            primitive,
            file + ": objects[" + std::to_string(o) + "].primitives[" + std::to_string(p) + "]"));
      }
    scene.objects.push_back(std::move(object));
  }
  return scene;
}

void run_view(const ViewCommandOptions& options) {
  if (!options.views.any()) throw InputError("give --html FILE.html and/or --export FILE.glb");
  const nlohmann::json result = read_result(options.result);
  if (!result.is_object() || !result.contains("objects"))
    throw InputError(options.result + ": not a JSON result of plan, compare or extract");
  ViewContent content;
  content.result = result;
  if (result.contains("input")) {  // plan and compare
    const auto& input = result.at("input");
    const std::string file = input.at("file").get<std::string>();
    if (input.at("kind") == "cloud") {
      content.scene = scene_of_result(result, options.result);
      content.cloud_file = file;
    } else {
      content.scene = load_plan_input(file, input.at("units") == "mm", 1, 1).scene;
    }
  } else if (result.contains("cloud")) {  // extract
    content.scene = scene_of_result(result, options.result);
    content.cloud_file = result.at("cloud").get<std::string>();
  } else {
    throw InputError(options.result +
                     ": names no input file (a result of --views): run plan with --html instead");
  }
  const HandModel hand =
      options.hand.empty() ? HandModel::barrett() : HandModel::load(options.hand);
  if (result.contains("hand") && result.at("hand").get<std::string>() != hand.name())
    throw InputError(options.result + ": planned with the hand " +
                     result.at("hand").get<std::string>() + ", not " + hand.name() +
                     ": give it with --hand");
  write_views(options.views, content, hand);
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto options = std::make_shared<ViewCommandOptions>();
  CLI::App* view = app.add_subcommand(
      "view", "The viewer (--html) or glTF scene (--export) of a saved plan/compare/extract JSON");
  view->add_option("result", options->result, "a result JSON (plan, compare or extract --json)")
      ->required();
  view->add_option("--hand", options->hand,
                   "the hand the result was planned with (default: the Barrett BH8-282)");
  options->views.add_to(view);
  view->callback([options] { run_view(*options); });
}

}  // namespace primgrasp::cli
