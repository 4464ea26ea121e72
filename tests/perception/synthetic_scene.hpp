#pragma once
// Synthetic ground truth for the perception tests: a scene on a table z = 0, rendered by the
// virtual depth camera (primgrasp::camera, Kinect-like noise 1.5 mm at 1 m) from a camera
// looking down at about 35 degrees, and the true primitives in the camera frame.
#include <cmath>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <vector>

namespace primgrasp::testing {

struct SyntheticView {
  perception::Cloud cloud;                    ///< camera frame, organized 640x480
  std::vector<std::vector<Primitive>> truth;  ///< per object, camera frame
  Eigen::Isometry3d T_camera_scene = Eigen::Isometry3d::Identity();
};

inline Object object_with(const std::string& name, std::vector<Primitive> primitives) {
  Object object;
  object.name = name;
  object.primitives = std::move(primitives);
  return object;
}

/// Renders `objects` on a table z = 0 seen from `distance` (m) at `elevation` (rad) above the
/// table, looking at `target`.
inline SyntheticView render_view(const std::vector<Object>& objects,
                                 const Eigen::Vector3d& target = Eigen::Vector3d(0, 0, 0.06),
                                 double distance = 0.8, double elevation = 35.0 * M_PI / 180.0,
                                 std::uint64_t seed = 1) {
  Scene scene;
  scene.table = Table{};
  scene.objects = objects;
  RenderRequest request;
  const Eigen::Vector3d eye =
      target + distance * Eigen::Vector3d(0.0, -std::cos(elevation), std::sin(elevation));
  request.T_scene_camera = look_at(eye, target);
  request.seed = seed;
  request.threads = 2;
  const RenderedCloud rendered = render(scene, request);
  SyntheticView view;
  view.cloud = rendered.cloud;
  view.T_camera_scene = request.T_scene_camera.inverse();
  for (const auto& object : objects) {
    std::vector<Primitive> truth;
    for (const auto& primitive : object.primitives) {
      truth.push_back(transformed(primitive, view.T_camera_scene));
    }
    view.truth.push_back(truth);
  }
  return view;
}

inline double angle_between_axes_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::min(1.0, c)) * 180.0 / M_PI;
}

}  // namespace primgrasp::testing
