#pragma once
// Rendered view sequences for the tracking tests: a bottle (cylinder + sphere) and a ball on a
// table, seen by the virtual camera moving on an arc; the first view has the ball half hidden
// behind the bottle.
#include <Eigen/Geometry>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/camera/view_arc.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/view_manifest.hpp>
#include <vector>

namespace primgrasp::testing {

inline const Cylinder kBottleBody{Eigen::Vector3d(0, 0, 0.075), Eigen::Vector3d::UnitZ(), 0.035,
                                  0.15};
inline const Sphere kBottleTop{Eigen::Vector3d(0, 0, 0.17), 0.03};
inline const Sphere kBall{Eigen::Vector3d(0.12, 0.06, 0.04), 0.04};

inline Scene bottle_and_ball() {
  Scene scene;
  scene.table = Table{};
  Object bottle;
  bottle.name = "bottle";
  bottle.primitives = {kBottleBody, kBottleTop};
  Object ball;
  ball.name = "ball";
  ball.primitives = {kBall};
  scene.objects = {bottle, ball};
  return scene;
}

struct SequenceOptions {
  int views = 6;
  double scale = 0.5;                 ///< of VGA: 320 x 240
  double first_azimuth_deg = -140.0;  ///< the ball about half behind the bottle
  double span_deg = 120.0;
  double radius = 0.8;
  bool noise = true;
  unsigned long long seed = 1;  ///< of the depth noise (view i: seed * 100 + i)
};

/// The views, clouds in the camera frame, poses in the scene (= world, table) frame.
inline std::vector<perception::View> render_sequence(const Scene& scene,
                                                     const SequenceOptions& options) {
  ViewArc arc;
  arc.target = Eigen::Vector3d(0.06, 0.03, 0.07);
  arc.radius = options.radius;
  arc.span = options.span_deg * M_PI / 180.0;
  arc.azimuth = (options.first_azimuth_deg + 0.5 * options.span_deg) * M_PI / 180.0;
  const auto poses = view_arc_poses(arc, options.views);
  std::vector<perception::View> views;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    RenderRequest request;
    request.intrinsics = scaled(request.intrinsics, options.scale);
    request.T_scene_camera = poses[i];
    request.noise = options.noise;
    request.seed = options.seed * 100 + i;
    request.threads = 1;
    perception::View view;
    view.cloud = render(scene, request).cloud;
    view.T_world_camera = poses[i];
    views.push_back(std::move(view));
  }
  return views;
}

}  // namespace primgrasp::testing
