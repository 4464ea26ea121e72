#pragma once
/// Clusters that float above the table (stereo artefacts, something held over it) are not
/// objects on it; an object whose lower part is hidden behind a nearer one only looks so.
#include <Eigen/Core>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <vector>

namespace primgrasp::perception {

/// Drops the clusters whose lowest point is more than `max_float_height` m above `table`, unless
/// the table beneath them is hidden from `viewpoint` by another cluster (the line of sight to
/// the foot of the cluster's lowest points passes within 1.5 deg of a nearer cluster's point):
/// then the cluster is an occluded object standing on the table. max_float_height <= 0 keeps
/// every cluster.
void remove_floating_clusters(const Cloud& cloud, const Table& table,
                              const Eigen::Vector3d& viewpoint, double max_float_height,
                              std::vector<std::vector<int>>& clusters);

}  // namespace primgrasp::perception
