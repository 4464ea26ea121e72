#pragma once
// Private: a compact copy of an object's OBBRSS hierarchy for ContactWorld's mesh descent.
#include <fcl/geometry/bvh/BVH_model.h>

#include <Eigen/Core>
#include <vector>

namespace primgrasp {

/// FCL's OBB tree (the topology and oriented boxes of its OBBRSS tree, bit for bit) laid out for
/// the pruned descent: a node's bounding sphere (32 bytes) apart from its box (96 bytes), so the
/// first test (the sphere) reads a dense array; siblings adjacent, children by index; each leaf's
/// triangle as its three vertices side by side. FCL's nodes are 256 bytes with the RSS the
/// descent never reads, and its triangles index a vertex array: two more cache misses a leaf.
struct MeshHierarchy {
  /// The sphere around a node's box: its centre and half diagonal (m, object frame).
  struct Sphere {
    Eigen::Vector3d centre;
    double radius = 0.0;
  };
  /// A node's oriented box about its sphere's centre: unit axes (columns), half extents (m).
  struct Box {
    Eigen::Matrix3d axes;
    Eigen::Vector3d half;
  };
  /// The three vertices of one mesh triangle (object frame).
  struct Triangle {
    Eigen::Vector3d v[3];
  };

  /// Copies `bvh` (built, triangles); node 0 is the root.
  explicit MeshHierarchy(const fcl::BVHModel<fcl::OBBd>& bvh);

  std::vector<Sphere> spheres;  ///< per node
  std::vector<Box> boxes;       ///< per node
  /// Per node: >= 0 the first child (the second follows it); < 0 a leaf of triangle -(c + 1).
  std::vector<int> child;
  std::vector<Triangle> triangles;  ///< in the mesh's order
};

}  // namespace primgrasp
