#pragma once
// Private: the FCL side of GraspObject, shared by the planner's sources.
#include <fcl/geometry/bvh/BVH_model.h>

#include <primgrasp/planner/grasp_object.hpp>

namespace primgrasp {

struct GraspObject::Impl {
  Object object;
  TriangleMesh mesh;  ///< object frame
  MassProperties mass;
  Eigen::AlignedBox3d bounds;
  bool from_primitives = false;
  fcl::BVHModel<fcl::OBBRSSd> bvh;  ///< of `mesh`, identity pose = object frame
};

}  // namespace primgrasp
