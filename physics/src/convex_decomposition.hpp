#pragma once
/// Convex pieces of a mesh body for Bullet dynamics (a moving concave mesh needs them): a convex
/// mesh's hull (libqhull_r), else Bullet's HACD (libbullet-extras-dev), computed once per
/// distinct mesh and cached for the process.
#include <memory>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <vector>

namespace primgrasp::physics_detail {

/// The convex pieces of `mesh` (each a closed outward triangle mesh in the mesh's frame): one,
/// the hull of its vertices, when the mesh is closed and its volume is that of its hull (within
/// 1 %), else the hulls HACD finds. Cached by the mesh's content (vertices and triangles, bit for
/// bit): the first call for a mesh decomposes it, later calls from any thread share the result.
/// Different meshes decompose on several threads at once; a second caller of a mesh being
/// decomposed waits for it. Throws InputError when the mesh is empty or HACD finds no hull.
std::shared_ptr<const std::vector<TriangleMesh>> convex_decomposition(const TriangleMesh& mesh);

}  // namespace primgrasp::physics_detail
