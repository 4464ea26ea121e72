#pragma once
/// Convex pieces of a mesh body for Bullet dynamics (a moving concave mesh needs them): Bullet's
/// HACD (libbullet-extras-dev), computed once per distinct mesh and cached for the process.
#include <memory>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <vector>

namespace primgrasp::physics_detail {

/// The convex hulls HACD finds for `mesh` (each a closed triangle mesh in the mesh's frame).
/// Cached by the mesh's content (vertices and triangles, bit for bit): the first call for a mesh
/// decomposes it, later calls from any thread share the result. Different meshes decompose on
/// several threads at once; a second caller of a mesh being decomposed waits for it. Throws
/// InputError when the mesh is empty or HACD finds no hull.
std::shared_ptr<const std::vector<TriangleMesh>> convex_decomposition(const TriangleMesh& mesh);

/// `body`'s mesh in its own frame (body.pose^-1 * body.mesh), every coordinate rounded to a whole
/// nanometre: the same body moved rigidly (settle_scene() moves the mesh and its pose together)
/// gives the same mesh bit for bit, up to a coordinate that roundoff moves across a rounding
/// boundary (about 1e-16 m in 1e-9 m), so the body and its moved copy share one decomposition.
TriangleMesh mesh_in_own_frame(const MeshBody& body);

/// The convex hulls of a mesh body in the object frame: convex_decomposition() of
/// mesh_in_own_frame(body), each hull posed by body.pose. A function of the body's shape and
/// pose alone, whatever was decomposed before.
std::vector<TriangleMesh> body_decomposition(const MeshBody& body);

}  // namespace primgrasp::physics_detail
