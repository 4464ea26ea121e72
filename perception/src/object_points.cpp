#include "object_points.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace primgrasp::perception {

namespace {

/// Signed height of a cloud point above the table plane (m).
double height_above(const Table& table, const CloudPoint& p) {
  return table.normal.dot(p.getVector3fMap().cast<double>()) + table.offset;
}

/// Whether pcl::ConvexHull can take the hull of points on the plane of normal `n`: whether they
/// span an area in the two coordinates it keeps. It keeps x, y unless the normal is within 10
/// degrees of the x or y axis (PCL 1.13, performReconstruction2D), so a plane whose normal is
/// at right angles to z (x = y) projects as a line; and it hands qhull the process's stderr for
/// errors, so samples on one line print qhull's 50-line precision report past any PCL
/// verbosity. Such samples give no hull either way (qhull fails), and are not given to it. The
/// width must exceed 1e-6 of the samples' extent and distance from the origin, far above qhull's
/// roundoff (about 1e-16 of either).
bool hull_input_spans_an_area(const Cloud& points, const Eigen::Vector3d& n) {
  const double kProjectionThreshold = std::cos(0.174532925);  // pcl::ConvexHull's 10 degrees
  const bool x_steep = std::abs(n.x()) > kProjectionThreshold;
  const bool y_steep = std::abs(n.y()) > kProjectionThreshold;
  // The two coordinates kept: x, y; y, z for a normal near x; x, z for one near y (a unit
  // normal is near one axis at most).
  const int a = x_steep ? 1 : 0;
  const int b = x_steep || y_steep ? 2 : 1;
  const auto kept = [&](const CloudPoint& p) {
    const Eigen::Vector3d q = p.getVector3fMap().cast<double>();
    return Eigen::Vector2d(q[a], q[b]);
  };
  const Eigen::Vector2d first = kept(points[0]);
  Eigen::Vector2d farthest = first;
  double scale = first.cwiseAbs().maxCoeff();
  for (const CloudPoint& p : points) {
    const Eigen::Vector2d q = kept(p);
    if ((q - first).squaredNorm() > (farthest - first).squaredNorm()) farthest = q;
    scale = std::max(scale, q.cwiseAbs().maxCoeff());
  }
  const Eigen::Vector2d along = farthest - first;
  const double length = along.norm();
  if (!(length > 1e-9 * scale)) return false;
  double width = 0.0;
  for (const CloudPoint& p : points) {
    const Eigen::Vector2d r = kept(p) - first;
    width = std::max(width, std::abs(along.x() * r.y() - along.y() * r.x()) / length);
  }
  return width > 1e-6 * std::max(length, scale);
}

}  // namespace

std::vector<int> points_above_table(const Cloud& cloud, const std::vector<int>& valid,
                                    const TableDetection& table, double min_height,
                                    double max_height) {
  std::vector<int> above;
  if (!table.found || table.hull_samples.size() < 3) return above;
  const Eigen::Vector3d n = table.plane.normal;
  const double d = table.plane.offset;
  // The table samples projected on the plane, then their 2-D convex hull (qhull via PCL).
  auto projected = std::make_shared<Cloud>();
  projected->reserve(table.hull_samples.size());
  for (int index : table.hull_samples) {
    const Eigen::Vector3d p =
        cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>();
    const Eigen::Vector3d q = p - (n.dot(p) + d) * n;
    projected->push_back(CloudPoint(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                    static_cast<float>(q.z())));
  }
  if (!hull_input_spans_an_area(*projected, n)) return above;
  auto hull = std::make_shared<Cloud>();
  pcl::ConvexHull<CloudPoint> convex_hull;
  convex_hull.setInputCloud(projected);
  convex_hull.setDimension(2);
  convex_hull.reconstruct(*hull);
  if (hull->size() < 3) return above;

  // Only points in the height band go to the prism test (cheap pre-filter on the plane
  // distance, so the polygon test runs on few points).
  auto candidates = std::make_shared<pcl::Indices>();
  for (int index : valid) {
    const double height = height_above(table.plane, cloud[static_cast<std::size_t>(index)]);
    if (height >= min_height && height <= max_height) candidates->push_back(index);
  }
  if (candidates->empty()) return above;
  auto input = std::shared_ptr<const Cloud>(&cloud, [](const Cloud*) {});  // not owned
  pcl::ExtractPolygonalPrismData<CloudPoint> prism;
  prism.setInputCloud(input);
  prism.setIndices(candidates);
  prism.setInputPlanarHull(hull);
  // PCL orients the hull's plane by the viewpoint; heights are then signed towards the camera
  // side. Put the viewpoint far along +n so the sign agrees with ours.
  const Eigen::Vector3d far_side = table.T_camera_table.translation() + 1e3 * n;
  prism.setViewPoint(static_cast<float>(far_side.x()), static_cast<float>(far_side.y()),
                     static_cast<float>(far_side.z()));
  prism.setHeightLimits(min_height, max_height);
  pcl::PointIndices inside;
  prism.segment(inside);
  above.assign(inside.indices.begin(), inside.indices.end());
  std::sort(above.begin(), above.end());
  return above;
}

double table_height_spread(const Cloud& cloud, const TableDetection& table) {
  std::vector<double> heights;
  heights.reserve(table.hull_samples.size());
  for (int index : table.hull_samples)
    heights.push_back(std::abs(height_above(table.plane, cloud[static_cast<std::size_t>(index)])));
  if (heights.empty()) return 0.0;
  const auto middle = heights.begin() + static_cast<long>(heights.size() / 2);
  std::nth_element(heights.begin(), middle, heights.end());
  return 1.4826 * *middle;  // median absolute deviation -> sigma of a Gaussian
}

namespace {

// The cloud's points at `indices` as a cloud of their own, with a kd-tree over it.
struct IndexedPoints {
  std::vector<int> indices;
  std::shared_ptr<Cloud> points = std::make_shared<Cloud>();
  pcl::KdTreeFLANN<CloudPoint> tree;
  void build(const Cloud& cloud) {
    points->reserve(indices.size());
    for (int index : indices) points->push_back(cloud[static_cast<std::size_t>(index)]);
    if (!points->empty()) tree.setInputCloud(points);
  }
};

}  // namespace

std::vector<std::vector<int>> low_points_of_objects(const Cloud& cloud,
                                                    const std::vector<int>& valid,
                                                    const Table& table,
                                                    const std::vector<std::vector<int>>& objects,
                                                    double floor, double ceiling, double step) {
  std::vector<std::vector<int>> low(objects.size());
  IndexedPoints band;  // the candidates: every valid point in the band
  for (int index : valid) {
    const double h = height_above(table, cloud[static_cast<std::size_t>(index)]);
    if (h >= floor && h < ceiling) band.indices.push_back(index);
  }
  IndexedPoints seeds;  // the objects' own points near the band, and whose they are
  std::vector<int> seed_object;
  for (std::size_t o = 0; o < objects.size(); ++o) {
    for (int index : objects[o]) {
      if (height_above(table, cloud[static_cast<std::size_t>(index)]) >= ceiling + step) continue;
      seeds.indices.push_back(index);
      seed_object.push_back(static_cast<int>(o));
    }
  }
  if (band.indices.empty() || seeds.indices.empty()) return low;
  band.build(cloud);
  seeds.build(cloud);
  // First step: each candidate within `step` of an object's points goes to the nearest one.
  std::vector<int> owner(band.indices.size(), -1);
  std::vector<std::size_t> frontier;
  pcl::Indices found(1);
  std::vector<float> squared(1);
  for (std::size_t i = 0; i < band.indices.size(); ++i) {
    if (seeds.tree.nearestKSearch((*band.points)[i], 1, found, squared) < 1) continue;
    if (squared[0] > step * step) continue;
    owner[i] = seed_object[static_cast<std::size_t>(found[0])];
    frontier.push_back(i);
  }
  // Then breadth first through the band, one step per round, in index order (deterministic).
  pcl::Indices near;
  std::vector<float> near_squared;
  while (!frontier.empty()) {
    std::vector<std::size_t> next;
    for (std::size_t i : frontier) {
      band.tree.radiusSearch((*band.points)[i], step, near, near_squared);
      for (const auto j : near) {
        const auto k = static_cast<std::size_t>(j);
        if (owner[k] >= 0) continue;
        owner[k] = owner[i];
        next.push_back(k);
      }
    }
    std::sort(next.begin(), next.end());
    frontier = std::move(next);
  }
  for (std::size_t i = 0; i < band.indices.size(); ++i)
    if (owner[i] >= 0) low[static_cast<std::size_t>(owner[i])].push_back(band.indices[i]);
  return low;
}

}  // namespace primgrasp::perception
