#pragma once
/// Normals of chosen pixels of an organized cloud from their image neighbourhood: PCA over the
/// finite points of a (2 half_window + 1)^2 pixel window that lie within max_distance of the
/// centre point (so a depth edge does not mix two surfaces), oriented to the viewpoint. The
/// tracker needs normals of the few points near its particles only; a window costs no
/// kd-tree and is about ten times faster than k-nearest-neighbour PCA on the same points.
#include <Eigen/Core>
#include <primgrasp/perception/cloud.hpp>
#include <vector>

namespace primgrasp::perception {

struct OrganizedNormalOptions {
  int half_window = 2;         ///< pixels; 2 gives 5 x 5 = 25 neighbours (k of docs/design.md 3.1)
  double max_distance = 0.01;  ///< m, neighbours farther from the centre point are skipped
  int min_neighbours = 5;      ///< fewer finite neighbours (centre included): a NaN normal
};

/// Unit normals of cloud[pixels[i]] (organized: height > 1), each with n . (viewpoint - p) >= 0;
/// NaN where the pixel is not finite or has too few neighbours.
std::vector<Eigen::Vector3d> organized_normals(const Cloud& cloud, const std::vector<int>& pixels,
                                               const Eigen::Vector3d& viewpoint,
                                               const OrganizedNormalOptions& options = {});

}  // namespace primgrasp::perception
