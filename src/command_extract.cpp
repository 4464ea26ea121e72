// primgrasp extract CLOUD: perception (docs/design.md section 3) on a PCD/PLY cloud: the table
// plane and, per object, its primitives in the cloud (camera) frame.
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/perception.hpp>
#include <string>
#include <vector>

#include "command_views.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "view_output.hpp"

namespace primgrasp::cli {
namespace {

struct ExtractOptions {
  std::string cloud;
  std::string views;  ///< a manifest of several clouds with camera poses (particle filter)
  bool json = false;
  std::string output;
  std::string labels;  ///< a PCD of the input's points with a label per point
  std::vector<std::string> params;
  unsigned long long seed = 1;
  int threads = 0;
  bool seed_given = false;
  bool threads_given = false;
  ViewOptions view_output;  ///< --export, --html
};

std::vector<double> as_vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The input's points with mOSD's labels (0: no object or invalid, 1: the table, 2 + i: the
// i-th object), organized as the input; written to a temporary file, then renamed.
void write_labels(const std::string& file, const perception::Cloud& cloud,
                  const perception::PerceptionResult& result) {
  pcl::PointCloud<pcl::PointXYZL> labelled;
  pcl::copyPointCloud(cloud, labelled);
  for (auto& point : labelled) point.label = 0;
  for (int index : result.table_indices) labelled[static_cast<std::size_t>(index)].label = 1;
  for (std::size_t i = 0; i < result.objects.size(); ++i) {
    for (int index : result.objects[i].indices)
      labelled[static_cast<std::size_t>(index)].label = static_cast<std::uint32_t>(2 + i);
  }
  const std::filesystem::path target(file);
  const std::filesystem::path temporary = target.string() + ".tmp";
  bool written = false;
  try {
    written = pcl::io::savePCDFileBinaryCompressed(temporary.string(), labelled) == 0;
  } catch (const pcl::PCLException&) {
    written = false;  // PCL throws when the file cannot be opened
  }
  if (!written) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw InputError("--labels " + file + ": cannot write the file");
  }
  std::error_code error;
  std::filesystem::rename(temporary, target, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw InputError("--labels " + file + ": cannot write (" + error.message() + ")");
  }
}

void run_extract(const ExtractOptions& options) {
  perception::PerceptionRequest request;
  for (const auto& param : options.params) perception::set_param(request, param);
  if (options.seed_given) request.seed = options.seed;
  if (options.threads_given) {
    if (options.threads < 0) {
      throw InputError("--threads: must not be negative (0 = all cores), got " +
                       std::to_string(options.threads));
    }
    request.threads = options.threads;
  }
  const perception::Cloud cloud = perception::load_cloud(options.cloud);
  const perception::PerceptionResult result = perception::extract(cloud, request);
  if (!options.labels.empty()) write_labels(options.labels, cloud, result);

  nlohmann::json out;
  out["cloud"] = options.cloud;
  out["seed"] = request.seed;
  out["units"] = "SI";
  out["frame"] = "camera";
  out["timing_ms"] = {{"perception", result.times.total}};
  if (result.table) {
    const Eigen::Quaterniond q(result.T_camera_table.linear());
    out["table"] = {{"normal", as_vector(result.table->normal)},
                    {"offset", result.table->offset},
                    {"points", result.table_indices.size()},
                    {"pose",
                     {{"position", as_vector(result.T_camera_table.translation())},
                      {"orientation", {q.x(), q.y(), q.z(), q.w()}}}}};
  } else {
    out["table"] = nullptr;
  }
  if (!result.reason.empty()) out["reason"] = result.reason;
  out["objects"] = nlohmann::json::array();
  Table table({"object", "points", "#", "type", "inliers", "parameters [m, rad]"});
  for (std::size_t i = 0; i < result.objects.size(); ++i) {
    const auto& object = result.objects[i];
    const std::string name = "object_" + std::to_string(i);
    nlohmann::json jo;
    jo["name"] = name;
    jo["points"] = object.indices.size();
    jo["primitives"] = nlohmann::json::array();
    for (std::size_t k = 0; k < object.primitives.size(); ++k) {
      const auto& detected = object.primitives[k];
      nlohmann::json jp = primitive_to_json(detected.primitive);
      jp["inliers"] = detected.inliers;
      jo["primitives"].push_back(jp);
      table.add_row({name, std::to_string(object.indices.size()), std::to_string(k),
                     type_name(detected.primitive), std::to_string(detected.inliers),
                     primitive_parameters(detected.primitive)});
    }
    if (object.primitives.empty()) {
      table.add_row({name, std::to_string(object.indices.size()), "-", "none", "0", ""});
    }
    out["objects"].push_back(jo);
  }
  std::string text;
  if (options.json || !options.output.empty()) {
    text = out.dump(2) + "\n";
  } else {
    if (result.table) {
      text = "table: normal " + fixed(as_vector(result.table->normal), 4) + " offset " +
             fixed(result.table->offset, 4) + " (" + std::to_string(result.table_indices.size()) +
             " points)\n";
    } else {
      text = "table: none\n";
    }
    if (!result.objects.empty()) text += "\n" + table.str();
  }
  if (!result.reason.empty()) std::cerr << "primgrasp extract: " << result.reason << '\n';
  if (options.view_output.any()) {
    ViewContent view{perception::to_scene(result).scene, std::filesystem::path(options.cloud), out};
    write_views(options.view_output, view, HandModel::barrett());
  }
  write_output(options.output, text);
}

// `extract --views MANIFEST`: the particle filter over the views, results in the manifest's
// world frame.
void run_extract_views(const ExtractOptions& options) {
  if (!options.params.empty())
    throw InputError("--param: not used with --views (the tracker has its own defaults)");
  if (!options.labels.empty()) throw InputError("--labels: not used with --views (one cloud only)");
  perception::TrackerRequest request;
  if (options.seed_given) request.seed = options.seed;
  if (options.threads_given) {
    if (options.threads < 0)
      throw InputError("--threads: must be >= 0 (0 = all cores), got " +
                       std::to_string(options.threads));
    request.threads = options.threads;
  }
  const perception::TrackingResult result = perception::track_views(options.views, request);
  const bool as_json = options.json || !options.output.empty();
  write_output(options.output, as_json ? tracking_result_json(result, request).dump(2) + "\n"
                                       : tracking_result_table(result));
}

}  // namespace

void add_extract_command(CLI::App& app) {
  auto options = std::make_shared<ExtractOptions>();
  CLI::App* extract = app.add_subcommand(
      "extract", "table plane, object clusters and their shape primitives of a cloud (.pcd/.ply)");
  CLI::Option* cloud =
      extract->add_option("cloud", options->cloud, "point cloud (.pcd or .ply, camera frame)");
  CLI::Option* views = extract->add_option(
      "--views", options->views,
      "manifest (JSON) of several clouds with camera poses: track them with the particle filter");
  cloud->excludes(views);
  views->excludes(cloud);
  extract->add_flag("--json", options->json, "JSON on stdout instead of a table");
  options->view_output.add_to(extract);
  extract->add_option("-o,--output", options->output, "write JSON to this file (atomically)");
  extract->add_option("--labels", options->labels,
                      "write the cloud's points with a label each (0 none, 1 table, 2 + i "
                      "object i) to this PCD");
  extract->add_option("--param", options->params,
                      "perception parameter name=value (repeatable), e.g. inlier_distance=0.004");
  CLI::Option* seed = extract->add_option("--seed", options->seed, "RANSAC seed (default 1)");
  CLI::Option* threads =
      extract->add_option("--threads", options->threads, "worker threads (0 = all cores)");
  extract->callback([options, seed, threads] {
    options->seed_given = seed->count() > 0;
    options->threads_given = threads->count() > 0;
    if (!options->views.empty()) return run_extract_views(*options);
    if (options->cloud.empty()) throw InputError("extract: give a CLOUD or --views MANIFEST");
    run_extract(*options);
  });
}

}  // namespace primgrasp::cli
