// primgrasp render: the virtual depth camera on a scene file, one view or an arc of views.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <primgrasp/camera/cloud_io.hpp>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/camera/view_arc.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "output.hpp"

namespace primgrasp::cli {

namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::string scene;
  std::vector<double> camera;
  std::vector<double> look_at;
  std::string output;
  std::string frame = "camera";
  std::uint64_t seed = 1;
  bool no_noise = false;
  CameraIntrinsics intrinsics;
  double min_depth = 0.3;
  double max_depth = 5.0;
  std::vector<double> table_size = {1.2, 1.0};
  int threads = 0;
  bool compressed = false;
  int views = 0;
  double arc_radius = 1.0;
  double arc_elevation_deg = 35.0;
  double arc_azimuth_deg = -90.0;
  double arc_span_deg = 90.0;
};

Eigen::Vector3d vector_of(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

nlohmann::ordered_json pose_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position", {T.translation().x(), T.translation().y(), T.translation().z()}},
          {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

std::string summary(const fs::path& file, const RenderedCloud& rendered) {
  std::size_t finite = 0;
  for (const int label : rendered.hit_object) finite += label != kHitNone;
  std::ostringstream out;
  out << "primgrasp render: wrote " << file.string() << " (" << rendered.cloud.width << " x "
      << rendered.cloud.height << ", " << finite << " points)";
  return out.str();
}

/// The flags as a RenderRequest (the camera pose is set per view); bad intrinsics are
/// reported with the flag's name.
RenderRequest render_request(const RenderOptions& options) {
  RenderRequest request;
  request.intrinsics = options.intrinsics;
  request.min_depth = options.min_depth;
  request.max_depth = options.max_depth;
  request.frame = options.frame == "scene" ? CloudFrame::Scene : CloudFrame::Camera;
  request.noise = !options.no_noise;
  request.seed = options.seed;
  request.table.length = options.table_size[0];
  request.table.width = options.table_size[1];
  request.threads = options.threads;
  try {
    validate(request.intrinsics, "intrinsics");
  } catch (const InputError& e) {
    // "intrinsics.fx: ..." -> "--fx: ...": name the option the user typed.
    throw InputError("--" + std::string(e.what()).substr(std::string("intrinsics.").size()));
  }
  return request;
}

PcdEncoding encoding_of(const RenderOptions& options) {
  return options.compressed ? PcdEncoding::BinaryCompressed : PcdEncoding::Binary;
}

/// One view from --camera, looking at `target`, into the cloud file -o.
void render_one_view(const Scene& scene, RenderRequest request, const RenderOptions& options,
                     const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  if (options.camera.empty())
    throw InputError(
        "--camera: required (x,y,z of the camera in the scene frame) unless "
        "--views N is given");
  request.T_scene_camera = look_at(vector_of(options.camera), target, up);
  const RenderedCloud rendered = render(scene, request);
  save_cloud(rendered.cloud, options.output, encoding_of(options));
  std::cerr << summary(options.output, rendered) << '\n';
}

/// Where an arc's files go: -o DIR/ (or an existing folder): DIR/view_000.pcd ... and
/// DIR/views.json; -o PREFIX: PREFIX_000.pcd ... and PREFIX.json.
struct ArcOutput {
  fs::path folder;
  fs::path manifest;
  std::string stem;  ///< of the view files: stem_000.pcd, ...
};

ArcOutput arc_output(const std::string& out) {
  ArcOutput output;
  if ((!out.empty() && out.back() == '/') || fs::is_directory(out)) {
    output.folder = fs::path(out);
    std::error_code error;
    fs::create_directories(output.folder, error);
    if (error) throw InputError("-o " + out + ": cannot create the folder: " + error.message());
    output.manifest = output.folder / "views.json";
    output.stem = "view";
  } else {
    output.folder = fs::path(out).parent_path();
    output.stem = fs::path(out).filename().string();
    output.manifest = fs::path(out + ".json");
  }
  return output;
}

/// The scene file as seen from the folder of `file` (the manifest), like the view files.
std::string scene_relative_to(const std::string& scene, const fs::path& file) {
  std::error_code error;
  const fs::path relative =
      fs::relative(fs::absolute(scene), fs::absolute(file).parent_path(), error);
  return error || relative.empty() ? scene : relative.string();
}

/// The manifest of an arc of views (load_view_sequence() reads it).
nlohmann::ordered_json arc_manifest(const RenderOptions& options, const RenderRequest& request,
                                    const ViewArc& arc, const fs::path& manifest,
                                    nlohmann::ordered_json views) {
  const CameraIntrinsics& K = request.intrinsics;
  return {{"scene", scene_relative_to(options.scene, manifest)},
          {"frame", options.frame},
          {"noise", request.noise},
          {"intrinsics",
           {{"width", K.width},
            {"height", K.height},
            {"fx", K.fx},
            {"fy", K.fy},
            {"cx", K.cx},
            {"cy", K.cy}}},
          {"arc",
           {{"target", {arc.target.x(), arc.target.y(), arc.target.z()}},
            {"radius", arc.radius},
            {"elevation_deg", options.arc_elevation_deg},
            {"azimuth_deg", options.arc_azimuth_deg},
            {"span_deg", options.arc_span_deg}}},
          {"views", std::move(views)}};
}

/// --views N cameras on an arc around `target`, each its own noise seed, and their manifest.
void render_arc(const Scene& scene, RenderRequest request, const RenderOptions& options,
                const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  if (!options.camera.empty())
    throw InputError("--camera: not with --views (the arc places the cameras)");
  ViewArc arc;
  arc.target = target;
  arc.up = up;
  arc.radius = options.arc_radius;
  arc.elevation = options.arc_elevation_deg * M_PI / 180.0;
  arc.azimuth = options.arc_azimuth_deg * M_PI / 180.0;
  arc.span = options.arc_span_deg * M_PI / 180.0;
  const std::vector<Eigen::Isometry3d> poses = view_arc_poses(arc, options.views);
  const ArcOutput output = arc_output(options.output);
  nlohmann::ordered_json views = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    std::ostringstream name_stream;
    name_stream << output.stem << '_' << std::setw(3) << std::setfill('0') << i << ".pcd";
    const std::string name = name_stream.str();
    request.T_scene_camera = poses[i];
    request.seed = options.seed + i;  // each view its own noise, reproducibly
    const RenderedCloud rendered = render(scene, request);
    save_cloud(rendered.cloud, output.folder / name, encoding_of(options));
    std::cerr << summary(output.folder / name, rendered) << '\n';
    views.push_back({{"file", name}, {"seed", request.seed}, {"pose", pose_json(poses[i])}});
  }
  const nlohmann::ordered_json json =
      arc_manifest(options, request, arc, output.manifest, std::move(views));
  write_output(output.manifest.string(), json.dump(2) + "\n");
  std::cerr << "primgrasp render: wrote " << output.manifest.string() << " (" << poses.size()
            << " views)\n";
}

void run_render(const RenderOptions& options) {
  const Scene scene = load_scene(options.scene);
  const RenderRequest request = render_request(options);
  const Eigen::Vector3d up =
      scene.table ? Eigen::Vector3d(scene.table->normal.normalized()) : Eigen::Vector3d::UnitZ();
  // Look at the given point, else at the objects' centre, else at the scene origin.
  const Eigen::Vector3d target = !options.look_at.empty()
                                     ? vector_of(options.look_at)
                                     : objects_center(scene).value_or(Eigen::Vector3d::Zero());
  if (options.views == 0)
    render_one_view(scene, request, options, target, up);
  else
    render_arc(scene, request, options, target, up);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* render_command = app.add_subcommand(
      "render",
      "Render a scene file with the virtual depth camera (Kinect-like) into PCD point clouds");
  render_command->add_option("scene", options->scene, "scene file (.json)")
      ->required()
      ->check(CLI::ExistingFile);
  render_command->add_option("--camera", options->camera, "camera position x,y,z (scene frame, m)")
      ->delimiter(',')
      ->expected(3);
  render_command
      ->add_option("--look-at", options->look_at,
                   "point x,y,z the camera looks at (default: the objects' centre)")
      ->delimiter(',')
      ->expected(3);
  render_command
      ->add_option("-o,--output", options->output,
                   "CLOUD.pcd; with --views: a folder DIR/ (DIR/view_000.pcd.., DIR/views.json) "
                   "or a PREFIX (PREFIX_000.pcd.., PREFIX.json)")
      ->required();
  render_command
      ->add_option("--frame", options->frame,
                   "camera: points in the camera frame (VIEWPOINT identity, as a sensor gives "
                   "them); scene: in the scene frame with VIEWPOINT = camera pose")
      ->check(CLI::IsMember({"camera", "scene"}))
      ->capture_default_str();
  render_command->add_option("--seed", options->seed, "noise seed")->capture_default_str();
  render_command->add_flag("--no-noise", options->no_noise, "exact depths, no sensor noise");
  render_command->add_option("--width", options->intrinsics.width, "image width (pixels)")
      ->capture_default_str();
  render_command->add_option("--height", options->intrinsics.height, "image height (pixels)")
      ->capture_default_str();
  render_command->add_option("--fx", options->intrinsics.fx, "focal length (pixels)")
      ->capture_default_str();
  render_command->add_option("--fy", options->intrinsics.fy, "focal length (pixels)")
      ->capture_default_str();
  render_command->add_option("--cx", options->intrinsics.cx, "principal point (pixels)")
      ->capture_default_str();
  render_command->add_option("--cy", options->intrinsics.cy, "principal point (pixels)")
      ->capture_default_str();
  render_command->add_option("--min-depth", options->min_depth, "nearest depth seen (m)")
      ->capture_default_str();
  render_command->add_option("--max-depth", options->max_depth, "farthest depth seen (m)")
      ->capture_default_str();
  render_command
      ->add_option("--table-size", options->table_size,
                   "table top length,width (m), centred under the objects")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  render_command->add_option("--threads", options->threads, "threads (0: all cores)")
      ->capture_default_str();
  render_command->add_flag("--compressed", options->compressed,
                           "write PCL's binary_compressed PCD (smaller) instead of binary");
  render_command
      ->add_option("--views", options->views,
                   "render N views on an arc around and above the target (see --arc-*) and "
                   "write a manifest JSON of files and camera poses")
      ->check(CLI::PositiveNumber);
  render_command
      ->add_option("--arc-radius", options->arc_radius, "arc: camera distance to the target (m)")
      ->capture_default_str();
  render_command
      ->add_option("--arc-elevation", options->arc_elevation_deg,
                   "arc: camera height angle above the table plane (deg)")
      ->capture_default_str();
  render_command
      ->add_option("--arc-azimuth", options->arc_azimuth_deg,
                   "arc: azimuth of the middle view about the table normal, from scene +x (deg; "
                   "-90: the scene's -y side)")
      ->capture_default_str();
  render_command
      ->add_option("--arc-span", options->arc_span_deg,
                   "arc: azimuth from first to last view (deg)")
      ->capture_default_str();
  render_command->callback([options] { run_render(*options); });
}

}  // namespace primgrasp::cli
