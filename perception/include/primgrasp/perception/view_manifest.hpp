#pragma once
/// A sequence of views: clouds in their camera frames with the camera poses in one world frame,
/// read from the manifest that `primgrasp render --views N` writes (docs/design.md 3.7):
///
///   { "frame": "camera",                      // optional: the clouds' frame, "camera" (default)
///                                             // or "scene" (points already in the world frame)
///     "views": [ { "file": "view_000.pcd",    // relative to the manifest's folder
///                  "pose": { "position": [x, y, z], "orientation": [x, y, z, w] } }, ... ] }
///
/// `pose` is the camera frame (+z forward, +x right, +y down) in the world (the rendered
/// scene's) frame, T_world_camera. Other fields (intrinsics, arc, seeds) are ignored.
#include <Eigen/Geometry>
#include <filesystem>
#include <primgrasp/perception/cloud.hpp>
#include <string>
#include <vector>

namespace primgrasp::perception {

/// An orientation quaternion is accepted when its norm is within this of 1 (it is then
/// normalised); a larger deviation means a broken file, not rounding.
inline constexpr double kUnitQuaternionTolerance = 1e-3;

/// One view: a cloud in its camera frame and where that camera was.
struct View {
  Cloud cloud;                                                       ///< camera frame, m
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  ///< camera in world
  std::filesystem::path file;  ///< the cloud's file (empty for views made in memory)
};

/// The views of a manifest and the name of its world frame.
struct ViewSequence {
  std::string frame = "world";  ///< the manifest's "world_frame" when given, else "world"
  std::vector<View> views;      ///< in the manifest's order, clouds in the camera frame
};

/// Reads the manifest and every cloud it names (PCD or PLY, see load_cloud()); clouds of a
/// "scene"-frame manifest are moved into their camera frames. The top level may also be the
/// bare list of views (camera frame). Throws InputError "<manifest>: <json path>: <problem>",
/// e.g. "views.json: views[2].pose.orientation: must be a unit quaternion [x, y, z, w] (norm
/// within 0.001 of 1), got norm 1.2", for: a missing or unparsable manifest, no views, a
/// missing/mistyped field, an unknown "frame", a position or orientation of the wrong length or
/// with non-finite numbers, a non-unit quaternion, and a cloud file that is missing or unreadable.
ViewSequence load_view_sequence(const std::filesystem::path& manifest);

/// The views of load_view_sequence().
std::vector<View> load_view_manifest(const std::filesystem::path& manifest);

/// Throws InputError "<where>: ..." unless the pose is finite with an orthonormal rotation
/// (within 1e-6) of determinant +1.
void validate_pose(const Eigen::Isometry3d& T_world_camera, const std::string& where);

}  // namespace primgrasp::perception
