#include "convex_segments.hpp"

#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <map>

namespace primgrasp::perception {

std::vector<std::vector<int>> convex_segments(const Cloud& cloud, const std::vector<int>& indices,
                                              const ConvexSegmentsOptions& options) {
  std::vector<std::vector<int>> segments;
  if (indices.empty()) return segments;
  auto points = std::make_shared<Cloud>();
  points->reserve(indices.size());
  for (int index : indices) points->push_back(cloud[static_cast<std::size_t>(index)]);

  pcl::SupervoxelClustering<CloudPoint> supervoxels(options.voxel_resolution,
                                                    options.seed_resolution);
  // The points are an unorganized subset: the single-camera depth transform of organized
  // Kinect clouds does not apply (PCL's example also leaves it off by default).
  supervoxels.setUseSingleCameraTransform(false);
  supervoxels.setInputCloud(points);
  supervoxels.setColorImportance(0.0f);
  supervoxels.setSpatialImportance(options.spatial_importance);
  supervoxels.setNormalImportance(options.normal_importance);
  std::map<std::uint32_t, pcl::Supervoxel<CloudPoint>::Ptr> clusters;
  supervoxels.extract(clusters);
  if (clusters.empty()) return segments;
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  supervoxels.getSupervoxelAdjacency(adjacency);

  pcl::LCCPSegmentation<CloudPoint> lccp;
  lccp.setConcavityToleranceThreshold(options.concavity_tolerance);
  lccp.setSanityCheck(options.sanity_criterion);
  lccp.setSmoothnessCheck(true, options.voxel_resolution, options.seed_resolution,
                          options.smoothness_threshold);
  lccp.setKFactor(options.extended_convexity ? 1 : 0);
  lccp.setMinSegmentSize(options.min_segment_size);
  lccp.setInputSupervoxels(clusters, adjacency);
  lccp.segment();
  std::map<std::uint32_t, std::uint32_t> segment_of_supervoxel;
  lccp.getSupervoxelToSegmentMap(segment_of_supervoxel);

  // getLabeledCloud() holds the input points in their order, each with its supervoxel
  // (0: none).
  const auto labelled = supervoxels.getLabeledCloud();
  std::map<std::uint32_t, std::vector<int>> members;
  for (std::size_t i = 0; i < labelled->size() && i < indices.size(); ++i) {
    const std::uint32_t supervoxel = (*labelled)[i].label;
    const auto segment = segment_of_supervoxel.find(supervoxel);
    if (supervoxel == 0 || segment == segment_of_supervoxel.end()) continue;
    members[segment->second].push_back(indices[i]);
  }
  for (auto& [label, segment] : members) {
    std::sort(segment.begin(), segment.end());
    segments.push_back(std::move(segment));
  }
  std::stable_sort(segments.begin(), segments.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return segments;
}

}  // namespace primgrasp::perception
