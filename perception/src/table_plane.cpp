#include "table_plane.hpp"

#include <pcl/common/point_tests.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <primgrasp/perception/plane_model.hpp>
#include <random>
#include <sstream>

#include "normals.hpp"

namespace primgrasp::perception {

namespace {

Eigen::Vector3d point_of(const Cloud& cloud, int index) {
  return cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>();
}

// Least-squares plane (PCA) of the given points; the normal keeps the side of `hint`.
PlaneModel fit_plane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& hint) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d normal = solver.eigenvectors().col(0);
  if (normal.dot(hint) < 0.0) normal = -normal;
  return PlaneModel{normal, -normal.dot(mean)};
}

}  // namespace

std::vector<int> strided_subset(const Cloud& cloud, const std::vector<int>& valid, int target) {
  std::vector<int> subset;
  if (valid.empty()) return subset;
  const double ratio = static_cast<double>(valid.size()) / std::max(1, target);
  const int step = std::max(1, static_cast<int>(std::floor(std::sqrt(ratio))));
  if (cloud.isOrganized() && cloud.height > 1) {
    const int width = static_cast<int>(cloud.width);
    for (int v = 0; v < static_cast<int>(cloud.height); v += step) {
      for (int u = 0; u < width; u += step) {
        const int index = v * width + u;
        if (pcl::isFinite(cloud[static_cast<std::size_t>(index)])) subset.push_back(index);
      }
    }
  } else {
    const std::size_t stride = static_cast<std::size_t>(step) * static_cast<std::size_t>(step);
    for (std::size_t i = 0; i < valid.size(); i += stride) subset.push_back(valid[i]);
  }
  return subset;
}

TableDetection detect_table(const Cloud& cloud, const std::vector<int>& valid,
                            const PerceptionRequest& request, const Eigen::Vector3d& viewpoint) {
  TableDetection detection;
  if (valid.size() < 3) {
    detection.reason = "too few finite points for a table plane: " + std::to_string(valid.size()) +
                       " (need at least 3)";
    return detection;
  }
  // Normals only where the table is searched: a strided subset of the cloud.
  const std::vector<int> subset = strided_subset(cloud, valid, request.plane_sample_points);
  Cloud sub_cloud;
  sub_cloud.reserve(subset.size());
  for (int index : subset) sub_cloud.push_back(cloud[static_cast<std::size_t>(index)]);
  const int threads = std::max(1, request.threads);
  const auto sub_normals =
      estimate_normals(sub_cloud, request.normal_neighbours, viewpoint, threads);
  std::vector<Eigen::Vector3d> points(subset.size());
  std::vector<Eigen::Vector3d> normals(subset.size());
  std::vector<int> with_normal;
  for (std::size_t i = 0; i < subset.size(); ++i) {
    points[i] = sub_cloud[i].getVector3fMap().cast<double>();
    normals[i] = sub_normals[i].getNormalVector3fMap().cast<double>();
    if (normals[i].allFinite()) with_normal.push_back(static_cast<int>(i));
  }
  if (with_normal.size() < 3) {
    detection.reason =
        "too few points with normals for a table plane: " + std::to_string(with_normal.size());
    return detection;
  }
  std::optional<Eigen::Vector3d> up;
  if (request.up) up = request.up->normalized();
  const double cos_up = std::cos(request.plane_angle);
  const double cos_normal = std::cos(request.plane_normal_angle);
  const double threshold = request.plane_distance;

  auto count_support = [&](const PlaneModel& plane, std::vector<int>* inliers) {
    int count = 0;
    for (int i : with_normal) {
      if (std::abs(signed_distance(plane, points[i])) < threshold &&
          std::abs(normals[i].dot(plane.normal)) >= cos_normal) {
        ++count;
        if (inliers) inliers->push_back(i);
      }
    }
    return count;
  };

  std::mt19937_64 rng(request.seed);
  std::uniform_int_distribution<std::size_t> pick(0, with_normal.size() - 1);
  std::optional<PlaneModel> best;
  int best_support = 0;
  for (int iteration = 0; iteration < request.plane_iterations; ++iteration) {
    const int a = with_normal[pick(rng)], b = with_normal[pick(rng)], c = with_normal[pick(rng)];
    const auto plane = plane_from_points(points[a], points[b], points[c]);
    if (!plane) continue;
    if (up && std::abs(plane->normal.dot(*up)) < cos_up) continue;  // not horizontal
    // The three point normals confirm the plane (thesis 4.2.4).
    if (std::abs(normals[a].dot(plane->normal)) < cos_normal ||
        std::abs(normals[b].dot(plane->normal)) < cos_normal ||
        std::abs(normals[c].dot(plane->normal)) < cos_normal) {
      continue;
    }
    const int support = count_support(*plane, nullptr);
    if (support > best_support) {
      best_support = support;
      best = plane;
    }
  }
  if (!best || best_support < 3) {
    std::ostringstream reason;
    reason << "no plane found";
    if (up) reason << " within " << request.plane_angle * 180.0 / M_PI << " deg of up";
    reason << " (" << request.plane_iterations << " RANSAC samples on " << with_normal.size()
           << " points)";
    detection.reason = reason.str();
    return detection;
  }
  // Least squares on the subset's inliers, twice (the refit may gain border points).
  PlaneModel plane = *best;
  for (int round = 0; round < 2; ++round) {
    std::vector<int> inliers;
    count_support(plane, &inliers);
    std::vector<Eigen::Vector3d> inlier_points;
    inlier_points.reserve(inliers.size());
    for (int i : inliers) inlier_points.push_back(points[i]);
    if (inlier_points.size() >= 3) plane = fit_plane(inlier_points, plane.normal);
    detection.hull_samples.clear();
    for (int i : inliers) detection.hull_samples.push_back(subset[static_cast<std::size_t>(i)]);
  }
  if (up && std::abs(plane.normal.dot(*up)) < cos_up) {
    detection.reason = "the refined plane is not within plane_angle of up";
    return detection;
  }
  // n points to the camera's side of the table.
  if (signed_distance(plane, viewpoint) < 0.0) {
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  detection.plane.normal = plane.normal;
  detection.plane.offset = plane.offset;

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int index : valid) {
    const Eigen::Vector3d p = point_of(cloud, index);
    if (std::abs(signed_distance(plane, p)) < threshold) {
      detection.inliers.push_back(index);
      centroid += p;
    }
  }
  const double needed = request.plane_min_fraction * static_cast<double>(valid.size());
  if (static_cast<double>(detection.inliers.size()) < needed || detection.inliers.size() < 3) {
    std::ostringstream reason;
    reason << "no dominant plane: the best";
    if (up) reason << " one within " << request.plane_angle * 180.0 / M_PI << " deg of up";
    reason << " holds " << detection.inliers.size() << " of " << valid.size()
           << " points, fewer than plane_min_fraction = " << request.plane_min_fraction;
    detection.reason = reason.str();
    detection.inliers.clear();
    detection.hull_samples.clear();
    return detection;
  }
  centroid /= static_cast<double>(detection.inliers.size());
  const Eigen::Vector3d origin = centroid - signed_distance(plane, centroid) * plane.normal;
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX() - plane.normal.x() * plane.normal;
  if (x_axis.norm() < 1e-6) x_axis = plane.normal.unitOrthogonal();
  x_axis.normalize();
  Eigen::Matrix3d rotation;
  rotation.col(0) = x_axis;
  rotation.col(1) = plane.normal.cross(x_axis);
  rotation.col(2) = plane.normal;
  detection.T_camera_table.linear() = rotation;
  detection.T_camera_table.translation() = origin;
  detection.found = true;
  return detection;
}

}  // namespace primgrasp::perception
