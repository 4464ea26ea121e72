#pragma once
/// The convex hull of a mesh's vertices (libqhull_r), as a closed triangle mesh: the one convex
/// piece of a mesh that is convex already.
#include <optional>
#include <primgrasp/objects/triangle_mesh.hpp>

namespace primgrasp::physics_detail {

/// The hull of `mesh`'s vertices: its vertices are those of `mesh` that qhull keeps (the same
/// coordinates, bit for bit), its triangles face outward (signed_volume() is the hull's volume).
/// Deterministic. Empty when qhull finds no 3-D hull (fewer than 4 points, or all in a plane).
std::optional<TriangleMesh> convex_hull(const TriangleMesh& mesh);

}  // namespace primgrasp::physics_detail
