#include "mesh_hierarchy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace primgrasp {
namespace {

/// Appends the quad of FCL's internal node `parent` (its grandchildren, or a child itself
/// where that is a leaf), then, depth first, the quads below its slots; returns its index.
int add_quad(const fcl::BVHModel<fcl::OBBd>& bvh, int parent, MeshHierarchy& tree) {
  const fcl::BVNode<fcl::OBBd>& p = bvh.getBV(parent);
  int slots[4];
  int count = 0;
  for (const int child : {p.leftChild(), p.rightChild()}) {
    const fcl::BVNode<fcl::OBBd>& c = bvh.getBV(child);
    if (c.isLeaf()) {
      slots[count++] = child;
    } else {
      slots[count++] = c.leftChild();
      slots[count++] = c.rightChild();
    }
  }
  const int index = static_cast<int>(tree.quads.size());
  tree.quads.emplace_back();
  tree.below.emplace_back();
  for (int lane = 0; lane < 4; ++lane) {
    const fcl::OBBd& obb = bvh.getBV(slots[lane < count ? lane : 0]).bv;
    MeshHierarchy::Quad& quad = tree.quads[index];  // add_quad below reallocates
    const Eigen::Vector3d centre = obb.To - tree.origin;
    for (int m = 0; m < 3; ++m) {
      quad.centre[m][lane] = static_cast<float>(centre[m]);
      quad.half[m][lane] = static_cast<float>(obb.extent[m]);
      for (int k = 0; k < 3; ++k) quad.axes[3 * m + k][lane] = static_cast<float>(obb.axis(m, k));
    }
    const double radius = obb.extent.norm();
    quad.radius[lane] =
        lane < count ? static_cast<float>(radius) : -std::numeric_limits<float>::infinity();
    tree.max_centre = std::max(tree.max_centre, centre.cwiseAbs().maxCoeff());
    tree.max_radius = std::max(tree.max_radius, radius);
  }
  for (int lane = 0; lane < 4; ++lane) {
    int below = MeshHierarchy::kEmpty;
    if (lane < count) {
      const fcl::BVNode<fcl::OBBd>& slot = bvh.getBV(slots[lane]);
      below = slot.isLeaf() ? -(slot.primitiveId() + 1) : add_quad(bvh, slots[lane], tree);
    }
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
  origin = root.centre;
  quads.reserve(bvh.num_tris / 2 + 1);
  below.reserve(bvh.num_tris / 2 + 1);
  root_below = top.isLeaf() ? -(top.primitiveId() + 1) : add_quad(bvh, 0, *this);
  triangles.resize(bvh.num_tris);
  for (int t = 0; t < bvh.num_tris; ++t)
    for (int k = 0; k < 3; ++k) triangles[t].v[k] = bvh.vertices[bvh.tri_indices[t][k]];
}

}  // namespace primgrasp
