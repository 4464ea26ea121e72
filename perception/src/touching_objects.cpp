#include "touching_objects.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "convex_segments.hpp"

namespace primgrasp::perception {

namespace {

Eigen::Vector3d centroid(const Cloud& cloud, const std::vector<int>& indices) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i : indices) sum += cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
  return sum / static_cast<double>(std::max<std::size_t>(1, indices.size()));
}

double height(const Table& table, const Cloud& cloud, int index) {
  return table.normal.dot(cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>()) +
         table.offset;
}

// The fraction of the side points of `indices` (heights 10-90 % of their top, so lids stay
// out) that lie within 4 mm of one upright circle found by RANSAC (PCL's 2-D circle model on
// the points in the table plane); 0 when there are too few.
double upright_circle_fraction(const Cloud& cloud, const Table& table,
                               const std::vector<int>& indices) {
  double top = 0.0;
  for (int i : indices) top = std::max(top, height(table, cloud, i));
  const Eigen::Vector3d x = table.normal.unitOrthogonal(), y = table.normal.cross(x);
  auto flat = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i : indices) {
    const double h = height(table, cloud, i);
    if (h < 0.1 * top || h > 0.9 * top) continue;
    const Eigen::Vector3d p = cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
    flat->push_back(pcl::PointXYZ(static_cast<float>(x.dot(p)), static_cast<float>(y.dot(p)), 0));
  }
  if (flat->size() < 50) return 0.0;
  pcl::SACSegmentation<pcl::PointXYZ> ransac;
  ransac.setModelType(pcl::SACMODEL_CIRCLE2D);
  ransac.setMethodType(pcl::SAC_RANSAC);
  ransac.setDistanceThreshold(0.004);
  ransac.setRadiusLimits(0.015, 0.15);
  ransac.setMaxIterations(200);
  ransac.setInputCloud(flat);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients circle;
  ransac.segment(inliers, circle);
  return static_cast<double>(inliers.indices.size()) / static_cast<double>(flat->size());
}

// Joins pieces of one cluster whose union lies on one upright circle as well as each piece
// does on its own (a can cut by noise in its surface); two cans side by side do not.
void join_pieces_of_one_cylinder(const Cloud& cloud, const Table& table,
                                 std::vector<std::vector<int>>& pieces) {
  constexpr double kOnCircle = 0.8;  // fraction of side points; Kinect noise leaves ~10 % off
  for (bool joined = true; joined && pieces.size() > 1;) {
    joined = false;
    for (std::size_t a = 0; a < pieces.size() && !joined; ++a) {
      for (std::size_t b = a + 1; b < pieces.size() && !joined; ++b) {
        std::vector<int> both = pieces[a];
        both.insert(both.end(), pieces[b].begin(), pieces[b].end());
        if (upright_circle_fraction(cloud, table, both) < kOnCircle) continue;
        std::sort(both.begin(), both.end());
        pieces[a] = std::move(both);
        pieces.erase(pieces.begin() + static_cast<long>(b));
        joined = true;
      }
    }
  }
}

// The height of the horizontal face an object stands on inside `object` (the top of a lower
// box: a dense layer of points with at least `min_above` points more than 1.5 cm above it,
// unlike a lid); none: -1.
double stacking_face_height(const Cloud& cloud, const Table& table, const std::vector<int>& object,
                            double min_above) {
  constexpr double kBin = 0.005;  // m, about twice the sensor's depth noise at 1 m
  std::vector<double> heights;
  for (int i : object) heights.push_back(height(table, cloud, i));
  std::sort(heights.begin(), heights.end());
  const double top = heights.back();
  const auto bins = static_cast<std::size_t>(std::max(1.0, std::ceil(top / kBin)));
  std::vector<int> count(bins + 1, 0);
  for (double h : heights) ++count[static_cast<std::size_t>(std::max(0.0, h / kBin))];
  // The mean layer: a vertical face gives about this many points per bin.
  const double mean = static_cast<double>(object.size()) / static_cast<double>(bins);
  for (std::size_t k = 2; k + 4 < bins; ++k) {
    const double h = (static_cast<double>(k) + 0.5) * kBin;
    const int layer = count[k - 1] + count[k] + count[k + 1];
    if (layer < 6.0 * mean) continue;
    const auto above = heights.end() - std::upper_bound(heights.begin(), heights.end(), h + 0.015);
    if (static_cast<double>(above) >= min_above) return h;
  }
  return -1.0;
}

// An object standing on another's top face is cut off at that face (LCCP sees no concave edge
// where two boxes stand flush).
void cut_stacked_objects(const Cloud& cloud, const Table& table, double min_size,
                         std::vector<std::vector<int>>& objects) {
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const double face = stacking_face_height(cloud, table, objects[k], min_size);
    if (face < 0.0) continue;
    std::vector<int> lower, upper;
    for (int i : objects[k]) (height(table, cloud, i) > face + 0.01 ? upper : lower).push_back(i);
    if (static_cast<double>(lower.size()) < min_size) continue;
    objects[k] = std::move(lower);
    objects.push_back(std::move(upper));  // looked at again: a third box may stand on it
  }
}

// The cluster's pieces: the large ones, then every small piece (and every point no supervoxel
// held) added to the large piece whose centroid is nearest.
std::vector<std::vector<int>> objects_of_cluster(const Cloud& cloud,
                                                 const std::vector<int>& cluster,
                                                 const ConvexSegmentsOptions& options,
                                                 const PerceptionRequest& request) {
  auto pieces = convex_segments(cloud, cluster, options);
  const double min_size =
      std::max<double>(request.min_cluster_size, request.split_min_fraction * cluster.size());
  std::vector<std::vector<int>> large;
  for (auto& piece : pieces) {
    if (static_cast<double>(piece.size()) >= min_size) large.push_back(std::move(piece));
  }
  if (large.size() < 2) return {cluster};
  std::vector<Eigen::Vector3d> centres;
  for (const auto& piece : large) centres.push_back(centroid(cloud, piece));
  std::vector<char> taken(cloud.size(), 0);
  for (const auto& piece : large) {
    for (int i : piece) taken[static_cast<std::size_t>(i)] = 1;
  }
  for (int i : cluster) {
    if (taken[static_cast<std::size_t>(i)]) continue;
    const Eigen::Vector3d p = cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const double d = (centres[k] - p).squaredNorm();
      if (d < best) best = d, nearest = k;
    }
    large[nearest].push_back(i);
  }
  for (auto& piece : large) std::sort(piece.begin(), piece.end());
  return large;
}

}  // namespace

std::vector<std::vector<int>> split_touching_objects(const Cloud& cloud, const Table& table,
                                                     std::vector<std::vector<int>> clusters,
                                                     const PerceptionRequest& request) {
  if (!request.split_touching) return clusters;
  ConvexSegmentsOptions options;
  options.voxel_resolution = static_cast<float>(request.split_voxel);
  options.seed_resolution = static_cast<float>(request.split_seed);
  options.concavity_tolerance = static_cast<float>(request.split_concavity * 180.0 / M_PI);
  std::vector<std::vector<int>> objects;
  for (const auto& cluster : clusters) {
    auto pieces = objects_of_cluster(cloud, cluster, options, request);
    join_pieces_of_one_cylinder(cloud, table, pieces);
    const double min_size =
        std::max<double>(request.min_cluster_size, request.split_min_fraction * cluster.size());
    cut_stacked_objects(cloud, table, min_size, pieces);
    for (auto& object : pieces) objects.push_back(std::move(object));
  }
  std::stable_sort(objects.begin(), objects.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return objects;
}

namespace {

double distance_to_surface(const Cylinder& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d a = c.axis.normalized();
  const Eigen::Vector3d d = p - c.center;
  const double along = d.dot(a);
  const double radial = std::abs((d - along * a).norm() - c.radius);
  const double beyond = std::max(0.0, std::abs(along) - 0.5 * c.height);
  return std::hypot(radial, beyond);
}

bool side_by_side(const Cylinder& a, const Cylinder& b) {
  const Eigen::Vector3d axis = a.axis.normalized();
  if (std::abs(axis.dot(b.axis.normalized())) < std::cos(10.0 * M_PI / 180.0)) return false;
  const Eigen::Vector3d d = b.center - a.center;
  return (d - d.dot(axis) * axis).norm() > 0.8 * (a.radius + b.radius);
}

// The cylinders of `object` that stand side by side with another: the first cylinder and every
// later one side by side with all kept so far. Empty when fewer than two.
std::vector<std::size_t> separate_cylinders(const DetectedObject& object) {
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < object.primitives.size(); ++k) {
    const auto* c = std::get_if<Cylinder>(&object.primitives[k].primitive);
    if (!c) continue;
    bool apart = true;
    for (std::size_t j : kept)
      apart = apart && side_by_side(std::get<Cylinder>(object.primitives[j].primitive), *c);
    if (apart) kept.push_back(k);
  }
  if (kept.size() < 2) kept.clear();
  return kept;
}

std::vector<DetectedObject> split_object(const Cloud& cloud, const DetectedObject& object,
                                         const std::vector<std::size_t>& seeds) {
  std::vector<DetectedObject> parts(seeds.size());
  for (int index : object.indices) {
    const Eigen::Vector3d p =
        cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>();
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < seeds.size(); ++s) {
      const double d =
          distance_to_surface(std::get<Cylinder>(object.primitives[seeds[s]].primitive), p);
      if (d < best) best = d, nearest = s;
    }
    parts[nearest].indices.push_back(index);  // stays ascending
  }
  for (std::size_t k = 0; k < object.primitives.size(); ++k) {
    const auto& detected = object.primitives[k];
    std::size_t owner = 0, most = 0;
    for (std::size_t s = 0; s < parts.size(); ++s) {
      std::vector<int> common;
      std::set_intersection(detected.indices.begin(), detected.indices.end(),
                            parts[s].indices.begin(), parts[s].indices.end(),
                            std::back_inserter(common));
      if (seeds[s] == k) most = std::numeric_limits<std::size_t>::max(), owner = s;
      if (common.size() > most) most = common.size(), owner = s;
    }
    parts[owner].primitives.push_back(detected);
  }
  return parts;
}

}  // namespace

void split_side_by_side_cylinders(const Cloud& cloud, std::vector<DetectedObject>& objects) {
  std::vector<DetectedObject> out;
  for (auto& object : objects) {
    const auto seeds = separate_cylinders(object);
    if (seeds.empty()) {
      out.push_back(std::move(object));
      continue;
    }
    for (auto& part : split_object(cloud, object, seeds)) out.push_back(std::move(part));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.indices.size() > b.indices.size();
  });
  objects = std::move(out);
}

}  // namespace primgrasp::perception
