#include <algorithm>
#include <cctype>
#include <chrono>
#include <fstream>
#include <primgrasp/io/plan_input.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/perception.hpp>
#include <sstream>

#include "observed_points.hpp"
#include "scene_obstacles.hpp"

namespace primgrasp {

namespace {

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// True when a PLY header declares at least one face (a mesh, not a cloud).
bool ply_has_faces(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open for reading");
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0)
    throw InputError(file.string() + ": not a PLY file (no 'ply' magic line)");
  while (std::getline(in, line)) {
    if (line.rfind("end_header", 0) == 0) return false;
    std::istringstream words(line);
    std::string keyword, element;
    long long count = 0;
    if (words >> keyword >> element >> count && keyword == "element" && element == "face")
      return count > 0;
  }
  throw InputError(file.string() + ": PLY header has no end_header");
}

PlanInput from_cloud_file(const std::filesystem::path& file, bool millimetres,
                          unsigned long long seed, int threads) {
  perception::Cloud cloud = perception::load_cloud(file);
  if (millimetres) {
    for (auto& p : cloud.points) p.x *= 1e-3f, p.y *= 1e-3f, p.z *= 1e-3f;
    cloud.sensor_origin_.head<3>() *= 1e-3f;
  }
  return plan_input_from_cloud(cloud, seed, threads);
}

}  // namespace

PlanInput plan_input_from_cloud(const perception::Cloud& cloud, unsigned long long seed,
                                int threads) {
  perception::PerceptionRequest request;
  request.seed = seed;
  request.threads = threads;
  const auto start = std::chrono::steady_clock::now();
  const perception::PerceptionResult result = perception::extract(cloud, request);
  PlanInput input;
  input.kind = InputKind::Cloud;
  input.perception_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  perception::PerceivedScene perceived = perception::to_scene(result);
  input.scene = std::move(perceived.scene);
  input.reason = result.reason;
  for (const std::size_t index : perceived.detected_object) {
    std::vector<int> inliers;
    for (const auto& detected : result.objects[index].primitives)
      inliers.push_back(detected.inliers);
    input.inliers.push_back(std::move(inliers));
  }
  input.observed = observed_points(cloud, result, perceived);
  return input;
}

namespace {

PlanInput read_plan_input(const std::filesystem::path& file, bool millimetres,
                          unsigned long long seed, int threads) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file.string() + ": no such file");
  const std::string ext = lower_extension(file);
  const double scale = millimetres ? 1e-3 : 1.0;
  if (ext == ".json") {
    PlanInput input;
    input.scene = scaled(load_scene(file), scale);
    input.observed = scene_obstacles(file, scale);
    return input;
  }
  const bool mesh = ext == ".obj" || ext == ".stl" || ext == ".dae" || ext == ".gltf" ||
                    ext == ".glb" || (ext == ".ply" && ply_has_faces(file));
  if (mesh) {
    PlanInput input;
    input.kind = InputKind::Mesh;
    input.scene = scene_from_mesh_file(file, scale);
    return input;
  }
  if (ext == ".pcd" || ext == ".ply") return from_cloud_file(file, millimetres, seed, threads);
  throw InputError(file.string() +
                   ": unknown input type (expected a scene .json, a mesh .ply/.obj/.stl/.dae/"
                   ".gltf/.glb or a cloud .pcd/.ply)");
}

}  // namespace

PlanInput load_plan_input(const std::filesystem::path& file, bool millimetres,
                          unsigned long long seed, int threads) {
  PlanInput input = read_plan_input(file, millimetres, seed, threads);
  input.file = file;
  input.millimetres = millimetres;
  return input;
}

}  // namespace primgrasp
