#pragma once
/// Convex pieces of a mesh body for Bullet dynamics (a moving concave mesh needs them): Bullet's
/// HACD (libbullet-extras-dev), computed once per distinct mesh and cached for the process.
#include <memory>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <vector>

namespace primgrasp::physics_detail {

/// The convex hulls HACD finds for `mesh` (each a closed triangle mesh in the mesh's frame).
/// Cached by the mesh's content (vertices and triangles, bit for bit): the first call for a mesh
/// decomposes it, later calls from any thread share the result. Different meshes decompose on
/// several threads at once; a second caller of a mesh being decomposed waits for it. Throws
/// InputError when the mesh is empty or HACD finds no hull.
std::shared_ptr<const std::vector<TriangleMesh>> convex_decomposition(const TriangleMesh& mesh);

}  // namespace primgrasp::physics_detail
