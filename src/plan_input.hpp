#pragma once
/// The input of `primgrasp plan` and `compare`: a scene file, a mesh or a point cloud, read
/// into a Scene in SI units (docs/design.md section 2: millimetres are converted here, at the
/// edge).
#include <filesystem>
#include <optional>
#include <primgrasp/objects/scene.hpp>
#include <string>
#include <vector>

namespace primgrasp::cli {

enum class InputKind { Scene, Mesh, Cloud };

struct PlanInput {
  InputKind kind = InputKind::Scene;
  Scene scene;  ///< in the input frame (the camera frame for a cloud), metres
  /// Clouds only: per scene object, the inliers of each of its primitives.
  std::vector<std::vector<int>> inliers;
  double perception_ms = 0.0;  ///< wall-clock time of perception (0 without a cloud)
  std::string reason;          ///< a cloud without objects: why perception found none
};

/// Reads `file` by its extension: .json a scene; .obj .stl .dae .gltf .glb a mesh (one
/// object, its mesh as the body, frame "object", no table); .pcd a cloud; .ply a mesh when
/// its header declares faces, else a cloud. A cloud goes through perception (the table and
/// the objects' primitives in the camera frame, seeded by `seed`, on `threads` threads).
/// `millimetres`: the file's lengths are in mm. Throws InputError "<file>: <problem>".
PlanInput load_plan_input(const std::filesystem::path& file, bool millimetres,
                          unsigned long long seed, int threads);

}  // namespace primgrasp::cli
