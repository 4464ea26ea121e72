#pragma once
// Private: an object's OBB hierarchy laid out for ContactWorld's mesh descent.
#include <fcl/geometry/bvh/BVH_model.h>

#include <Eigen/Core>
#include <array>
#include <vector>

namespace primgrasp {

/// FCL's binary OBB tree (its boxes and triangles) as a 4-ary tree for the pruned descent:
/// every other level of FCL's tree is left out, so a node's slots are FCL's grandchildren of
/// it (a child that is a leaf stands for itself: 2 to 4 slots), and the descent tests a node's
/// slots together, four float boxes in four lanes of one SSE instruction (structure of arrays,
/// 320 bytes on five cache lines). Float boxes give lower bounds once a margin covering the
/// rounding is taken off (quad_box_gaps.hpp); their centres are stored relative to `origin`
/// so the rounding scales with the object's size, not with its distance from the origin.
/// Nodes in depth-first order, a slot's node by index; each leaf's triangle as its three
/// vertices side by side, in double (the leaves' distances are exact). FCL's nodes are 256
/// bytes each, with the RSS the descent never reads, and its triangles index a vertex array.
struct MeshHierarchy {
  /// One box in double: the sphere around it (centre, half diagonal) and the box about the
  /// same centre (unit axes as columns, half extents); m, object frame.
  struct Node {
    Eigen::Vector3d centre;
    double radius = 0.0;
    Eigen::Matrix3d axes;
    Eigen::Vector3d half;
  };
  /// The boxes of one node's four slots, lane i slot i, each quantity of the four in adjacent
  /// floats: the same quantities as Node, the centre relative to `origin`. An empty slot
  /// (a node of 2 or 3) copies lane 0 with radius -inf, so its bound is +inf.
  struct alignas(64) Quad {
    float centre[3][4];
    float radius[4];
    float axes[9][4];  ///< axes(m, k) (row m, column k) at [3 m + k]
    float half[3][4];
  };
  /// The three vertices of one mesh triangle (object frame).
  struct Triangle {
    Eigen::Vector3d v[3];
  };
  /// What lies in an empty slot of a Quad (see `below`).
  static constexpr int kEmpty = -2147483647 - 1;

  /// Copies `bvh` (built, triangles).
  explicit MeshHierarchy(const fcl::BVHModel<fcl::OBBd>& bvh);

  Node root;  ///< FCL's root box, in double
  /// What lies below the root: >= 0 the node (quad) of its slots; < 0 the root is a leaf of
  /// triangle -(c + 1).
  int root_below = 0;
  std::vector<Quad> quads;
  /// Per quad and lane, what lies in that slot: >= 0 the quad of its slots; kEmpty nothing;
  /// else a leaf of triangle -(c + 1).
  std::vector<std::array<int, 4>> below;
  std::vector<Triangle> triangles;  ///< in the mesh's order
  /// m, object frame: the root box's centre, from which Quad::centre is measured.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  /// m: the largest coordinate of a slot's centre (less `origin`) in absolute value, and the
  /// largest slot radius: the magnitudes the float bounds' rounding margin scales with.
  double max_centre = 0.0;
  double max_radius = 0.0;
};

}  // namespace primgrasp
