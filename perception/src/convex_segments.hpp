#pragma once
/// Supervoxels + LCCP (Stein et al., CVPR 2014; pcl/segmentation): a cloud cut into locally
/// convex pieces, so objects that touch (two cans side by side, a can on a box) come apart
/// where their surfaces meet in a concave edge.
#include <primgrasp/perception/cloud.hpp>
#include <vector>

namespace primgrasp::perception {

/// Parameters of the supervoxels and of LCCP; the defaults are those of PCL's LCCP example
/// (apps/src/lccp_segmentation.cpp). Lengths in metres, angles in degrees as PCL takes them.
struct ConvexSegmentsOptions {
  float voxel_resolution = 0.0075f;   ///< m, octree leaf of the supervoxels
  float seed_resolution = 0.03f;      ///< m, spacing of the supervoxel seeds
  float spatial_importance = 1.0f;    ///< weight of distance in supervoxel growing
  float normal_importance = 4.0f;     ///< weight of the normal in supervoxel growing
  float concavity_tolerance = 10.0f;  ///< deg; a concave edge flatter than this still joins
  float smoothness_threshold = 0.1f;  ///< LCCP's smoothness check (relative)
  unsigned int min_segment_size = 0;  ///< supervoxels; smaller segments merge into a neighbour
  bool extended_convexity = false;    ///< LCCP's k-factor 1 (convexity over two hops)
  bool sanity_criterion = false;      ///< LCCP's sanity check of convex edges
};

/// The LCCP segments of the points `indices` of `cloud` (cloud indices, each segment ascending,
/// largest segment first). Points no supervoxel holds are left out.
std::vector<std::vector<int>> convex_segments(const Cloud& cloud, const std::vector<int>& indices,
                                              const ConvexSegmentsOptions& options = {});

}  // namespace primgrasp::perception
