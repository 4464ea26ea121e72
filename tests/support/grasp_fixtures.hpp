#pragma once
// Shared pieces of the simulator tests and of bench/execute_grasp_bench.cpp: the Barrett hand,
// test objects, palm poses and the grasp requests both use.
#include <filesystem>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <random>
#include <vector>

namespace primgrasp::testing {

inline const HandModel& barrett() {
  static const HandModel hand = HandModel::barrett();
  return hand;
}

inline Object object_of(const Primitive& primitive, const char* name = "test") {
  Object o;
  o.name = name;
  o.primitives.push_back(primitive);
  return o;
}

/// An upright cylinder r = 35 mm, 150 mm tall, standing on z = 0.
inline Object upright_cylinder() {
  return object_of(Cylinder{{0, 0, 0.075}, {0, 0, 1}, 0.035, 0.15});
}
/// A ball r = 40 mm resting on z = 0.
inline Object ball() { return object_of(Sphere{{0, 0, 0.04}, 0.04}); }

/// A box 60 x 80 x 100 mm (x, y, z) standing on z = 0.
inline Object standing_box() { return object_of(Box{{0, 0, 0.05}, {0.06, 0.08, 0.1}}); }

/// GraspIt!'s mug as its scene file describes it (mesh body, glass, centre of mass at the
/// origin; its axis is y), read from `data`, the PRIMGRASP_DATA directory.
inline Object graspit_mug(const std::filesystem::path& data) {
  Object mug;
  mug.name = "graspit_mug";
  mug.mesh = MeshBody{"graspit_mug.ply", Eigen::Isometry3d::Identity(), 1.0,
                      load_mesh(data / "graspit_mug" / "graspit_mug.ply")};
  mug.material = Material::Glass;
  mug.center_of_mass = Eigen::Vector3d::Zero();
  return mug;
}

/// Palm frame with its +z along `approach` and its x along `palm_x` (made perpendicular),
/// the palm centre at `position`.
inline Eigen::Isometry3d palm_pose(const Eigen::Vector3d& position, const Eigen::Vector3d& approach,
                                   const Eigen::Vector3d& palm_x) {
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d x = (palm_x - palm_x.dot(z) * z).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

/// Side grasp of upright_cylinder(): approach along +x at mid-height, 80 mm off the surface,
/// palm x along the cylinder axis so the fingers wrap around it.
inline GraspRequest cylinder_side_request() {
  GraspRequest request;
  request.pregrasp = Pregrasp::Cylindrical;
  request.start_pose = palm_pose({-0.035 - 0.08, 0, 0.075}, {1, 0, 0}, {0, 0, 1});
  return request;
}

/// Top grasp of ball(): approach along -z from 80 mm above its top.
inline GraspRequest ball_top_request() {
  GraspRequest request;
  request.pregrasp = Pregrasp::Spherical;
  request.start_pose = palm_pose({0, 0, 0.08 + 0.08}, {0, 0, -1}, {1, 0, 0});
  return request;
}

/// Side grasp of standing_box() on its 80 x 100 face, 80 mm off it, the fingers closing
/// across its 80 mm.
inline GraspRequest box_side_request() {
  GraspRequest request;
  request.pregrasp = Pregrasp::Cylindrical;
  request.start_pose = palm_pose({-0.03 - 0.08, 0, 0.05}, {1, 0, 0}, {0, 0, 1});
  return request;
}

/// Side grasp of graspit_mug(): its body along -x from the side opposite the handle, 80 mm
/// off its surface.
inline GraspRequest mug_side_request() {
  GraspRequest request;
  request.pregrasp = Pregrasp::Cylindrical;
  request.start_pose = palm_pose({0.003 + 0.05 + 0.08, -0.01, 0}, {-1, 0, 0}, {0, 1, 0});
  return request;
}

/// Points on the surface of a link shape (link frame), a grid of about `spacing`.
inline std::vector<Eigen::Vector3d> shape_surface_points(const LinkShape& s, double spacing) {
  std::vector<Eigen::Vector3d> points;
  auto steps = [&](double length) { return std::max(2, static_cast<int>(length / spacing) + 1); };
  switch (s.type) {
    case LinkShape::Type::Box: {
      const Eigen::Vector3d h = 0.5 * s.box_size;
      for (int axis = 0; axis < 3; ++axis) {
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        const int na = steps(s.box_size[a]), nb = steps(s.box_size[b]);
        for (int side : {-1, 1})
          for (int i = 0; i < na; ++i)
            for (int j = 0; j < nb; ++j) {
              Eigen::Vector3d p;
              p[axis] = side * h[axis];
              p[a] = -h[a] + s.box_size[a] * i / (na - 1);
              p[b] = -h[b] + s.box_size[b] * j / (nb - 1);
              points.push_back(s.origin * p);
            }
      }
      break;
    }
    case LinkShape::Type::Cylinder:
    case LinkShape::Type::Capsule:
    case LinkShape::Type::Sphere: {
      const double r = s.radius;
      const int nz = steps(s.length), na = steps(2 * M_PI * r);
      for (int i = 0; i < nz; ++i)
        for (int k = 0; k < na; ++k) {
          const double a = 2 * M_PI * k / na;
          const double z = -0.5 * s.length + s.length * i / std::max(1, nz - 1);
          points.push_back(s.origin * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z));
        }
      if (s.type == LinkShape::Type::Cylinder) {
        for (double z : {-0.5 * s.length, 0.5 * s.length})
          for (int i = 1; i * spacing < r; ++i)
            for (int k = 0; k < na; ++k) {
              const double a = 2 * M_PI * k / na;
              points.push_back(s.origin * Eigen::Vector3d(i * spacing * std::cos(a),
                                                          i * spacing * std::sin(a), z));
            }
      } else {
        // Caps of capsules and spheres: a latitude-longitude net.
        for (double z0 : {-0.5 * s.length, 0.5 * s.length})
          for (int i = 0; i <= 8; ++i)
            for (int k = 0; k < na; ++k) {
              const double phi = M_PI * i / 8, a = 2 * M_PI * k / na;
              points.push_back(s.origin * Eigen::Vector3d(r * std::sin(phi) * std::cos(a),
                                                          r * std::sin(phi) * std::sin(a),
                                                          z0 + r * std::cos(phi)));
            }
      }
      break;
    }
  }
  return points;
}

/// The deepest penetration (m, >= 0) of any link into the object: signed distance of the
/// link meshes' vertices and of points sampled every 1 mm on the link shapes.
inline double deepest_penetration(const Object& object, const HandModel& hand,
                                  const Eigen::Isometry3d& T_object_palm,
                                  const Eigen::VectorXd& joints) {
  const std::vector<Eigen::Isometry3d> T_palm_link = hand.link_poses(joints);
  double deepest = 0.0;
  for (size_t l = 0; l < hand.links().size(); ++l) {
    const HandLink& link = hand.links()[l];
    const Eigen::Isometry3d T = T_object_palm * T_palm_link[l];
    for (const Eigen::Vector3d& v : link.mesh.vertices)
      deepest = std::max(deepest, -signed_distance(object, T * v));
    for (const LinkShape& s : link.shapes)
      for (const Eigen::Vector3d& p : shape_surface_points(s, 1e-3))
        deepest = std::max(deepest, -signed_distance(object, T * p));
  }
  return deepest;
}

}  // namespace primgrasp::testing
