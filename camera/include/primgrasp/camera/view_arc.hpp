#pragma once
/// Several camera poses on an arc around and above a point of the table, for multi-view
/// perception (the particle filter) and `primgrasp render --views N`.
#include <Eigen/Geometry>
#include <vector>

namespace primgrasp {

/// Camera positions target + radius * (cos(e) cos(a) x + cos(e) sin(a) y + sin(e) up) with
/// elevation e and azimuths a evenly spread over [azimuth - span/2, azimuth + span/2]
/// (one view: a = azimuth). x, y, up: a right-handed frame with `up` the table normal
/// (x = scene x projected on the table, or scene y when x is parallel to up).
/// With the defaults the cameras stand 1 m from the target, 35 deg above the table, spread
/// over 90 deg around the scene's -y side (azimuth -90 deg), looking at the target.
struct ViewArc {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< scene frame, looked at
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();     ///< scene frame, the table normal
  double radius = 1.0;                               ///< m, > 0, camera to target
  double elevation = 0.6108652381980153;             ///< rad (35 deg), in (-pi/2, pi/2)
  double azimuth = -1.5707963267948966;              ///< rad (-90 deg), middle of the arc
  double span = 1.5707963267948966;                  ///< rad (90 deg), >= 0, first to last
};

/// `count` poses T_scene_camera (look_at the target with `up`). Throws InputError when count
/// < 1 or a field breaks its rule.
std::vector<Eigen::Isometry3d> view_arc_poses(const ViewArc& arc, int count);

}  // namespace primgrasp
