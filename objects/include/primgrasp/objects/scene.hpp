#pragma once
/// The scene file (docs/design.md section 2): a table and objects, read and written as JSON.
#include <array>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <primgrasp/objects/object.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace primgrasp {

/// The table plane n . x + d = 0 with n unit, pointing up (away from the table).
struct Table {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
};

/// The frames a scene's poses may be in: "table" (z up, the table top at z = 0: the example
/// scenes), "camera" (a depth cloud's: +z forward, +x right, +y down), "object" (a mesh alone)
/// and "world" (a tracked sequence of views: the frame its camera poses are in).
inline constexpr std::array<std::string_view, 4> kSceneFrames = {"table", "camera", "object",
                                                                 "world"};

/// Whether `frame` is one of kSceneFrames.
bool is_scene_frame(std::string_view frame);

struct Scene {
  std::string frame = "table";  ///< the frame every pose is in: one of kSceneFrames
  std::optional<Table> table;
  std::vector<Object> objects;
};

/// Reads a scene file, loading the meshes it names (relative to the file). Throws InputError
/// "<file>: <json path>: <problem>" on any bad field (missing, mistyped, non-finite, rule),
/// e.g. "scene.json: objects[0].primitives[1].radius: must be positive, got -0.02".
/// Directions (axes, normals) and quaternions need only be non-zero: they are normalised when
/// their norm is off by more than 1e-12 (and kept bit for bit otherwise, so a written scene
/// reads back exactly). Unknown fields of objects and primitives are errors (typos); unknown
/// top-level fields are ignored (a result file can be read as a scene).
Scene load_scene(const std::filesystem::path& file);

/// The scene as the JSON of the scene file (mesh bodies by file name, pose and scale).
nlohmann::json scene_to_json(const Scene& scene);

/// Parses scene JSON; `source` names the input in messages, `base_dir` resolves mesh files.
Scene scene_from_json(const nlohmann::json& json, const std::string& source,
                      const std::filesystem::path& base_dir);

/// Writes scene_to_json through a temporary file renamed into place. Throws InputError when
/// scene.frame is not one of kSceneFrames (load_scene would refuse the file).
void save_scene(const Scene& scene, const std::filesystem::path& file);

/// A mesh file as a scene: one object named after the file's stem, the mesh (scaled by
/// `scale`, e.g. 0.001 for millimetres) as its body, no primitives, frame "object", no table.
/// Throws InputError as load_mesh does.
Scene scene_from_mesh_file(const std::filesystem::path& file, double scale = 1.0);

/// The scene with every length multiplied by `factor` (the CLI's `--units mm` gives 0.001):
/// primitives, centres of mass, the table offset, and mesh bodies (their vertices, pose
/// translation and scale). Masses and angles are unchanged.
Scene scaled(const Scene& scene, double factor);

/// One primitive as scene-file JSON, and back (throws InputError naming `where`).
nlohmann::json primitive_to_json(const Primitive& primitive);
Primitive primitive_from_json(const nlohmann::json& json, const std::string& where);

}  // namespace primgrasp
