// primgrasp info SCENE.json|MESH: what primgrasp makes of the objects of a scene or a mesh
// file: their primitives, volume, centre of mass and max radius (the torque scale).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <string>

#include "commands.hpp"
#include "output.hpp"

namespace primgrasp::cli {
namespace {

struct InfoOptions {
  std::string input;
  bool json = false;
  std::string units = "m";
  std::string output;
};

std::string scientific(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4e", value);
  return buffer;
}

std::vector<double> as_vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// For the table: rounding noise (-1e-19) would print as "-0.0000".
std::vector<double> for_table(const Eigen::Vector3d& v) {
  std::vector<double> out = as_vector(v);
  for (double& x : out)
    if (std::abs(x) < 5e-9) x = 0.0;
  return out;
}

void run_info(const InfoOptions& options) {
  namespace fs = std::filesystem;
  const double unit_scale = options.units == "mm" ? 1e-3 : 1.0;
  std::string extension = fs::path(options.input).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const Scene scene = extension == ".json" ? scaled(load_scene(options.input), unit_scale)
                                           : scene_from_mesh_file(options.input, unit_scale);

  nlohmann::json out;
  out["source"] = options.input;
  out["units"] = "SI";
  out["frame"] = scene.frame;
  if (scene.table)
    out["table"] = {{"normal", as_vector(scene.table->normal)}, {"offset", scene.table->offset}};
  out["objects"] = nlohmann::json::array();
  Table objects({"object", "body", "mass [kg]", "material", "volume [m^3]", "center of mass [m]",
                 "max radius [m]"});
  Table primitives({"object", "#", "type", "parameters [m, rad]"});
  for (const Object& object : scene.objects) {
    const MassProperties mp = mass_properties(object);
    nlohmann::json jo;
    jo["name"] = object.name;
    jo["mass"] = object.mass;
    jo["material"] = material_name(object.material);
    jo["volume"] = mp.volume;
    jo["center_of_mass"] = as_vector(mp.center_of_mass);
    jo["max_radius"] = mp.max_radius;
    jo["primitives"] = nlohmann::json::array();
    for (size_t i = 0; i < object.primitives.size(); ++i) {
      jo["primitives"].push_back(primitive_to_json(object.primitives[i]));
      primitives.add_row({object.name, std::to_string(i), type_name(object.primitives[i]),
                          primitive_parameters(object.primitives[i])});
    }
    std::string body = std::to_string(object.primitives.size()) + " primitive" +
                       (object.primitives.size() == 1 ? "" : "s");
    if (object.mesh) {
      const TriangleMesh& mesh = object.mesh->mesh;
      const bool closed = is_closed(mesh);
      jo["mesh"] = {{"file", object.mesh->file.generic_string()},
                    {"vertices", mesh.vertices.size()},
                    {"triangles", mesh.triangles.size()},
                    {"closed", closed}};
      body = "mesh " + object.mesh->file.filename().string() + " (" +
             std::to_string(mesh.triangles.size()) + " triangles" + (closed ? "" : ", open") + ")";
    }
    out["objects"].push_back(jo);
    objects.add_row({object.name, body, fixed(object.mass, 3), material_name(object.material),
                     scientific(mp.volume), fixed(for_table(mp.center_of_mass), 4),
                     fixed(mp.max_radius, 4)});
  }
  std::string text;
  if (options.json || !options.output.empty()) {
    text = out.dump(2) + "\n";
  } else {
    text = objects.str();
    if (!primitives.str().empty() &&
        std::any_of(scene.objects.begin(), scene.objects.end(),
                    [](const Object& o) { return !o.primitives.empty(); }))
      text += "\n" + primitives.str();
  }
  write_output(options.output, text);
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* info = app.add_subcommand(
      "info",
      "objects of a scene (.json) or a mesh file: primitives, volume, centre of mass, "
      "max radius");
  info->add_option("input", options->input, "scene file (.json) or mesh (OBJ/STL/PLY/DAE/glTF)")
      ->required();
  info->add_flag("--json", options->json, "JSON on stdout instead of a table");
  info->add_option("--units", options->units, "length unit of the input: m (default) or mm")
      ->check(CLI::IsMember({"m", "mm"}));
  info->add_option("-o,--output", options->output, "write JSON to this file (atomically)");
  info->callback([options] { run_info(*options); });
}

}  // namespace primgrasp::cli
