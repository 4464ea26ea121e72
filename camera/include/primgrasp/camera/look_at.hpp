#pragma once
/// Camera poses that look at a point.
#include <Eigen/Geometry>

namespace primgrasp {

/// The pose T_scene_camera of a camera at `camera_position` whose optical axis (+z) points at
/// `target`, with `up` (scene frame) pointing up in the image (image -y, so the camera's +y is
/// the component of -up perpendicular to the view; +x = z x up, "right"). When the view is
/// (nearly) parallel to `up`, e.g. a top view, the scene +y (or else +x) stands in for `up`.
/// Throws InputError when target equals camera_position or any input is not finite or `up`
/// is zero.
Eigen::Isometry3d look_at(const Eigen::Vector3d& camera_position, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace primgrasp
