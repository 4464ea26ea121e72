#include "table_plane.hpp"

#include <pcl/common/point_tests.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <primgrasp/perception/plane_model.hpp>
#include <random>
#include <sstream>
#include <string>
#include <utility>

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

/// The strided subset of the cloud the table is searched in, with normals.
struct PlaneSample {
  std::vector<int> subset;               ///< cloud indices
  std::vector<Eigen::Vector3d> points;   ///< per subset entry
  std::vector<Eigen::Vector3d> normals;  ///< per subset entry (NaN where none)
  std::vector<int> with_normal;          ///< subset entries with a finite normal
};

/// The thresholds of a point's support of a plane.
struct SupportTest {
  double distance = 0.0;    ///< |signed distance| below this (plane_distance)
  double cos_normal = 0.0;  ///< |normal . plane normal| at least this (plane_normal_angle)
};

/// Normals only where the table is searched: a strided subset of the cloud.
PlaneSample sample_with_normals(const Cloud& cloud, const std::vector<int>& valid,
                                const PerceptionRequest& request,
                                const Eigen::Vector3d& viewpoint) {
  PlaneSample sample;
  sample.subset = strided_subset(cloud, valid, request.plane_sample_points);
  Cloud sub_cloud;
  sub_cloud.reserve(sample.subset.size());
  for (int index : sample.subset) sub_cloud.push_back(cloud[static_cast<std::size_t>(index)]);
  const int threads = std::max(1, request.threads);
  const auto sub_normals =
      estimate_normals(sub_cloud, request.normal_neighbours, viewpoint, threads);
  sample.points.resize(sample.subset.size());
  sample.normals.resize(sample.subset.size());
  for (std::size_t i = 0; i < sample.subset.size(); ++i) {
    sample.points[i] = sub_cloud[i].getVector3fMap().cast<double>();
    sample.normals[i] = sub_normals[i].getNormalVector3fMap().cast<double>();
    if (sample.normals[i].allFinite()) sample.with_normal.push_back(static_cast<int>(i));
  }
  return sample;
}

/// How many sample points with normals support `plane`; their sample indices into `inliers`.
int count_support(const PlaneSample& sample, const PlaneModel& plane, const SupportTest& test,
                  std::vector<int>* inliers) {
  int count = 0;
  for (int i : sample.with_normal) {
    if (std::abs(signed_distance(plane, sample.points[i])) < test.distance &&
        std::abs(sample.normals[i].dot(plane.normal)) >= test.cos_normal) {
      ++count;
      if (inliers) inliers->push_back(i);
    }
  }
  return count;
}

/// RANSAC over three sample points whose normals confirm their plane (thesis 4.2.4), within
/// plane_angle of `up` when given: the plane of most support and that support.
std::pair<std::optional<PlaneModel>, int> ransac_plane(const PlaneSample& sample,
                                                       const PerceptionRequest& request,
                                                       const std::optional<Eigen::Vector3d>& up,
                                                       const SupportTest& test) {
  const double cos_up = std::cos(request.plane_angle);
  std::mt19937_64 rng(request.seed);
  std::uniform_int_distribution<std::size_t> pick(0, sample.with_normal.size() - 1);
  std::optional<PlaneModel> best;
  int best_support = 0;
  for (int iteration = 0; iteration < request.plane_iterations; ++iteration) {
    const int a = sample.with_normal[pick(rng)], b = sample.with_normal[pick(rng)],
              c = sample.with_normal[pick(rng)];
    const auto plane = plane_from_points(sample.points[a], sample.points[b], sample.points[c]);
    if (!plane) continue;
    if (up && std::abs(plane->normal.dot(*up)) < cos_up) continue;  // not horizontal
    if (std::abs(sample.normals[a].dot(plane->normal)) < test.cos_normal ||
        std::abs(sample.normals[b].dot(plane->normal)) < test.cos_normal ||
        std::abs(sample.normals[c].dot(plane->normal)) < test.cos_normal) {
      continue;
    }
    const int support = count_support(sample, *plane, test, nullptr);
    if (support > best_support) {
      best_support = support;
      best = plane;
    }
  }
  return {best, best_support};
}

/// Least squares on the sample's inliers, twice (the refit may gain border points); the
/// cloud indices of the last inliers into `hull_samples`.
PlaneModel refine_plane(const PlaneSample& sample, PlaneModel plane, const SupportTest& test,
                        std::vector<int>& hull_samples) {
  for (int round = 0; round < 2; ++round) {
    std::vector<int> inliers;
    count_support(sample, plane, test, &inliers);
    std::vector<Eigen::Vector3d> inlier_points;
    inlier_points.reserve(inliers.size());
    for (int i : inliers) inlier_points.push_back(sample.points[i]);
    if (inlier_points.size() >= 3) plane = fit_plane(inlier_points, plane.normal);
    hull_samples.clear();
    for (int i : inliers) hull_samples.push_back(sample.subset[static_cast<std::size_t>(i)]);
  }
  return plane;
}

/// " within A deg of up" when the search had an up direction, else "" (for reasons).
std::string within_up(const std::optional<Eigen::Vector3d>& up, const PerceptionRequest& request,
                      const char* lead) {
  if (!up) return "";
  std::ostringstream text;
  text << lead << request.plane_angle * 180.0 / M_PI << " deg of up";
  return text.str();
}

/// The table frame: origin the centroid's foot on the plane, z the plane normal, x the camera's
/// x projected on the plane.
Eigen::Isometry3d table_frame(const PlaneModel& plane, const Eigen::Vector3d& centroid) {
  const Eigen::Vector3d origin = centroid - signed_distance(plane, centroid) * plane.normal;
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX() - plane.normal.x() * plane.normal;
  if (x_axis.norm() < 1e-6) x_axis = plane.normal.unitOrthogonal();
  x_axis.normalize();
  Eigen::Isometry3d T_camera_table = Eigen::Isometry3d::Identity();
  T_camera_table.linear().col(0) = x_axis;
  T_camera_table.linear().col(1) = plane.normal.cross(x_axis);
  T_camera_table.linear().col(2) = plane.normal;
  T_camera_table.translation() = origin;
  return T_camera_table;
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
  const PlaneSample sample = sample_with_normals(cloud, valid, request, viewpoint);
  if (sample.with_normal.size() < 3) {
    detection.reason = "too few points with normals for a table plane: " +
                       std::to_string(sample.with_normal.size());
    return detection;
  }
  std::optional<Eigen::Vector3d> up;
  if (request.up) up = request.up->normalized();
  const SupportTest test{request.plane_distance, std::cos(request.plane_normal_angle)};
  const auto [best, best_support] = ransac_plane(sample, request, up, test);
  if (!best || best_support < 3) {
    std::ostringstream reason;
    reason << "no plane found" << within_up(up, request, " within ") << " ("
           << request.plane_iterations << " RANSAC samples on " << sample.with_normal.size()
           << " points)";
    detection.reason = reason.str();
    return detection;
  }
  PlaneModel plane = refine_plane(sample, *best, test, detection.hull_samples);
  if (up && std::abs(plane.normal.dot(*up)) < std::cos(request.plane_angle)) {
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
    if (std::abs(signed_distance(plane, p)) < test.distance) {
      detection.inliers.push_back(index);
      centroid += p;
    }
  }
  const double needed = request.plane_min_fraction * static_cast<double>(valid.size());
  if (static_cast<double>(detection.inliers.size()) < needed || detection.inliers.size() < 3) {
    std::ostringstream reason;
    reason << "no dominant plane: the best" << within_up(up, request, " one within ") << " holds "
           << detection.inliers.size() << " of " << valid.size()
           << " points, fewer than plane_min_fraction = " << request.plane_min_fraction;
    detection.reason = reason.str();
    detection.inliers.clear();
    detection.hull_samples.clear();
    return detection;
  }
  centroid /= static_cast<double>(detection.inliers.size());
  detection.T_camera_table = table_frame(plane, centroid);
  detection.found = true;
  return detection;
}

}  // namespace primgrasp::perception
