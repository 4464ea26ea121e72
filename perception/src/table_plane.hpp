#pragma once
/// The dominant horizontal plane (docs/design.md 3.2, thesis 4.1.1): RANSAC planes from 3 points
/// whose point normals confirm them, on a strided subset of the cloud, then refined by least
/// squares and counted on the whole cloud.
#include <Eigen/Geometry>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/perception_request.hpp>
#include <string>
#include <vector>

namespace primgrasp::perception {

struct TableDetection {
  bool found = false;
  std::string reason;  ///< why no table was found (empty when found)
  /// n . x + d = 0 in the camera frame, n unit and pointing to the camera's side.
  Table plane;
  /// Table frame in the camera frame: origin = the inliers' centroid projected on the plane,
  /// +z = plane.normal, +x = the camera's +x projected on the plane.
  Eigen::Isometry3d T_camera_table = Eigen::Isometry3d::Identity();
  std::vector<int> inliers;       ///< cloud indices within plane_distance (all valid points)
  std::vector<int> hull_samples;  ///< the subset's inliers (cloud indices), for the hull
};

/// `valid` lists the finite points of `cloud`. Uses request.up / plane_angle when up is set,
/// else takes the plane with the most supporting points.
TableDetection detect_table(const Cloud& cloud, const std::vector<int>& valid,
                            const PerceptionRequest& request, const Eigen::Vector3d& viewpoint);

/// Indices of every `step`-th valid point of an organized cloud in both image directions (or
/// of every step*step-th of an unorganized one), so that about `target` points remain.
std::vector<int> strided_subset(const Cloud& cloud, const std::vector<int>& valid, int target);

}  // namespace primgrasp::perception
