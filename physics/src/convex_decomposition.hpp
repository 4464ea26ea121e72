#pragma once
/// Convex pieces of a mesh body for Bullet dynamics (a moving concave mesh needs them): a convex
/// mesh's hull (libqhull_r), else Bullet's HACD (libbullet-extras-dev), computed once per
/// distinct mesh and cached for the process.
#include <Eigen/Geometry>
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

/// Makes the decomposition of `moved`, which is `given` moved by T_moved_given (settle_scene's
/// rest pose: transformed(given, T_moved_given)), `given`'s pieces moved by T_moved_given,
/// exactly, instead of a second HACD run on the moved vertices (HACD is not frame-invariant).
///
/// Deterministic whichever thread comes first: the pieces stored are a function of `given` and
/// T_moved_given alone, so two callers registering the same `moved` store the same pieces; and
/// a caller that makes `moved` (settle_scene) registers it before anyone else can hold those
/// vertices, so no check decomposes it by HACD first. Only a mesh equal to `moved` bit for bit
/// that came from elsewhere (a file) and was checked before the registration keeps HACD's
/// pieces for the process. Throws as convex_decomposition(given).
void share_moved_decomposition(const TriangleMesh& given, const Eigen::Isometry3d& T_moved_given,
                               const TriangleMesh& moved);

}  // namespace primgrasp::physics_detail
