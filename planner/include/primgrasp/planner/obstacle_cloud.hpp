#pragma once
/// Observed points as an obstacle of the contact simulator: what the camera saw that the
/// grasped object's primitives do not explain (its own handles and lids, every other object),
/// held as an OctoMap octree that FCL measures distances to (fcl::OcTree).
// clang-format off
// object.hpp uses TessellationRequest without including its header: include it first.
#include <primgrasp/objects/tessellate.hpp>
// clang-format on
#include <Eigen/Core>
#include <memory>
#include <primgrasp/objects/object.hpp>
#include <vector>

namespace primgrasp {

/// The points a camera saw of a scene's objects, in the input frame, each with its object.
struct ObservedPoints {
  std::vector<Eigen::Vector3d> points;  ///< m, input (scene) frame
  /// Per point: the index of the scene object whose cluster holds it, -1 for none (a cluster
  /// perception gave no primitive). Same size as `points`.
  std::vector<int> owner;
};

/// Options of the observed-points obstacle. Lengths in metres.
struct ObstacleRequest {
  /// Edge of the octree's voxels, > 0. A point occupies its voxel, so the obstacle reaches up
  /// to a voxel diagonal (8.7 mm at 5 mm, half a voxel on average) beyond the points, and the
  /// planner's distances, measured to the voxels' centres, up to half a diagonal more: the hand
  /// keeps that much clearance. 5 mm: well under a Barrett finger's width (25 mm), so the gap
  /// between two cans 2 cm apart stays open, and about the depth noise of a Kinect-like sensor at 1
  /// m (1.5 mm (z / 1 m)^2 plus quantisation), so a finer grid would only resolve noise.
  double resolution = 0.005;
  /// A point of the grasped object's own cluster nearer than this to the object's body (or
  /// inside it) is explained by the primitives (sensor noise about the fitted surface), not an
  /// obstacle; >= 0. 1 cm: the stereo mug cloud's noise about its cylinder; the rendered clouds
  /// are far tighter (sigma 1.5 mm at 1 m), so it drops no real structure there.
  double noise_margin = 0.01;
};

/// Throws InputError naming the field ("ObstacleRequest.resolution: must be > 0, got 0").
void validate(const ObstacleRequest& request);

/// The obstacle for planning `object` (index `object_index` of the scene, `body` its model in
/// the scene frame): every point of another object or of no object, and the object's own
/// points farther than request.noise_margin outside its body (signed_distance).
std::vector<Eigen::Vector3d> unexplained_points(const ObservedPoints& observed, int object_index,
                                                const Object& body, const ObstacleRequest& request);

/// Points on the surface of `body` (its tessellated collision body) no farther apart than
/// about `spacing`: a scene object as observed points, for the other objects' plans.
std::vector<Eigen::Vector3d> surface_points(const Object& body, double spacing);

/// Occupied voxels of an OctoMap octree built from points (object frame). Immutable: build
/// once per planned object and share it between threads.
class ObstacleCloud {
 public:
  /// Throws InputError for a resolution that is not > 0 or a non-finite point.
  ObstacleCloud(const std::vector<Eigen::Vector3d>& points, double resolution);

  bool empty() const;
  std::size_t occupied_voxels() const;
  double resolution() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace primgrasp
