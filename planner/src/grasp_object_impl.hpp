#pragma once
// Private: the FCL side of GraspObject, shared by the planner's sources.
#include <fcl/geometry/bvh/BVH_model.h>

#include <memory>
#include <primgrasp/planner/grasp_object.hpp>
#include <vector>

namespace primgrasp {

struct GraspObject::Impl {
  Object object;
  TriangleMesh mesh;  ///< object frame
  MassProperties mass;
  Eigen::AlignedBox3d bounds;
  bool from_primitives = false;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh;  ///< of `mesh`, identity pose = object frame
  /// One FCL geometry per primitive when colliding exact primitives (else empty: use bvh).
  struct Piece {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< geometry frame in object frame
    Eigen::AlignedBox3d bounds;                              ///< object frame
  };
  std::vector<Piece> pieces;
};

}  // namespace primgrasp
