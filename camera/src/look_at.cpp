#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>

namespace primgrasp {

Eigen::Isometry3d look_at(const Eigen::Vector3d& camera_position, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up) {
  if (!camera_position.allFinite())
    throw InputError("look_at: camera position must be finite, got " +
                     format_vector(camera_position));
  if (!target.allFinite())
    throw InputError("look_at: target must be finite, got " + format_vector(target));
  if (!up.allFinite() || up.norm() == 0)
    throw InputError("look_at: up must be a finite non-zero vector, got " + format_vector(up));
  const Eigen::Vector3d view = target - camera_position;
  if (view.norm() < 1e-9)
    throw InputError("look_at: target " + format_vector(target) +
                     " equals the camera position: there is no viewing direction");
  const Eigen::Vector3d z = view.normalized();
  // A top view has no "up" in the image: stand in the scene y (or x) axis, so a camera
  // looking down -z has scene +y up in the image.
  Eigen::Vector3d up_used = up.normalized();
  if (z.cross(up_used).norm() < 1e-6) up_used = Eigen::Vector3d::UnitY();
  if (z.cross(up_used).norm() < 1e-6) up_used = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x = z.cross(up_used).normalized();  // right in the image
  const Eigen::Vector3d y = z.cross(x);                     // down in the image
  Eigen::Isometry3d T_scene_camera = Eigen::Isometry3d::Identity();
  T_scene_camera.linear().col(0) = x;
  T_scene_camera.linear().col(1) = y;
  T_scene_camera.linear().col(2) = z;
  T_scene_camera.translation() = camera_position;
  return T_scene_camera;
}

}  // namespace primgrasp
