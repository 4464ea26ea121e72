#pragma once
/// An object to grasp: primitives and/or a mesh, a mass, a material.
#include <filesystem>
#include <optional>
#include <primgrasp/objects/mass_properties.hpp>
#include <primgrasp/objects/material.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <string>
#include <vector>

namespace primgrasp {

/// A mesh body of an object as the scene file names it.
struct MeshBody {
  std::filesystem::path file;  ///< as written in the scene (relative to the scene file)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< mesh frame in the object frame
  double scale = 1.0;
  TriangleMesh mesh;  ///< loaded, scaled and posed: in the object frame
};

/// An object. With primitives and a mesh, the primitives drive candidate sampling and the mesh
/// is the body that collides and is scored; with primitives alone, their union is the body.
struct Object {
  std::string name;
  std::vector<Primitive> primitives;
  std::optional<MeshBody> mesh;
  double mass = 0.1;                              ///< kg, > 0
  std::optional<Eigen::Vector3d> center_of_mass;  ///< overrides the uniform-density one
  Material material = Material::Plastic;
};

/// The body that collides: the mesh when there is one, else the union of the tessellated
/// primitives (overlaps allowed: collision only needs the surface).
TriangleMesh collision_mesh(const Object& object, const TessellationRequest& request = {});

/// Volume and uniform-density centre of mass of the body (the union of primitives counts
/// overlaps once), the centre_of_mass override when given, and the max radius about it.
/// Primitives (a plane patch counts as its slab): exact when, after dropping every primitive
/// that lies inside another (decided exactly for a sphere or box inside anything and anything
/// inside a sphere or box), one is left, or all are coaxial solids of revolution (see
/// coaxial_union_moments(), the bottle, the cuddly toy), or no two primitives' bounds meet;
/// otherwise the analytic sums, less the doubly counted overlap, which is integrated on a fine
/// deterministic grid over the overlap region only (see mass_properties_by_overlap_integration). A
/// closed mesh: the divergence theorem. An open mesh (a scan): the best estimate there is, the
/// solid swept from its area centroid to its surface (the holes closed by cones to that point), see
/// mass_properties_of_open_mesh. Throws InputError when the object has neither primitives nor a
/// mesh.
MassProperties mass_properties(const Object& object);

/// mass_properties(object) with the union of primitives always by the overlap integrator (no
/// exact shortcut): the reference the exact paths are tested against. Accurate to about 2e-5 of
/// the volume where an overlap is integrated (its finest cubes are 1/128 of the overlap region).
MassProperties mass_properties_by_overlap_integration(const Object& object);

/// Mass properties of a mesh that need not be closed: tetrahedra from the area-weighted
/// centroid of the surface to every triangle, their signed sum taken by absolute value; the
/// centre of mass is the area centroid where that sum vanishes (a flat patch). max_radius is
/// over the vertices. Equals mass_properties(mesh) for a closed outward mesh.
MassProperties mass_properties_of_open_mesh(const TriangleMesh& mesh);

/// Signed distance to the object's body: min over its primitives, or over the mesh (exact
/// point-triangle distance, sign from the mesh's orientation). Used to check contacts.
double signed_distance(const Object& object, const Eigen::Vector3d& p);

}  // namespace primgrasp
