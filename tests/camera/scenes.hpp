#pragma once
// Small scenes for the camera tests.
#include <primgrasp/camera/render.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <string>

namespace primgrasp::testing {

inline Object object_of(const std::string& name, Primitive primitive) {
  Object object;
  object.name = name;
  object.primitives.push_back(primitive);
  return object;
}

/// A table z = 0 (scene frame = table frame) and a ball of radius r resting on it.
inline Scene ball_on_table(double radius = 0.05) {
  Scene scene;
  scene.table = Table{};
  scene.objects.push_back(object_of("ball", Sphere{Eigen::Vector3d(0, 0, radius), radius}));
  return scene;
}

/// The table top render() puts under a scene with a table z = 0 and its default request:
/// a box whose top face is the plane, centred under the objects.
inline Box table_top_box(const Eigen::Vector3d& objects_center) {
  const TableTopRequest defaults;
  Box box;
  box.center = Eigen::Vector3d(objects_center.x(), objects_center.y(), -defaults.thickness / 2);
  box.size = Eigen::Vector3d(defaults.length, defaults.width, defaults.thickness);
  return box;
}

}  // namespace primgrasp::testing
