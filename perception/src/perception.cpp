#include <pcl/common/point_tests.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/perception/shape_extraction.hpp>
#include <sstream>
#include <thread>

#include "box_from_planes.hpp"
#include "clusters.hpp"
#include "cylinder_caps.hpp"
#include "floating_clusters.hpp"
#include "normals.hpp"
#include "object_points.hpp"
#include "occluded_parts.hpp"
#include "shape_sizes.hpp"
#include "supported_shapes.hpp"
#include "table_plane.hpp"
#include "touching_objects.hpp"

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

// The detected primitives of the shapes of one object, sized by their inliers.
std::vector<DetectedPrimitive> sized_primitives(const std::vector<ExtractedShape>& shapes,
                                                const OrientedPoints& object,
                                                const std::vector<int>& cloud_indices,
                                                const SizeOptions& sizes) {
  std::vector<DetectedPrimitive> primitives;
  for (const auto& shape : shapes) {
    std::vector<Eigen::Vector3d> points;
    DetectedPrimitive detected;
    for (int i : shape.inliers) {
      points.push_back(object.points[static_cast<std::size_t>(i)]);
      detected.indices.push_back(cloud_indices[static_cast<std::size_t>(i)]);
    }
    detected.primitive = bounded_primitive(shape.model, points, sizes);
    detected.inliers = static_cast<int>(detected.indices.size());
    primitives.push_back(std::move(detected));
  }
  return primitives;
}

std::vector<std::size_t> plane_positions(const std::vector<DetectedPrimitive>& primitives) {
  std::vector<std::size_t> planes;
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    if (std::holds_alternative<PlanePatch>(primitives[k].primitive)) planes.push_back(k);
  }
  return planes;
}

// The positions of a detected primitive's points (cloud indices) in `object`, whose points are
// those of the ascending `cloud_indices`.
std::vector<Eigen::Vector3d> points_of(const DetectedPrimitive& detected,
                                       const OrientedPoints& object,
                                       const std::vector<int>& cloud_indices) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(detected.indices.size());
  for (int index : detected.indices) {
    const auto position =
        std::lower_bound(cloud_indices.begin(), cloud_indices.end(), index) - cloud_indices.begin();
    points.push_back(object.points[static_cast<std::size_t>(position)]);
  }
  return points;
}

// A plane at the end of a cylinder is its cap: one cylinder (a can with its lid, also when an
// object standing on the lid hides most of it).
void merge_cylinder_caps(std::vector<DetectedPrimitive>& primitives, const OrientedPoints& object,
                         const std::vector<int>& cloud_indices, const PerceptionRequest& request) {
  std::vector<std::size_t> planes = plane_positions(primitives);
  for (auto& cylinder_entry : primitives) {
    auto* cylinder = std::get_if<Cylinder>(&cylinder_entry.primitive);
    if (!cylinder) continue;
    for (auto it = planes.begin(); it != planes.end();) {
      auto& plane_entry = primitives[*it];
      const auto& patch = std::get<PlanePatch>(plane_entry.primitive);
      const double gap = 2.0 * request.inlier_distance + 0.005;
      if (plane_entry.inliers > 0 &&
          (is_cylinder_cap(*cylinder, patch, request.alpha, gap) ||
           is_hidden_cylinder_cap(*cylinder, patch, points_of(plane_entry, object, cloud_indices),
                                  request.alpha, gap))) {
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
}

// The primitives at `members` replaced by one box primitive holding all their points.
void replace_by_box(std::vector<DetectedPrimitive>& primitives,
                    const std::vector<std::size_t>& members, const Box& box) {
  DetectedPrimitive detected;
  detected.primitive = box;
  std::vector<DetectedPrimitive> kept;
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    if (std::find(members.begin(), members.end(), k) == members.end()) {
      kept.push_back(std::move(primitives[k]));
    } else {
      detected.indices.insert(detected.indices.end(), primitives[k].indices.begin(),
                              primitives[k].indices.end());
    }
  }
  std::sort(detected.indices.begin(), detected.indices.end());
  detected.inliers = static_cast<int>(detected.indices.size());
  kept.push_back(std::move(detected));
  primitives = std::move(kept);
}

// True when the plane's centre lies inside `box` grown by `margin` m.
bool touches_box(const PlanePatch& face, const Box& box, double margin) {
  const Eigen::Vector3d local = box.orientation.conjugate() * (face.center - box.center);
  return (local.cwiseAbs() - 0.5 * box.size).maxCoeff() <= margin;
}

// Two or three perpendicular planes -> one box: the first plane and those parallel or
// perpendicular to it are its faces. The other planes that touch that box (the slanted sides
// of a prism, a bevelled edge) are part of the same body: their points widen the box rather
// than stand beside it as slabs.
void replace_planes_by_box(std::vector<DetectedPrimitive>& primitives, const OrientedPoints& object,
                           const std::vector<int>& cloud_indices, const PerceptionRequest& request,
                           const SizeOptions& sizes) {
  constexpr double kTouchMargin = 0.02;  // m: the gap a slanted face leaves to the box's corner
  const std::vector<std::size_t> planes = plane_positions(primitives);
  if (!request.fit_boxes || planes.size() < 2) return;
  const Eigen::Vector3d n0 = std::get<PlanePatch>(primitives[planes[0]].primitive).normal;
  std::vector<std::size_t> members, others;
  std::vector<PlanePatch> member_faces;
  std::vector<Eigen::Vector3d> points;
  for (std::size_t k : planes) {
    const auto& face = std::get<PlanePatch>(primitives[k].primitive);
    const double c = std::abs(face.normal.dot(n0));
    if (c < std::sin(request.box_angle) || c > std::cos(request.box_angle)) {
      members.push_back(k);
      member_faces.push_back(face);
      const auto face_points = points_of(primitives[k], object, cloud_indices);
      points.insert(points.end(), face_points.begin(), face_points.end());
    } else {
      others.push_back(k);
    }
  }
  auto box =
      box_from_planes(member_faces, points, request.box_angle, sizes.table, sizes.max_table_gap);
  if (!box) return;
  bool widened = false;
  for (std::size_t k : others) {
    if (!touches_box(std::get<PlanePatch>(primitives[k].primitive), *box, kTouchMargin)) continue;
    members.push_back(k);
    const auto face_points = points_of(primitives[k], object, cloud_indices);
    points.insert(points.end(), face_points.begin(), face_points.end());
    widened = true;
  }
  if (widened) {
    box =
        box_from_planes(member_faces, points, request.box_angle, sizes.table, sizes.max_table_gap);
    if (!box) return;
  }
  replace_by_box(primitives, members, *box);
}

// A primitive larger than the object's points allow is a phantom (a sphere through a can's
// rim and the far edge of its lid): it describes no object.
void drop_phantoms(std::vector<DetectedPrimitive>& primitives, const OrientedPoints& object,
                   double margin) {
  primitives.erase(std::remove_if(primitives.begin(), primitives.end(),
                                  [&](const DetectedPrimitive& d) {
                                    return is_phantom(d.primitive, object.points, margin);
                                  }),
                   primitives.end());
}

// An object seen by faces alone (no two perpendicular), or by one face whose other primitives
// lie over it (the rounded edges of a sponge fitted as a cone), is the box of its largest face,
// sized by its points: never a slab of a face. Its other primitives' points join the box.
void box_of_faces(std::vector<DetectedPrimitive>& primitives, const OrientedPoints& object,
                  const std::vector<int>& cloud_indices, const SizeOptions& sizes) {
  constexpr double kEdgeMargin = 0.01;   // m: a rounded edge bulges this far past the face
  constexpr double kOverFraction = 0.9;  // of a primitive's points over the face
  if (!sizes.table || primitives.empty()) return;
  std::size_t largest = 0;
  for (std::size_t k = 0; k < primitives.size(); ++k)
    if (primitives[k].inliers > primitives[largest].inliers) largest = k;
  const auto* face = std::get_if<PlanePatch>(&primitives[largest].primitive);
  if (!face) return;
  for (const auto& d : primitives) {
    if (std::holds_alternative<PlanePatch>(d.primitive)) continue;
    if (std::holds_alternative<Box>(d.primitive)) return;
    // A cylinder as wide as the face is the body under its lid, not a rounded edge.
    const auto* cylinder = std::get_if<Cylinder>(&d.primitive);
    if (cylinder && 2.0 * cylinder->radius > 0.7 * std::min(face->width, face->height)) return;
    if (!within_footprint(*face, points_of(d, object, cloud_indices), kEdgeMargin, kOverFraction))
      return;
  }
  const auto box =
      box_of_face(*face, object.points, *sizes.table, sizes.standing_angle, sizes.max_table_gap);
  if (!box) return;
  std::vector<std::size_t> all(primitives.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  replace_by_box(primitives, all, *box);
}

// The points' main direction across the table normal `up` (the long side of a lying case).
Eigen::Vector3d horizontal_direction(const std::vector<Eigen::Vector3d>& points,
                                     const Eigen::Vector3d& up) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(std::max<std::size_t>(1, points.size()));
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d q = (p - mean) - (p - mean).dot(up) * up;
    covariance += q * q.transpose();
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(2);
}

// The positions in `cloud_indices` of the points of an object that no primitive but
// primitives[k] holds: its own inliers and the points every primitive left over (the rounded
// ends of a case beside the cylinder fitted to its top).
std::vector<std::size_t> positions_not_held_by_others(
    const std::vector<DetectedPrimitive>& primitives, std::size_t k,
    const std::vector<int>& cloud_indices) {
  std::vector<char> held(cloud_indices.size(), 0);
  for (std::size_t j = 0; j < primitives.size(); ++j) {
    if (j == k) continue;
    for (int index : primitives[j].indices) {
      const auto position = std::lower_bound(cloud_indices.begin(), cloud_indices.end(), index) -
                            cloud_indices.begin();
      held[static_cast<std::size_t>(position)] = 1;
    }
  }
  std::vector<std::size_t> positions;
  for (std::size_t i = 0; i < cloud_indices.size(); ++i)
    if (!held[i]) positions.push_back(i);
  return positions;
}

// A primitive that reaches under the table by more than sizes.max_table_gap does not describe
// its object, which rests on the table: the cylinder fitted to the flat top of a spectacle case
// (its axis below the table, thesis 5.4), a cone tilted into the table along a flattened tube.
// It becomes the box standing on the table, long side along its axis, of the points no other
// primitive holds: its inliers alone cover only the part the shape fits (the case's middle,
// not its rounded ends, 30 mm of 160 short).
void replace_sunken_primitives(std::vector<DetectedPrimitive>& primitives,
                               const OrientedPoints& object, const std::vector<int>& cloud_indices,
                               const SizeOptions& sizes) {
  if (!sizes.table || sizes.max_table_gap <= 0.0) return;
  const Eigen::Vector3d up = sizes.table->normal.normalized();
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    auto& detected = primitives[k];
    if (std::holds_alternative<Box>(detected.primitive) ||
        depth_below_table(detected.primitive, *sizes.table) <= sizes.max_table_gap)
      continue;
    const auto positions = positions_not_held_by_others(primitives, k, cloud_indices);
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i : positions) points.push_back(object.points[i]);
    Eigen::Vector3d across = horizontal_direction(points, up);
    if (const auto* c = std::get_if<Cylinder>(&detected.primitive)) across = c->axis;
    if (const auto* c = std::get_if<Cone>(&detected.primitive)) across = c->axis;
    const auto box = standing_box(points, *sizes.table, across, std::nullopt, false,
                                  std::numeric_limits<double>::infinity());
    if (!box) continue;
    detected.primitive = *box;
    detected.indices.clear();
    for (std::size_t i : positions) detected.indices.push_back(cloud_indices[i]);
    detected.inliers = static_cast<int>(detected.indices.size());
  }
}

// The primitives of one object: shapes (Algorithm 4.1), their sizes, phantoms dropped, caps
// merged into their cylinders, a box in place of two or three perpendicular planes or of the
// faces alone, a box in place of a shape sunk into the table; most inliers first.
std::vector<DetectedPrimitive> object_primitives(const OrientedPoints& object,
                                                 const std::vector<int>& cloud_indices,
                                                 const PerceptionRequest& request,
                                                 const SizeOptions& sizes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto primitives =
      sized_primitives(extract_shapes(object, request, rng), object, cloud_indices, sizes);
  drop_phantoms(primitives, object, 2.0 * request.inlier_distance);
  merge_cylinder_caps(primitives, object, cloud_indices, request);
  replace_planes_by_box(primitives, object, cloud_indices, request, sizes);
  box_of_faces(primitives, object, cloud_indices, sizes);
  replace_sunken_primitives(primitives, object, cloud_indices, sizes);
  std::stable_sort(
      primitives.begin(), primitives.end(),
      [](const DetectedPrimitive& a, const DetectedPrimitive& b) { return a.inliers > b.inliers; });
  return primitives;
}

std::vector<int> finite_indices(const Cloud& cloud) {
  std::vector<int> valid;
  valid.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (pcl::isFinite(cloud[i])) valid.push_back(static_cast<int>(i));
  }
  return valid;
}

// The objects' points with their normals, neighbours among the objects' points only (not the
// table); `indices` ascending, normals[k] that of cloud index indices[k].
struct ObjectNormals {
  std::vector<int> indices;
  pcl::PointCloud<pcl::Normal> normals;
};

ObjectNormals object_normals(const Cloud& cloud, const std::vector<std::vector<int>>& objects,
                             const Eigen::Vector3d& viewpoint, int neighbours, int threads) {
  ObjectNormals out;
  for (const auto& object : objects)
    out.indices.insert(out.indices.end(), object.begin(), object.end());
  std::sort(out.indices.begin(), out.indices.end());
  Cloud object_cloud;
  object_cloud.reserve(out.indices.size());
  for (int index : out.indices) object_cloud.push_back(cloud[static_cast<std::size_t>(index)]);
  out.normals = estimate_normals(object_cloud, neighbours, viewpoint, threads);
  return out;
}

OrientedPoints oriented_points(const Cloud& cloud, const std::vector<int>& object,
                               const ObjectNormals& normals) {
  OrientedPoints points;
  for (int index : object) {
    const auto position = static_cast<std::size_t>(
        std::lower_bound(normals.indices.begin(), normals.indices.end(), index) -
        normals.indices.begin());
    points.points.push_back(cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>());
    points.normals.push_back(
        normals.normals[position].getNormalVector3fMap().cast<double>().normalized());
  }
  return points;
}

// Each object's primitives, objects shared out to `threads` workers (each object's generator
// is seeded by its rank, so the result does not depend on the thread count).
void fit_objects(const Cloud& cloud, const std::vector<std::vector<int>>& objects,
                 const ObjectNormals& normals, const PerceptionRequest& request,
                 const SizeOptions& sizes, int threads, std::vector<DetectedObject>& out) {
  out.resize(objects.size());
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t c = next++; c < objects.size(); c = next++) {
      out[c].indices = objects[c];
      out[c].primitives = object_primitives(oriented_points(cloud, objects[c], normals), objects[c],
                                            request, sizes, cluster_seed(request.seed, c));
    }
  };
  const int workers = std::min<int>(threads, static_cast<int>(objects.size()));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
}

// Parts of one object that a nearer object cuts in two (occluded_parts) become one object
// again, its primitives fitted on all its points; objects stay largest first.
void join_occluded_parts(const Cloud& cloud, const ObjectNormals& normals,
                         const PerceptionRequest& request, const SizeOptions& sizes,
                         std::vector<DetectedObject>& objects) {
  for (auto parts = occluded_parts(cloud, objects, *sizes.table, sizes.viewpoint); parts;
       parts = occluded_parts(cloud, objects, *sizes.table, sizes.viewpoint)) {
    const auto [a, b] = *parts;
    std::vector<int> both;
    std::merge(objects[a].indices.begin(), objects[a].indices.end(), objects[b].indices.begin(),
               objects[b].indices.end(), std::back_inserter(both));
    objects[a].primitives = object_primitives(oriented_points(cloud, both, normals), both, request,
                                              sizes, cluster_seed(request.seed, a));
    objects[a].indices = std::move(both);
    objects.erase(objects.begin() + static_cast<long>(b));
  }
  std::stable_sort(objects.begin(), objects.end(), [](const auto& x, const auto& y) {
    return x.indices.size() > y.indices.size();
  });
}

// An object's parts below the object points' floor (request.prism_min_height) that stand out
// of the table's noise, as a lying tube's flat crimped end 3-4 mm high (70 mm of its 160), widen
// its box standing on the table. They join no object's points: too few and too flat for a
// shape, and the segmentation is the clusters'.
void widen_boxes_over_low_points(const Cloud& cloud, const std::vector<int>& valid,
                                 const TableDetection& table, const PerceptionRequest& request,
                                 const SizeOptions& sizes, std::vector<DetectedObject>& objects) {
  // A table point's height exceeds 3.5 sigma once in 4000 (one-sided Gaussian): stray ones do
  // not chain out from an object at steps of half the cluster tolerance.
  constexpr double kNoiseSpreads = 3.5;
  constexpr double kLowestFloor = 0.002;  // m: below, even a noiseless table's roughness
  const double floor = std::max(kLowestFloor, kNoiseSpreads * table_height_spread(cloud, table));
  if (floor >= request.prism_min_height || sizes.max_table_gap <= 0.0 || objects.empty()) return;
  std::vector<std::vector<int>> object_indices;
  for (const auto& object : objects) object_indices.push_back(object.indices);
  const auto low = low_points_of_objects(cloud, valid, table.plane, object_indices, floor,
                                         request.prism_min_height, 0.5 * request.cluster_tolerance);
  for (std::size_t o = 0; o < objects.size(); ++o) {
    if (low[o].empty()) continue;
    std::vector<Eigen::Vector3d> points;
    for (int index : low[o])
      points.push_back(cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>());
    for (auto& detected : objects[o].primitives) {
      if (const auto* box = std::get_if<Box>(&detected.primitive))
        detected.primitive = widened_over_low_points(*box, points, table.plane,
                                                     sizes.standing_angle, sizes.max_table_gap);
    }
  }
}

}  // namespace

PerceptionResult extract(const Cloud& cloud, const PerceptionRequest& request) {
  validate(request);
  const auto start = Clock::now();
  PerceptionResult result;
  const auto finish = [&](std::string reason) {
    result.reason = std::move(reason);
    result.times.total = elapsed_ms(start);
    return result;
  };
  if (cloud.empty()) return finish("the cloud is empty");
  const std::vector<int> valid = finite_indices(cloud);
  if (valid.empty()) {
    return finish("the cloud has no finite points (all " + std::to_string(cloud.size()) +
                  " are NaN or infinite)");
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
  if (!table.found) return finish(table.reason);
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
    return finish(reason.str());
  }

  stage = Clock::now();
  auto clusters = euclidean_clusters(cloud, above, request.cluster_tolerance,
                                     request.min_cluster_size, request.max_cluster_size);
  remove_floating_clusters(cloud, table.plane, viewpoint, request.max_float_height, clusters);
  result.times.clusters = elapsed_ms(stage);
  if (clusters.empty()) {
    return finish("no cluster of at least " + std::to_string(request.min_cluster_size) +
                  " points among the " + std::to_string(above.size()) + " points above the table");
  }

  stage = Clock::now();
  const auto objects = split_touching_objects(cloud, table.plane, std::move(clusters), request);
  result.times.split = elapsed_ms(stage);

  stage = Clock::now();
  const ObjectNormals normals =
      object_normals(cloud, objects, viewpoint, request.normal_neighbours, effective.threads);
  result.times.object_normals = elapsed_ms(stage);

  stage = Clock::now();
  SizeOptions sizes;
  sizes.viewpoint = viewpoint;
  sizes.table = table.plane;
  sizes.standing_angle = request.plane_angle;
  sizes.max_table_gap =
      request.extend_to_table ? request.prism_min_height + 2.0 * request.inlier_distance : 0.0;
  fit_objects(cloud, objects, normals, request, sizes, effective.threads, result.objects);
  if (request.split_touching) {
    split_side_by_side_cylinders(cloud, result.objects);
    join_occluded_parts(cloud, normals, request, sizes, result.objects);
  }
  widen_boxes_over_low_points(cloud, valid, table, request, sizes, result.objects);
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
