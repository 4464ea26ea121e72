#pragma once
/// The "obstacles" entry of a scene file: bodies and clouds every object's plan avoids (a shelf
/// board, a wall, a scan of what stands around), as observed points owned by no object.
#include <filesystem>
#include <memory>
#include <primgrasp/planner/obstacle_cloud.hpp>

namespace primgrasp {

/// The obstacles of the scene file `file` (already read by load_scene, so it exists and parses),
/// lengths multiplied by `scale` as the scene's are: each entry is either an object's body (the
/// object fields: name, primitives and/or a mesh; sampled on its surface at half the default
/// ObstacleRequest::resolution) or `{ "name": ..., "cloud": "scan.pcd" }` (a PCD or PLY of points
/// in the scene's frame, relative to the scene file). Every point's owner is -1: an obstacle of
/// every object. Null when the file has no "obstacles" entry. Throws InputError "<file>:
/// obstacles[i]...: <problem>" (not an array, an entry with neither a cloud nor a body, a cloud
/// file that cannot be read or holds no finite point, the object fields' own errors).
std::shared_ptr<const ObservedPoints> scene_obstacles(const std::filesystem::path& file,
                                                      double scale);

}  // namespace primgrasp
