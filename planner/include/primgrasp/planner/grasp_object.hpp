#pragma once
/// The immutable collision model of one object: its body as FCL primitive shapes or an FCL
/// bounding-volume hierarchy (OBB) built once, its mass properties and material. Shared between
/// calls and threads; every simulation keeps its own state (ContactWorld).
#include <Eigen/Geometry>
#include <memory>
#include <primgrasp/objects/mass_properties.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <primgrasp/objects/triangle_mesh.hpp>

namespace primgrasp {

/// Options of building a GraspObject.
struct GraspObjectRequest {
  /// Tessellation of primitive bodies (objects without a mesh). Finer than the default of
  /// tessellate(): the simulator stops links 0.1..0.2 mm off the mesh, and the mesh lies up to
  /// max_chord_error inside a convex primitive, so 0.1 mm keeps links outside the true surface.
  TessellationRequest tessellation{1e-4, 16};
  /// Objects without a mesh collide as FCL primitive shapes (sphere, cylinder, box, full cone,
  /// a plane patch's slab; a cone frustum as its own tessellation): exact and several times
  /// faster than the tessellated hierarchy. false: every body collides as the mesh hierarchy.
  bool exact_primitives = true;
};

/// An object prepared for grasp simulation, in the object frame.
class GraspObject {
 public:
  /// Builds the FCL body (exact primitive pieces, else the hierarchy of the collision mesh:
  /// the object's mesh or its tessellated primitives) and the mass properties. Throws
  /// InputError when the object has no body.
  explicit GraspObject(const Object& object, const GraspObjectRequest& request = {});

  const Object& object() const;
  /// The body as a mesh (object frame), outward oriented: the object's mesh, else its
  /// primitives tessellated with the request's tessellation. With exact primitive pieces it is
  /// not what collides and is built on the first call only (thread-safe).
  const TriangleMesh& mesh() const;
  /// Volume, centre of mass (the object's override when given) and max radius (torque scale).
  const MassProperties& mass_properties() const;
  /// Axis-aligned bounds of the body (object frame): of the collision mesh, or with exact
  /// primitive pieces the primitives' analytic bounds padded by 1 mm.
  const Eigen::AlignedBox3d& bounds() const;
  /// True when the object has no mesh: normals and surface points then come from the
  /// primitives themselves (exact), not from the tessellation.
  bool from_primitives() const;

  /// True when the body collides as FCL primitive shapes (see GraspObjectRequest).
  bool exact_primitives() const;

  /// The surface point and its unit normal out of the object for a nearest point `p_body`
  /// FCL reported on the body: on mesh triangle `triangle` (mesh bodies: the triangle's
  /// normal), or on primitive `primitive` (-1: the primitive whose surface passes nearest);
  /// for a primitive body the primitive's own surface point and normal, which are exact.
  void surface_point_and_normal(const Eigen::Vector3d& p_body, int triangle, int primitive,
                                Eigen::Vector3d& p_surface, Eigen::Vector3d& n_surface) const;

  /// Implementation (FCL types); defined in the planner's sources only.
  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace primgrasp
