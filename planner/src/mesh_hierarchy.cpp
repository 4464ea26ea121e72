#include "mesh_hierarchy.hpp"

namespace primgrasp {
namespace {

/// Appends the pair of the children of FCL's internal node `parent`, then, depth first, the
/// pairs below them; returns its index.
int add_pair(const fcl::BVHModel<fcl::OBBd>& bvh, int parent, MeshHierarchy& tree) {
  const fcl::BVNode<fcl::OBBd>& p = bvh.getBV(parent);
  const int index = static_cast<int>(tree.pairs.size());
  tree.pairs.emplace_back();
  tree.below.emplace_back();
  const int children[2] = {p.leftChild(), p.rightChild()};
  for (int lane = 0; lane < 2; ++lane) {
    const fcl::OBBd& obb = bvh.getBV(children[lane]).bv;
    MeshHierarchy::ChildPair& pair = tree.pairs[index];  // add_pair below reallocates
    for (int m = 0; m < 3; ++m) {
      pair.centre[m][lane] = obb.To[m];
      pair.half[m][lane] = obb.extent[m];
      for (int k = 0; k < 3; ++k) pair.axes[3 * m + k][lane] = obb.axis(m, k);
    }
    pair.radius[lane] = obb.extent.norm();
  }
  for (int lane = 0; lane < 2; ++lane) {
    const fcl::BVNode<fcl::OBBd>& child = bvh.getBV(children[lane]);
    const int below =
        child.isLeaf() ? -(child.primitiveId() + 1) : add_pair(bvh, children[lane], tree);
    tree.below[index][lane] = below;
  }
  return index;
}

}  // namespace

MeshHierarchy::MeshHierarchy(const fcl::BVHModel<fcl::OBBd>& bvh) {
  const fcl::BVNode<fcl::OBBd>& top = bvh.getBV(0);
  root.centre = top.bv.To;
  root.radius = top.bv.extent.norm();
  root.axes = top.bv.axis;
  root.half = top.bv.extent;
  pairs.reserve(bvh.num_tris);
  below.reserve(bvh.num_tris);
  root_below = top.isLeaf() ? -(top.primitiveId() + 1) : add_pair(bvh, 0, *this);
  triangles.resize(bvh.num_tris);
  for (int t = 0; t < bvh.num_tris; ++t)
    for (int k = 0; k < 3; ++k) triangles[t].v[k] = bvh.vertices[bvh.tri_indices[t][k]];
}

}  // namespace primgrasp
