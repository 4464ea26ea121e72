#include "touching_objects.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <utility>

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

// The fraction of `points` within `threshold` m of the best model of PCL's type `model` (a
// circle or a sphere of radius `radii`) that 200 RANSAC iterations find; 0 for fewer than 50.
// At most kConsensusPoints evenly spread points are scored: a fraction is wanted, not a fit,
// and a pot's 11,000 points would take seven times as long for the same answer.
double consensus_fraction(const pcl::PointCloud<pcl::PointXYZ>::Ptr& all, pcl::SacModel model,
                          double threshold, std::pair<double, double> radii) {
  constexpr std::size_t kConsensusPoints = 1500;
  if (all->size() < 50) return 0.0;
  auto points = all;
  if (all->size() > kConsensusPoints) {
    points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    const std::size_t stride = (all->size() + kConsensusPoints - 1) / kConsensusPoints;
    for (std::size_t i = 0; i < all->size(); i += stride) points->push_back((*all)[i]);
  }
  pcl::SACSegmentation<pcl::PointXYZ> ransac;
  ransac.setModelType(model);
  ransac.setMethodType(pcl::SAC_RANSAC);
  ransac.setDistanceThreshold(threshold);
  ransac.setRadiusLimits(radii.first, radii.second);
  ransac.setMaxIterations(200);
  ransac.setInputCloud(points);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  ransac.segment(inliers, coefficients);
  return static_cast<double>(inliers.indices.size()) / static_cast<double>(points->size());
}

// The fraction of the side points of `indices` (heights 10-90 % of their top, so lids stay
// out) that lie within 4 mm of one upright circle (PCL's 2-D circle model on the points in the
// table plane, radius 1.5-15 cm).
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
  return consensus_fraction(flat, pcl::SACMODEL_CIRCLE2D, 0.004, {0.015, 0.15});
}

// The fraction of the points `indices` within 5 mm of one sphere (PCL's sphere model, radius
// 2-15 cm): a bowl's outside and its inside lie on nearly concentric spheres.
double sphere_fraction(const Cloud& cloud, const std::vector<int>& indices) {
  auto points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i : indices) {
    const auto& p = cloud[static_cast<std::size_t>(i)];
    points->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  }
  return consensus_fraction(points, pcl::SACMODEL_SPHERE, 0.005, {0.02, 0.15});
}

// Fraction of the points on one surface for it to be one body; Kinect noise leaves ~10 % off.
constexpr double kOnSurface = 0.8;

// Whether `indices` are the surface of one round body: most of their side points on one
// upright circle (a can, a pot) or most points on one sphere (a bowl).
bool one_round_body(const Cloud& cloud, const Table& table, const std::vector<int>& indices) {
  const double circle = upright_circle_fraction(cloud, table, indices);
  const double sphere = circle >= kOnSurface ? 0.0 : sphere_fraction(cloud, indices);
  return circle >= kOnSurface || sphere >= kOnSurface;
}

// Where an object stands: its centre and reach in the table plane and its height range.
struct Footprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double reach = 0.0;              ///< m, largest distance of a point from `centre` in the plane
  double bottom = 0.0, top = 0.0;  ///< m above the table
};

Footprint footprint(const Cloud& cloud, const Table& table, const std::vector<int>& indices) {
  const Eigen::Vector3d x = table.normal.unitOrthogonal(), y = table.normal.cross(x);
  const auto in_plane = [&](int i) {
    const Eigen::Vector3d p = cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
    return Eigen::Vector2d(x.dot(p), y.dot(p));
  };
  Footprint f;
  f.bottom = std::numeric_limits<double>::infinity();
  f.top = -f.bottom;
  for (int i : indices) {
    f.centre += in_plane(i);
    f.bottom = std::min(f.bottom, height(table, cloud, i));
    f.top = std::max(f.top, height(table, cloud, i));
  }
  f.centre /= static_cast<double>(std::max<std::size_t>(1, indices.size()));
  for (int i : indices) f.reach = std::max(f.reach, (in_plane(i) - f.centre).norm());
  return f;
}

// Two parts that may be one body: their footprints meet and they share most of the lower
// one's height range (a can on a can shares none of it, the inside and the outside of a pot
// share all of it).
bool side_by_side_in_height(const Footprint& a, const Footprint& b) {
  const double shared = std::min(a.top, b.top) - std::max(a.bottom, b.bottom);
  const double lower = std::min(a.top - a.bottom, b.top - b.bottom);
  return (a.centre - b.centre).norm() < a.reach + b.reach + 0.01 && shared > 0.5 * lower;
}

// Which parts may be joined into one round body.
enum class JoinScope {
  kPiecesOfOneCluster,  ///< any two: they touch already
  kAcrossClusters,      ///< only where side_by_side_in_height
};

// Joins parts that are the surface of one round body: LCCP pieces of one cluster (a can cut by
// noise in its surface, a bowl cut where its inside curves away), or across clusters the inside
// and the outside of a pot or a bowl, which the depth edge at the rim leaves apart. Two cans
// side by side are not one round body; across clusters, parts that share no height range
// (stacked cans) or whose footprints are apart stay apart.
void join_parts_of_round_bodies(const Cloud& cloud, const Table& table,
                                std::vector<std::vector<int>>& parts, JoinScope scope) {
  std::vector<Footprint> feet;
  for (const auto& part : parts) feet.push_back(footprint(cloud, table, part));
  const auto may_join = [&](std::size_t a, std::size_t b) {
    return scope == JoinScope::kPiecesOfOneCluster || side_by_side_in_height(feet[a], feet[b]);
  };
  for (bool joined = true; joined && parts.size() > 1;) {
    joined = false;
    for (std::size_t a = 0; a < parts.size() && !joined; ++a) {
      for (std::size_t b = a + 1; b < parts.size() && !joined; ++b) {
        if (!may_join(a, b)) continue;
        std::vector<int> both = parts[a];
        both.insert(both.end(), parts[b].begin(), parts[b].end());
        if (!one_round_body(cloud, table, both)) continue;
        std::sort(both.begin(), both.end());
        parts[a] = std::move(both);
        feet[a] = footprint(cloud, table, parts[a]);
        parts.erase(parts.begin() + static_cast<long>(b));
        feet.erase(feet.begin() + static_cast<long>(b));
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
// where two boxes stand flush). A ball or a round head is not cut: seen from above, its dome
// crowds the points of a few heights like a face (the thesis's cuddly toy's head came out as
// four stacked slabs).
void cut_stacked_objects(const Cloud& cloud, const Table& table, double min_size,
                         std::vector<std::vector<int>>& objects) {
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const double face = stacking_face_height(cloud, table, objects[k], min_size);
    if (face < 0.0 || sphere_fraction(cloud, objects[k]) >= kOnSurface) continue;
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
    join_parts_of_round_bodies(cloud, table, pieces, JoinScope::kPiecesOfOneCluster);
    const double min_size =
        std::max<double>(request.min_cluster_size, request.split_min_fraction * cluster.size());
    cut_stacked_objects(cloud, table, min_size, pieces);
    for (auto& object : pieces) objects.push_back(std::move(object));
  }
  join_parts_of_round_bodies(cloud, table, objects, JoinScope::kAcrossClusters);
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
