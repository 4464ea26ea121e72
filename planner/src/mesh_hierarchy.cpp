#include "mesh_hierarchy.hpp"

namespace primgrasp {

MeshHierarchy::MeshHierarchy(const fcl::BVHModel<fcl::OBBd>& bvh) {
  const int count = bvh.getNumBVs();
  nodes.resize(count);
  child.resize(count);
  for (int i = 0; i < count; ++i) {
    const fcl::BVNode<fcl::OBBd>& n = bvh.getBV(i);
    const fcl::OBBd& obb = n.bv;
    Node& node = nodes[i];
    node.centre = obb.To;
    node.radius = obb.extent.norm();
    node.axes = obb.axis;
    node.half = obb.extent;
    // FCL allocates a node's two children together: the right one is the left one's next.
    child[i] = n.isLeaf() ? -(n.primitiveId() + 1) : n.leftChild();
  }
  triangles.resize(bvh.num_tris);
  for (int t = 0; t < bvh.num_tris; ++t)
    for (int k = 0; k < 3; ++k) triangles[t].v[k] = bvh.vertices[bvh.tri_indices[t][k]];
}

}  // namespace primgrasp
