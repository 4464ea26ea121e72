#include <pcl/common/point_tests.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/perception/shape_extraction.hpp>
#include <sstream>
#include <thread>

#include "box_from_planes.hpp"
#include "clusters.hpp"
#include "cylinder_caps.hpp"
#include "normals.hpp"
#include "object_points.hpp"
#include "shape_sizes.hpp"
#include "table_plane.hpp"

namespace primgrasp::perception {

namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

// Seed of one cluster's generator: the request's seed mixed with the cluster's rank, so each
// cluster's result does not depend on which thread runs it.
std::uint64_t cluster_seed(std::uint64_t seed, std::size_t cluster) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (cluster + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The primitives of one cluster: shapes (Algorithm 4.1), their sizes, and a box in place of
// two or three perpendicular planes.
std::vector<DetectedPrimitive> cluster_primitives(const OrientedPoints& cluster,
                                                  const std::vector<int>& cloud_indices,
                                                  const PerceptionRequest& request,
                                                  const SizeOptions& sizes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto shapes = extract_shapes(cluster, request, rng);
  std::vector<DetectedPrimitive> primitives;
  std::vector<std::size_t> planes;  // positions in `primitives`
  for (const auto& shape : shapes) {
    std::vector<Eigen::Vector3d> points;
    DetectedPrimitive detected;
    for (int i : shape.inliers) {
      points.push_back(cluster.points[static_cast<std::size_t>(i)]);
      detected.indices.push_back(cloud_indices[static_cast<std::size_t>(i)]);
    }
    detected.primitive = bounded_primitive(shape.model, points, sizes);
    detected.inliers = static_cast<int>(detected.indices.size());
    if (shape_type(shape.model) == ShapeType::Plane) planes.push_back(primitives.size());
    primitives.push_back(std::move(detected));
  }
  // A plane at the end of a cylinder is its cap: one cylinder (a can with its lid).
  for (auto& cylinder_entry : primitives) {
    auto* cylinder = std::get_if<Cylinder>(&cylinder_entry.primitive);
    if (!cylinder) continue;
    for (auto it = planes.begin(); it != planes.end();) {
      auto& plane_entry = primitives[*it];
      const auto& patch = std::get<PlanePatch>(plane_entry.primitive);
      if (plane_entry.inliers > 0 &&
          is_cylinder_cap(*cylinder, patch, request.alpha, 2.0 * request.inlier_distance + 0.005)) {
        *cylinder = with_cap(*cylinder, patch);
        cylinder_entry.indices.insert(cylinder_entry.indices.end(), plane_entry.indices.begin(),
                                      plane_entry.indices.end());
        std::sort(cylinder_entry.indices.begin(), cylinder_entry.indices.end());
        cylinder_entry.inliers = static_cast<int>(cylinder_entry.indices.size());
        plane_entry.inliers = 0;  // merged: dropped below
        plane_entry.indices.clear();
        it = planes.erase(it);
      } else {
        ++it;
      }
    }
  }
  primitives.erase(std::remove_if(primitives.begin(), primitives.end(),
                                  [](const DetectedPrimitive& d) { return d.inliers == 0; }),
                   primitives.end());
  planes.clear();
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    if (std::holds_alternative<PlanePatch>(primitives[k].primitive)) planes.push_back(k);
  }
  if (request.fit_boxes && planes.size() >= 2) {
    std::vector<PlanePatch> faces;
    std::vector<Eigen::Vector3d> points;
    for (std::size_t k : planes) faces.push_back(std::get<PlanePatch>(primitives[k].primitive));
    // The faces of the box: the first plane and those parallel or perpendicular to it.
    const Eigen::Vector3d n0 = faces[0].normal;
    std::vector<std::size_t> members;
    std::vector<PlanePatch> member_faces;
    for (std::size_t j = 0; j < faces.size(); ++j) {
      const double c = std::abs(faces[j].normal.dot(n0));
      if (c < std::sin(request.box_angle) || c > std::cos(request.box_angle)) {
        members.push_back(planes[j]);
        member_faces.push_back(faces[j]);
      }
    }
    // The member faces' points (cloud index -> position in the sorted cluster).
    std::vector<int> indices;
    for (std::size_t k : members) {
      for (int index : primitives[k].indices) {
        indices.push_back(index);
        const auto position = std::lower_bound(cloud_indices.begin(), cloud_indices.end(), index) -
                              cloud_indices.begin();
        points.push_back(cluster.points[static_cast<std::size_t>(position)]);
      }
    }
    if (auto box = box_from_planes(member_faces, points, request.box_angle, sizes.table,
                                   sizes.max_table_gap)) {
      DetectedPrimitive detected;
      detected.primitive = *box;
      std::sort(indices.begin(), indices.end());
      detected.indices = std::move(indices);
      detected.inliers = static_cast<int>(detected.indices.size());
      std::vector<DetectedPrimitive> kept;
      for (std::size_t k = 0; k < primitives.size(); ++k) {
        if (std::find(members.begin(), members.end(), k) == members.end()) {
          kept.push_back(std::move(primitives[k]));
        }
      }
      kept.push_back(std::move(detected));
      primitives = std::move(kept);
    }
  }
  std::stable_sort(
      primitives.begin(), primitives.end(),
      [](const DetectedPrimitive& a, const DetectedPrimitive& b) { return a.inliers > b.inliers; });
  return primitives;
}

}  // namespace

PerceptionResult extract(const Cloud& cloud, const PerceptionRequest& request) {
  validate(request);
  const auto start = Clock::now();
  PerceptionResult result;
  if (cloud.empty()) {
    result.reason = "the cloud is empty";
    return result;
  }
  std::vector<int> valid;
  valid.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (pcl::isFinite(cloud[i])) valid.push_back(static_cast<int>(i));
  }
  if (valid.empty()) {
    result.reason = "the cloud has no finite points (all " + std::to_string(cloud.size()) +
                    " are NaN or infinite)";
    return result;
  }
  const Eigen::Vector3d viewpoint =
      request.viewpoint ? *request.viewpoint : cloud.sensor_origin_.head<3>().cast<double>();
  PerceptionRequest effective = request;
  if (effective.threads == 0) {
    effective.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }

  auto stage = Clock::now();
  const TableDetection table = detect_table(cloud, valid, effective, viewpoint);
  result.times.table_plane = elapsed_ms(stage);
  if (!table.found) {
    result.reason = table.reason;
    result.times.total = elapsed_ms(start);
    return result;
  }
  result.table = table.plane;
  result.T_camera_table = table.T_camera_table;
  result.table_indices = table.inliers;

  stage = Clock::now();
  const std::vector<int> above =
      points_above_table(cloud, valid, table, request.prism_min_height, request.prism_max_height);
  result.times.object_points = elapsed_ms(stage);
  if (above.empty()) {
    std::ostringstream reason;
    reason << "no points between " << request.prism_min_height << " and "
           << request.prism_max_height << " m above the table";
    result.reason = reason.str();
    result.times.total = elapsed_ms(start);
    return result;
  }

  stage = Clock::now();
  auto clusters = euclidean_clusters(cloud, above, request.cluster_tolerance,
                                     request.min_cluster_size, request.max_cluster_size);
  if (request.max_float_height > 0.0) {
    const auto floats = [&](const std::vector<int>& cluster) {
      double lowest = std::numeric_limits<double>::infinity();
      for (int index : cluster) {
        const Eigen::Vector3d p =
            cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>();
        lowest = std::min(lowest, table.plane.normal.dot(p) + table.plane.offset);
      }
      return lowest > request.max_float_height;
    };
    clusters.erase(std::remove_if(clusters.begin(), clusters.end(), floats), clusters.end());
  }
  result.times.clusters = elapsed_ms(stage);
  if (clusters.empty()) {
    result.reason = "no cluster of at least " + std::to_string(request.min_cluster_size) +
                    " points among the " + std::to_string(above.size()) + " points above the table";
    result.times.total = elapsed_ms(start);
    return result;
  }

  // Object normals only for the clusters' points, neighbours among them (not the table).
  stage = Clock::now();
  std::vector<int> object_indices;
  for (const auto& cluster : clusters) {
    object_indices.insert(object_indices.end(), cluster.begin(), cluster.end());
  }
  std::sort(object_indices.begin(), object_indices.end());
  Cloud object_cloud;
  object_cloud.reserve(object_indices.size());
  for (int index : object_indices) object_cloud.push_back(cloud[static_cast<std::size_t>(index)]);
  const auto object_normals =
      estimate_normals(object_cloud, request.normal_neighbours, viewpoint, effective.threads);
  result.times.object_normals = elapsed_ms(stage);

  stage = Clock::now();
  SizeOptions sizes;
  sizes.viewpoint = viewpoint;
  sizes.table = table.plane;
  sizes.standing_angle = request.plane_angle;
  sizes.max_table_gap =
      request.extend_to_table ? request.prism_min_height + 2.0 * request.inlier_distance : 0.0;
  result.objects.resize(clusters.size());
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t c = next++; c < clusters.size(); c = next++) {
      OrientedPoints points;
      for (int index : clusters[c]) {
        // `object_indices` is sorted: the position of a cloud index in it is its normal's.
        const auto position = static_cast<std::size_t>(
            std::lower_bound(object_indices.begin(), object_indices.end(), index) -
            object_indices.begin());
        points.points.push_back(
            cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>());
        points.normals.push_back(
            object_normals[position].getNormalVector3fMap().cast<double>().normalized());
      }
      result.objects[c].indices = clusters[c];
      result.objects[c].primitives =
          cluster_primitives(points, clusters[c], request, sizes, cluster_seed(request.seed, c));
    }
  };
  const int workers = std::min<int>(effective.threads, static_cast<int>(clusters.size()));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
  result.times.shapes = elapsed_ms(stage);
  result.times.total = elapsed_ms(start);
  return result;
}

PerceivedScene to_scene(const PerceptionResult& result) {
  PerceivedScene perceived;
  Scene& scene = perceived.scene;
  scene.frame = "camera";
  scene.table = result.table;
  for (std::size_t i = 0; i < result.objects.size(); ++i) {
    if (result.objects[i].primitives.empty()) continue;
    Object object;
    object.name = "object_" + std::to_string(i);
    for (const auto& detected : result.objects[i].primitives) {
      object.primitives.push_back(detected.primitive);
    }
    scene.objects.push_back(std::move(object));
    perceived.detected_object.push_back(i);
  }
  return perceived;
}

}  // namespace primgrasp::perception
