#pragma once
// Private: the two views of ObstacleCloud's voxels, for ContactWorld's distances.
#include <fcl/geometry/octree/octree.h>

#include <Eigen/Geometry>
#include <memory>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <vector>

namespace primgrasp {

/// The occupied voxels' centres binned in a uniform grid of cells (CSR layout), for the
/// distance of a link shape to them. Written by hand for speed: FCL's octree distance
/// (ObstacleCloud::Impl::tree, the reference the tests hold this to) descends the octree's 16
/// levels from the root and runs GJK on every voxel nearer than the best so far, which made a
/// plan of the real mug cloud 15 times slower; here a query visits only the cells the shape's
/// box (grown by the cutoff) overlaps and takes closed-form point-shape distances.
struct VoxelCentres {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< lower corner of cell (0, 0, 0)
  double cell = 0.0;                                 ///< m, edge of a cell
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  std::vector<int> start;                ///< per cell (x fastest), into centres; + end
  std::vector<Eigen::Vector3d> centres;  ///< object frame
  std::vector<double> reach;             ///< half the voxel's diagonal (m), per centre
  double max_reach = 0.0;

  /// A lower bound of the distance from `shape` posed at T_object_shape to the voxels (the
  /// distance to their centres less their reach, at most that much below the true one):
  /// exact to within the reach below `cutoff`, `cutoff` at or beyond it.
  double distance(const LinkShape& shape, const Eigen::Isometry3d& T_object_shape,
                  double cutoff) const;
};

struct ObstacleCloud::Impl {
  std::shared_ptr<const fcl::OcTreed> tree;  ///< null when no point was given
  VoxelCentres voxels;
  std::size_t occupied = 0;
  double resolution = 0.0;
};

}  // namespace primgrasp
