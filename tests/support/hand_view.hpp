#pragma once
// One object alone on a scene's table, seen as the trial's hand-mounted camera sees it: from
// 0.6 m above and 0.6 m out at an azimuth from the object's centre (the thesis objects' view).
#include <cmath>
#include <cstdint>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/scene.hpp>

namespace primgrasp::testing {

struct HandView {
  Eigen::Isometry3d T_scene_camera = Eigen::Isometry3d::Identity();  ///< the camera in the scene
  RenderedCloud cloud;                                               ///< camera frame
};

/// `object` alone on `scene`'s table, seen from azimuth `azimuth` (rad about z, from +x), with
/// depth noise `seed`, rendered on one thread.
inline HandView hand_view_alone(const Scene& scene, const Object& object, double azimuth,
                                std::uint64_t seed) {
  Scene alone;
  alone.frame = scene.frame;
  alone.table = scene.table;
  alone.objects = {object};
  const Eigen::Vector3d center = bounds(collision_mesh(object)).center();
  RenderRequest request;
  request.T_scene_camera =
      look_at(center + Eigen::Vector3d(0.6 * std::cos(azimuth), 0.6 * std::sin(azimuth), 0.6),
              center, Eigen::Vector3d::UnitZ());
  request.seed = seed;
  request.threads = 1;
  return {request.T_scene_camera, render(alone, request)};
}

}  // namespace primgrasp::testing
