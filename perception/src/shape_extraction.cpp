#include <algorithm>
#include <cmath>
#include <primgrasp/perception/shape_extraction.hpp>

#include "cone_surface.hpp"
#include "shape_refinement.hpp"

namespace primgrasp::perception {

namespace {

// Thresholds shared by every candidate of one cluster.
struct Limits {
  double inlier_distance;
  double cos_alpha;
  double max_radius;
  double min_cone_angle;
  double max_cone_angle;
  Eigen::Vector3d center;  // of the cluster's bounding box
  double diagonal;         // of the cluster's bounding box
};

bool plausible(const ShapeModel& shape, const Limits& limits) {
  if (const auto* sphere = std::get_if<SphereModel>(&shape)) {
    return sphere->radius > 0.0 && sphere->radius <= limits.max_radius;
  }
  if (const auto* cylinder = std::get_if<CylinderModel>(&shape)) {
    return cylinder->radius > 0.0 && cylinder->radius <= limits.max_radius &&
           cylinder->axis.allFinite();
  }
  if (const auto* cone = std::get_if<ConeModel>(&shape)) {
    // A far apex belongs to a cone of tiny angle: that is a cylinder.
    return cone->half_angle >= limits.min_cone_angle && cone->half_angle <= limits.max_cone_angle &&
           (cone->apex - limits.center).norm() < 2.0 * limits.diagonal;
  }
  return std::get<PlaneModel>(shape).normal.allFinite();
}

// A candidate from one minimal set drawn from `pool` (thesis 4.2.2-4.2.5); nullopt when the
// set is degenerate or its own points do not support the shape.
std::optional<ShapeModel> candidate(ShapeType type, const OrientedPoints& cloud,
                                    const std::vector<int>& pool, std::mt19937_64& rng,
                                    const Limits& limits) {
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  const int set_size = type == ShapeType::Cone ? 3 : (type == ShapeType::Plane ? 3 : 2);
  int sample[3];
  for (int i = 0; i < set_size; ++i) sample[i] = pool[pick(rng)];
  const auto& P = cloud.points;
  const auto& N = cloud.normals;
  std::optional<ShapeModel> shape;
  switch (type) {
    case ShapeType::Plane:
      if (auto m = plane_from_points(P[sample[0]], P[sample[1]], P[sample[2]])) shape = *m;
      break;
    case ShapeType::Sphere:
      if (auto m = sphere_from_pairs(P[sample[0]], N[sample[0]], P[sample[1]], N[sample[1]])) {
        shape = *m;
      }
      break;
    case ShapeType::Cylinder:
      if (auto m = cylinder_from_pairs(P[sample[0]], N[sample[0]], P[sample[1]], N[sample[1]])) {
        shape = *m;
      }
      break;
    case ShapeType::Cone:
      if (auto m = cone_from_pairs(P[sample[0]], N[sample[0]], P[sample[1]], N[sample[1]],
                                   P[sample[2]], N[sample[2]])) {
        shape = *m;
      }
      break;
  }
  if (!shape || !plausible(*shape, limits)) return std::nullopt;
  for (int i = 0; i < set_size; ++i) {
    const bool ok = std::visit(
        [&](const auto& m) {
          return supports(m, P[sample[i]], N[sample[i]], limits.inlier_distance, limits.cos_alpha);
        },
        *shape);
    if (!ok) return std::nullopt;
  }
  return shape;
}

// Support of `shape` among `points`, giving up (returning -1) once more than `max_misses`
// points have failed: the candidate cannot reach the score it has to beat.
int support_count(const ShapeModel& shape, const OrientedPoints& cloud,
                  const std::vector<int>& points, const Limits& limits, int max_misses) {
  return std::visit(
      [&](const auto& m) {
        const auto& surface = surface_of(m);
        int hits = 0, misses = 0;
        for (int i : points) {
          if (supports(surface, cloud.points[i], cloud.normals[i], limits.inlier_distance,
                       limits.cos_alpha)) {
            ++hits;
          } else if (++misses > max_misses) {
            return -1;
          }
        }
        return hits;
      },
      shape);
}

struct Scored {
  ShapeModel shape;
  int score = -1;  // -1: no candidate
};

// The best candidate of one type: `iterations` minimal sets scored on `sample`, the best
// `keep` of them counted on all of `pool`.
Scored best_of_type(ShapeType type, const OrientedPoints& cloud, const std::vector<int>& pool,
                    const std::vector<int>& sample, int iterations, const Limits& limits,
                    std::mt19937_64& rng) {
  constexpr std::size_t keep = 3;
  std::vector<Scored> top;  // descending score, at most `keep`
  top.reserve(keep + 1);
  const int sample_size = static_cast<int>(sample.size());
  for (int iteration = 0; iteration < iterations; ++iteration) {
    auto shape = candidate(type, cloud, pool, rng, limits);
    if (!shape) continue;
    const int bar = top.size() < keep ? 0 : top.back().score;
    const int score = support_count(*shape, cloud, sample, limits, sample_size - bar);
    if (score < 0 || (top.size() >= keep && score <= bar)) continue;
    std::size_t at = top.size();
    while (at > 0 && top[at - 1].score < score) --at;
    top.insert(top.begin() + static_cast<std::ptrdiff_t>(at), Scored{*shape, score});
    if (top.size() > keep) top.pop_back();
  }
  Scored best;
  for (auto& scored : top) {
    scored.score = support_count(scored.shape, cloud, pool, limits, static_cast<int>(pool.size()));
    if (scored.score > best.score) best = scored;
  }
  return best;
}

std::vector<int> random_sample(const std::vector<int>& pool, int size, std::mt19937_64& rng) {
  std::vector<int> copy = pool;
  const std::size_t n = std::min<std::size_t>(copy.size(), static_cast<std::size_t>(size));
  for (std::size_t i = 0; i < n; ++i) {
    std::uniform_int_distribution<std::size_t> pick(i, copy.size() - 1);
    std::swap(copy[i], copy[pick(rng)]);
  }
  copy.resize(n);
  return copy;
}

struct Polished {
  bool valid = false;
  ShapeModel model;
  std::vector<int> inliers;
  double quality = 0.0;  // MSAC-style: each inlier weighs by how well it fits
};

// Sum over the inliers of (1 - (d/inlier_distance)^2) (1 - (1 - |cos|)/(1 - cos alpha)): the count
// of inliers, discounted for loose fits, so that a tight cylinder beats a sphere that merely grazes
// the same band of points.
double fit_quality(const ShapeModel& model, const OrientedPoints& cloud,
                   const std::vector<int>& inliers, const Limits& limits) {
  return std::visit(
      [&](const auto& m) {
        const auto& surface = surface_of(m);
        double sum = 0.0;
        for (int i : inliers) {
          const double d = signed_distance(surface, cloud.points[i]) / limits.inlier_distance;
          const double c = std::abs(surface_normal(surface, cloud.points[i]).dot(cloud.normals[i]));
          sum += std::max(0.0, 1.0 - d * d) *
                 std::max(0.0, 1.0 - (1.0 - c) / (1.0 - limits.cos_alpha));
        }
        return sum;
      },
      model);
}

// Complexity level of a type: a type nests the lower levels as limits (a plane is a sphere or
// cylinder of infinite radius, a cylinder a cone of zero angle); sphere and cylinder do not
// nest each other.
int complexity_level(ShapeType type) {
  switch (type) {
    case ShapeType::Plane:
      return 0;
    case ShapeType::Sphere:
    case ShapeType::Cylinder:
      return 1;
    case ShapeType::Cone:
      return 2;
  }
  return 0;
}

std::vector<int> inliers_of(const ShapeModel& model, const OrientedPoints& cloud,
                            const std::vector<int>& pool, const Limits& limits) {
  std::vector<int> inliers;
  std::visit(
      [&](const auto& m) {
        const auto& surface = surface_of(m);
        for (int i : pool) {
          if (supports(surface, cloud.points[i], cloud.normals[i], limits.inlier_distance,
                       limits.cos_alpha)) {
            inliers.push_back(i);
          }
        }
      },
      model);
  return inliers;
}

// The candidate's inliers among `pool`, and with request.refine, least squares on them and the
// refined shape's inliers, twice; a refinement is kept when it explains at least as many
// points and stays plausible.
Polished polish(const ShapeModel& shape, const OrientedPoints& cloud, const std::vector<int>& pool,
                const PerceptionRequest& request, const Limits& limits) {
  Polished out;
  out.valid = true;
  out.model = shape;
  out.inliers = inliers_of(shape, cloud, pool, limits);
  if (!request.refine) {
    out.quality = fit_quality(out.model, cloud, out.inliers, limits);
    return out;
  }

  out.quality = fit_quality(out.model, cloud, out.inliers, limits);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Eigen::Vector3d> points;
    points.reserve(out.inliers.size());
    for (int i : out.inliers) points.push_back(cloud.points[i]);
    const ShapeModel refined = refine_shape(out.model, points, request.refine_iterations);
    if (!plausible(refined, limits)) break;
    auto refined_inliers = inliers_of(refined, cloud, pool, limits);
    // Judged by fit quality, not by the bare count: a slightly wrong shape can catch one
    // more outlier than the least-squares one.
    const double refined_quality = fit_quality(refined, cloud, refined_inliers, limits);
    if (refined_quality < out.quality) break;
    out.model = refined;
    out.inliers = std::move(refined_inliers);
    out.quality = refined_quality;
  }
  return out;
}

}  // namespace

std::vector<int> supporting_points(const ShapeModel& model, const OrientedPoints& cloud,
                                   const std::vector<int>& candidates, double inlier_distance,
                                   double alpha) {
  const double cos_alpha = std::cos(alpha);
  std::vector<int> inliers;
  std::visit(
      [&](const auto& m) {
        const auto& surface = surface_of(m);
        for (int i : candidates) {
          if (supports(surface, cloud.points[i], cloud.normals[i], inlier_distance, cos_alpha)) {
            inliers.push_back(i);
          }
        }
      },
      model);
  return inliers;
}

std::vector<ExtractedShape> extract_shapes(const OrientedPoints& cluster,
                                           const PerceptionRequest& request, std::mt19937_64& rng) {
  std::vector<ExtractedShape> shapes;
  const int total = static_cast<int>(cluster.points.size());
  std::vector<int> remaining;
  Eigen::AlignedBox3d box;
  for (int i = 0; i < total; ++i) {
    box.extend(cluster.points[i]);
    if (cluster.normals[i].allFinite()) remaining.push_back(i);
  }
  if (remaining.size() < 3) return shapes;
  Limits limits;
  limits.inlier_distance = request.inlier_distance;
  limits.cos_alpha = std::cos(request.alpha);
  limits.diagonal = box.diagonal().norm();
  limits.center = box.center();
  limits.max_radius = request.max_radius_ratio * limits.diagonal;
  limits.min_cone_angle = request.min_cone_half_angle;
  limits.max_cone_angle = request.max_cone_half_angle;

  std::vector<ShapeType> types;
  if (request.detect_planes) types.push_back(ShapeType::Plane);
  if (request.detect_spheres) types.push_back(ShapeType::Sphere);
  if (request.detect_cylinders) types.push_back(ShapeType::Cylinder);
  if (request.detect_cones) types.push_back(ShapeType::Cone);
  if (types.empty()) return shapes;

  const double min_remaining = request.th1 * total;
  const double min_support = request.th2 * total;
  int failed_rounds = 0;
  // thesis Algorithm 4.1: until fewer than th1 |P| points remain
  while (static_cast<double>(remaining.size()) >= min_remaining && remaining.size() >= 3) {
    const std::vector<int> sample = random_sample(remaining, request.score_sample, rng);
    // The best candidate of each type, refined before the types compete: a rough cylinder
    // must not lose to a sphere only because RANSAC drew it less well.
    std::vector<Polished> polished_types;  // one per type searched
    std::size_t chosen_index = 0;
    double chosen_rank = -1.0;
    for (ShapeType type : types) {
      const Scored best =
          best_of_type(type, cluster, remaining, sample, request.iterations, limits, rng);
      if (best.score < 0) continue;
      Polished polished = polish(best.shape, cluster, remaining, request, limits);
      // A more complex type must explain clearly more (a can is a cylinder, not a cone of tiny
      // angle; a face is a plane, not a huge sphere): its quality is discounted per level.
      const double rank =
          polished.quality / std::pow(1.0 + request.complexity_margin, complexity_level(type));
      if (rank > chosen_rank) {
        chosen_rank = rank;
        chosen_index = polished_types.size();
      }
      polished_types.push_back(std::move(polished));
    }
    if (polished_types.empty()) {
      if (++failed_rounds >= 2) break;
      continue;
    }
    Polished& chosen = polished_types[chosen_index];
    if (!chosen.valid || static_cast<double>(chosen.inliers.size()) <= min_support) {
      if (++failed_rounds >= 2) break;
      continue;
    }
    const ShapeModel model = chosen.model;
    std::vector<int> inliers = std::move(chosen.inliers);
    std::vector<int> rest;
    rest.reserve(remaining.size() - inliers.size());
    std::set_difference(remaining.begin(), remaining.end(), inliers.begin(), inliers.end(),
                        std::back_inserter(rest));
    remaining = std::move(rest);
    shapes.push_back({model, std::move(inliers)});
  }
  return shapes;
}

}  // namespace primgrasp::perception
