#pragma once
// Private: a compact copy of an object's OBB hierarchy for ContactWorld's mesh descent.
#include <fcl/geometry/bvh/BVH_model.h>

#include <Eigen/Core>
#include <array>
#include <vector>

namespace primgrasp {

/// FCL's OBB tree (its topology and oriented boxes, bit for bit) laid out for the pruned
/// descent, which always tests a node's two children together: the two children of every
/// internal node side by side as one pair, each quantity of the two in adjacent lanes, so one
/// SSE2 instruction works both boxes (structure of arrays, 256 bytes on four cache lines);
/// pairs in depth-first order, a pair's children's pairs by index; each leaf's triangle as its
/// three vertices side by side. FCL's nodes are 256 bytes each, with the RSS the descent never
/// reads, and its triangles index a vertex array: one more cache miss a leaf.
struct MeshHierarchy {
  /// One box: the sphere around it (centre, half diagonal) and the box about the same centre
  /// (unit axes as columns, half extents); m, object frame.
  struct Node {
    Eigen::Vector3d centre;
    double radius = 0.0;
    Eigen::Matrix3d axes;
    Eigen::Vector3d half;
  };
  /// The two children of one node, lane 0 the first (FCL's left), lane 1 the second: the
  /// same quantities as Node, coordinate by coordinate.
  struct alignas(64) ChildPair {
    double centre[3][2];
    double radius[2];
    double axes[9][2];  ///< axes(m, k) (row m, column k) at [3 m + k]
    double half[3][2];
  };
  /// The three vertices of one mesh triangle (object frame).
  struct Triangle {
    Eigen::Vector3d v[3];
  };

  /// Copies `bvh` (built, triangles).
  explicit MeshHierarchy(const fcl::BVHModel<fcl::OBBd>& bvh);

  Node root;
  /// What lies below the root: >= 0 the pair of its children; < 0 the root is a leaf of
  /// triangle -(c + 1).
  int root_below = 0;
  std::vector<ChildPair> pairs;
  /// Per pair and lane, what lies below that child: >= 0 the pair of its children; < 0 it
  /// is a leaf of triangle -(c + 1).
  std::vector<std::array<int, 2>> below;
  std::vector<Triangle> triangles;  ///< in the mesh's order
};

}  // namespace primgrasp
