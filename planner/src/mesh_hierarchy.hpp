#pragma once
// Private: a compact copy of an object's OBBRSS hierarchy for ContactWorld's mesh descent.
#include <fcl/geometry/bvh/BVH_model.h>

#include <Eigen/Core>
#include <vector>

namespace primgrasp {

/// FCL's OBB tree (the topology and oriented boxes of its OBBRSS tree, bit for bit) laid out
/// for the pruned descent: a node's bounding sphere and box in 128 bytes on two cache lines of
/// its own, siblings adjacent, children by index; each leaf's triangle as its three vertices
/// side by side. FCL's nodes are 256 bytes with the RSS the descent never reads, and its
/// triangles index a vertex array: one more cache miss a leaf.
struct MeshHierarchy {
  /// One node: the sphere around its box (centre, half diagonal) and the box about the same
  /// centre (unit axes as columns, half extents); m, object frame.
  struct alignas(64) Node {
    Eigen::Vector3d centre;
    double radius = 0.0;
    Eigen::Matrix3d axes;
    Eigen::Vector3d half;
  };
  /// The three vertices of one mesh triangle (object frame).
  struct Triangle {
    Eigen::Vector3d v[3];
  };

  /// Copies `bvh` (built, triangles); node 0 is the root.
  explicit MeshHierarchy(const fcl::BVHModel<fcl::OBBd>& bvh);

  std::vector<Node> nodes;
  /// Per node: >= 0 the first child (the second follows it); < 0 a leaf of triangle -(c + 1).
  std::vector<int> child;
  std::vector<Triangle> triangles;  ///< in the mesh's order
};

}  // namespace primgrasp
