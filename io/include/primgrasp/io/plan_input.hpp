#pragma once
/// The input of a plan (`primgrasp plan`, `compare`, the Python module's plan()): a scene file, a
/// mesh or a point cloud, read into a Scene in SI units (docs/design.md section 2: millimetres are
/// converted here, at the edge).
#include <filesystem>
#include <memory>
#include <optional>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <string>
#include <vector>

namespace primgrasp {

enum class InputKind { Scene, Mesh, Cloud };

struct PlanInput {
  InputKind kind = InputKind::Scene;
  std::filesystem::path file;  ///< the file read (empty for tracked views)
  bool millimetres = false;    ///< its lengths were in mm
  Scene scene;                 ///< in the input frame (the camera frame for a cloud), metres
  /// Clouds only: per scene object, the inliers of each of its primitives.
  std::vector<std::vector<int>> inliers;
  /// Clouds: every object cluster's points (input frame), owned by their scene object (-1: a
  /// cluster without primitives). Scene files: the points of their "obstacles" entry, owned by
  /// no object (-1). Null for a mesh and for a scene file without obstacles.
  std::shared_ptr<const ObservedPoints> observed;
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

/// A cloud (camera frame, metres) through perception with the default PerceptionRequest,
/// seeded by `seed`, on `threads` threads: the table and the objects' primitives.
PlanInput plan_input_from_cloud(const perception::Cloud& cloud, unsigned long long seed,
                                int threads);

}  // namespace primgrasp
