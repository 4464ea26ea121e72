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

}  // namespace primgrasp
