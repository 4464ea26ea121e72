#include "scene_obstacles.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/json_input.hpp>
#include <primgrasp/objects/object_json.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <string>
#include <vector>

namespace primgrasp {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The finite points of a cloud entry, scaled; `where` names the entry.
std::vector<Eigen::Vector3d> cloud_points(const json& entry, const std::string& where,
                                          const fs::path& base_dir, double scale) {
  for (auto it = entry.begin(); it != entry.end(); ++it)
    if (it.key() != "name" && it.key() != "cloud")
      throw InputError(where + "." + it.key() +
                       ": unknown field of a cloud obstacle (name and cloud only)");
  const json& name = entry.at("cloud");
  if (!name.is_string() || name.get<std::string>().empty())
    throw InputError(where + ".cloud: must name a PCD or PLY file");
  const fs::path relative = name.get<std::string>();
  const fs::path file = relative.is_absolute() ? relative : base_dir / relative;
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError(where + ".cloud: " + file.string() + ": no such file");
  perception::Cloud cloud;
  try {
    cloud = perception::load_cloud(file);
  } catch (const InputError& e) {
    throw InputError(where + ".cloud: " + e.what());
  }
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : cloud.points) {
    const Eigen::Vector3d x(p.x, p.y, p.z);
    if (x.allFinite()) points.push_back(scale * x);
  }
  if (points.empty())
    throw InputError(where + ".cloud: " + file.string() + ": holds no finite point");
  return points;
}

/// The surface of a body entry (the object fields), scaled, about `spacing` apart.
std::vector<Eigen::Vector3d> body_points(const json& entry, const std::string& where,
                                         const fs::path& base_dir, double scale, double spacing) {
  Scene alone;
  alone.objects.push_back(object_from_json(entry, where, base_dir));
  return surface_points(scaled(alone, scale).objects.front(), spacing);
}

}  // namespace

std::shared_ptr<const ObservedPoints> scene_obstacles(const fs::path& file, double scale) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open for reading");
  const json scene = parse_json_input(in, file.string());
  const auto entry = scene.is_object() ? scene.find("obstacles") : scene.end();
  if (!scene.is_object() || entry == scene.end()) return nullptr;
  const std::string root = file.string() + ": obstacles";
  if (!entry->is_array()) throw InputError(root + ": must be an array of obstacles");
  // Half a voxel apart, as plan() samples the scene's other objects: every voxel a surface
  // crosses holds a sample.
  const double spacing = 0.5 * ObstacleRequest{}.resolution;
  auto observed = std::make_shared<ObservedPoints>();
  for (std::size_t i = 0; i < entry->size(); ++i) {
    const json& obstacle = (*entry)[i];
    const std::string where = root + "[" + std::to_string(i) + "]";
    if (!obstacle.is_object()) throw InputError(where + ": must be an object");
    const bool cloud = obstacle.contains("cloud");
    const bool body = obstacle.contains("primitives") || obstacle.contains("mesh");
    if (cloud == body)
      throw InputError(where + (cloud ? ": a cloud or a body (primitives, mesh), not both"
                                      : ": needs a cloud file, primitives or a mesh"));
    const std::vector<Eigen::Vector3d> points =
        cloud ? cloud_points(obstacle, where, file.parent_path(), scale)
              : body_points(obstacle, where, file.parent_path(), scale, spacing);
    observed->points.insert(observed->points.end(), points.begin(), points.end());
  }
  observed->owner.assign(observed->points.size(), -1);
  return observed;
}

}  // namespace primgrasp
