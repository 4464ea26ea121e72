#pragma once
// The scene as Bullet sees it for ray casts: one btBvhTriangleMeshShape per object and one for
// the table top (private to the camera module; Bullet stays out of the public headers).
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <primgrasp/camera/render.hpp>
#include <vector>

namespace primgrasp::camera_detail {

/// The first surface along a ray: distance t along the unit direction, and what was hit
/// (the object index, or kHitTable).
struct RayHit {
  double t = 0.0;
  int label = kHitNone;
};

/// Immutable after construction; cast() is const and safe to call from many threads (it goes
/// through each body's BVH with btCollisionWorld::rayTestSingle, which keeps no shared state,
/// unlike btCollisionWorld::rayTest whose btDbvtBroadphase shares one traversal stack).
class RayScene {
 public:
  RayScene(const Scene& scene, const RenderRequest& request);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// The nearest surface along origin + t * direction (direction unit), 0 < t <= t_max.
  /// `scratch` is per-thread working memory.
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double t_max, std::vector<std::pair<float, int>>& scratch) const;

  struct Body;

 private:
  std::vector<std::unique_ptr<Body>> bodies_;
};

}  // namespace primgrasp::camera_detail
