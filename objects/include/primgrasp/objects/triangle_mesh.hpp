#pragma once
/// An indexed triangle mesh: the body representation shared by collision, rendering and mass
/// properties.
#include <Eigen/Geometry>
#include <vector>

namespace primgrasp {

/// Triangles are counter-clockwise seen from outside (right-hand normal points out) when the
/// mesh is a closed, consistently oriented surface.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices

  bool empty() const { return triangles.empty(); }
};

/// The mesh moved by a rigid transform (and uniformly scaled by `scale`, applied first).
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& T_new_old,
                         double scale = 1.0);

/// Appends `b` to `a` (a union of bodies for collision, not a boolean union).
void append(TriangleMesh& a, const TriangleMesh& b);

/// Unit normal of triangle t (right-hand rule).
Eigen::Vector3d face_normal(const TriangleMesh& mesh, int t);

/// Axis-aligned bounds.
Eigen::AlignedBox3d bounds(const TriangleMesh& mesh);

/// True when every edge is shared by exactly two triangles that run along it in opposite
/// directions (a closed, consistently oriented 2-manifold surface) and no triangle is
/// degenerate in its indices.
bool is_closed(const TriangleMesh& mesh);

/// Number of distinct undirected edges (for Euler's V - E + F).
int count_edges(const TriangleMesh& mesh);

/// Volume enclosed, by the divergence theorem: positive for an outward-oriented closed mesh.
double signed_volume(const TriangleMesh& mesh);

/// The point of the triangle (a, b, c) nearest to p.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c, const Eigen::Vector3d& p);

/// Generalised winding number of the mesh about p (sum of signed solid angles / 4 pi): 1 inside
/// a closed outward mesh, 0 outside, in between near the holes of an open one.
double winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& p);

/// Signed distance from p to the mesh surface: the exact distance to the nearest triangle,
/// negative where the winding number exceeds 1/2 (inside).
double signed_distance(const TriangleMesh& mesh, const Eigen::Vector3d& p);

}  // namespace primgrasp
