#pragma once
// Private: the FCL side of GraspObject, shared by the planner's sources.
#include <fcl/geometry/bvh/BVH_model.h>

#include <memory>
#include <mutex>
#include <primgrasp/planner/grasp_object.hpp>
#include <vector>

#include "mesh_hierarchy.hpp"

namespace primgrasp {

struct GraspObject::Impl {
  Object object;
  /// The collision mesh (object frame): the object's mesh, else the tessellated primitives,
  /// built on first use only when the body collides as exact pieces (nothing in a plan needs
  /// it then: bounds and the max radius are analytic).
  const TriangleMesh& mesh() const;
  TessellationRequest tessellation;  ///< of the primitives' collision mesh
  MassProperties mass;
  Eigen::AlignedBox3d bounds;
  bool from_primitives = false;
  /// The OBB hierarchy of `mesh` (identity pose = object frame) for collision tests, when the
  /// body collides as the mesh (else null). FCL's OBBRSS tree has the same topology and boxes
  /// and adds the RSS, whose fitting was half of the build; nothing but the reference needs it.
  /// Immutable, and shared by the GraspObjects of one mesh (mesh_tree_cache.hpp).
  std::shared_ptr<const fcl::BVHModel<fcl::OBBd>> bvh;
  /// The same hierarchy laid out for ContactWorld's descent (with bvh; else null).
  std::shared_ptr<const MeshHierarchy> hierarchy;
  /// FCL's OBBRSS hierarchy of `mesh`, for fcl::distance (ContactWorld's reference distance),
  /// built on first use (thread-safe).
  const fcl::BVHModel<fcl::OBBRSSd>& reference_bvh() const;
  /// One FCL geometry per primitive when colliding exact primitives (else empty: use bvh).
  struct Piece {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< geometry frame in object frame
    Eigen::AlignedBox3d bounds;                              ///< object frame
  };
  std::vector<Piece> pieces;

 private:
  mutable std::once_flag tessellated_;
  mutable TriangleMesh tessellated_mesh_;  ///< of primitive bodies, under tessellated_
  mutable std::once_flag reference_built_;
  mutable std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> reference_bvh_;  ///< under reference_built_
};

}  // namespace primgrasp
