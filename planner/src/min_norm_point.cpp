#include "min_norm_point.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace primgrasp::detail {
namespace {

using Points = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Point = Eigen::Matrix<double, 6, 1>;
// At most 7 points are active (affinely independent in 6-D): fixed-capacity storage, so the
// minor cycles allocate nothing.
using Weights = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1>;
using Edges = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;

/// Barycentric coefficients of the point of the affine hull of the columns `set` nearest the
/// origin: s_0 + D c with D = [s_i - s_0], c the least-squares solution (rank-revealing, so
/// a set that is affinely dependent through roundoff still gives a solution).
/// The active set: point indices, at most 7 (one more than 6 affinely independent ones is
/// never added), in fixed storage.
struct ActiveSet {
  std::array<int, 8> index{};
  int size = 0;
  const int* begin() const { return index.data(); }
  const int* end() const { return index.data() + size; }
};

Weights affine_min_norm(const Points& points, const ActiveSet& set) {
  const int k = set.size;
  Weights mu(k);
  if (k == 1) {
    mu(0) = 1.0;
    return mu;
  }
  const Point s0 = points.col(set.index[0]);
  Edges D(6, k - 1);
  for (int i = 1; i < k; ++i) D.col(i - 1) = points.col(set.index[i]) - s0;
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> c =
      Eigen::ColPivHouseholderQR<Edges>(D).solve(-s0);
  mu(0) = 1.0 - c.sum();
  mu.tail(k - 1) = c;
  return mu;
}

/// Wolfe's method; with a finite `certify_above`, returns +infinity as soon as an iterate x
/// proves the distance larger than that (see min_norm_distance_above()). The iterations are
/// the same either way: up to that point, the same floating-point operations.
double wolfe(const Points& points, double certify_above) {
  const Eigen::Index n = points.cols();
  if (n == 0) return std::numeric_limits<double>::infinity();
  const double scale2 = points.colwise().squaredNorm().maxCoeff();
  // Wolfe's tolerances, relative to the largest point: stop when no point improves the
  // current one by more than 1e-12 of it; weights below 1e-12 leave the active set.
  const double stop = 1e-12 * scale2;
  const double weight_floor = 1e-12;

  Eigen::Index start = 0;
  points.colwise().squaredNorm().minCoeff(&start);
  ActiveSet set;
  set.index[0] = static_cast<int>(start);
  set.size = 1;
  // The products with every point, in storage kept per thread (no allocation per cycle).
  thread_local Eigen::Matrix<double, Eigen::Dynamic, 1> products;
  products.resize(n);
  Weights lambda = Weights::Ones(1);
  Point x = points.col(start);

  // Each major cycle strictly decreases |x| in exact arithmetic; the cap guards roundoff.
  for (int major = 0; major < 1000; ++major) {
    const double x2 = x.squaredNorm();
    if (x2 <= stop) return 0.0;  // the origin is (numerically) in the hull
    Eigen::Index best = 0;
    products.noalias() = points.transpose() * x;
    const double most_opposite = products.minCoeff(&best);
    // Every point lies at least most_opposite / |x| along x / |x|: so does the hull.
    if (most_opposite > certify_above * std::sqrt(x2))
      return std::numeric_limits<double>::infinity();
    if (x2 - most_opposite <= stop) break;                            // x is the nearest point
    if (std::find(set.begin(), set.end(), best) != set.end()) break;  // stalled by roundoff
    if (set.size == 7) break;  // 7 affinely independent points span 6-D: cannot grow
    set.index[set.size++] = static_cast<int>(best);
    lambda.conservativeResize(lambda.size() + 1);
    lambda(lambda.size() - 1) = 0.0;

    // Minor cycles: move to the affine minimiser of the set, or as far towards it as the
    // simplex allows, dropping the vertices whose weight reaches zero.
    for (int minor = 0; minor < 8; ++minor) {
      const Weights mu = affine_min_norm(points, set);
      if (mu.minCoeff() > weight_floor) {
        lambda = mu;
        break;
      }
      double theta = 1.0;
      for (Eigen::Index i = 0; i < mu.size(); ++i) {
        if (mu(i) <= weight_floor && lambda(i) - mu(i) > 0.0) {
          theta = std::min(theta, lambda(i) / (lambda(i) - mu(i)));
        }
      }
      lambda = (1.0 - theta) * lambda + theta * mu;
      ActiveSet kept_set;
      Weights kept_lambda(lambda.size());
      for (Eigen::Index i = 0; i < lambda.size(); ++i) {
        if (lambda(i) > weight_floor) {
          kept_lambda(kept_set.size) = lambda(i);
          kept_set.index[kept_set.size++] = set.index[i];
        }
      }
      if (kept_set.size == 0) {  // roundoff: keep the newest point alone
        kept_set.index[0] = set.index[set.size - 1];
        kept_set.size = 1;
        kept_lambda(0) = 1.0;
      }
      set = kept_set;
      lambda = kept_lambda.head(kept_set.size);
      lambda /= lambda.sum();
    }
    Point next = Point::Zero();
    for (int i = 0; i < set.size; ++i) next += lambda(i) * points.col(set.index[i]);
    if (next.squaredNorm() >= x2) break;  // no progress: roundoff floor reached
    x = next;
  }
  return x.norm();
}

}  // namespace

double min_norm_distance(const Points& points) {
  return wolfe(points, std::numeric_limits<double>::infinity());
}

bool min_norm_distance_above(const Points& points, double threshold) {
  if (points.cols() == 0) return true;  // infinity
  const double scale = std::sqrt(points.colwise().squaredNorm().maxCoeff());
  // An iterate proves the distance above `threshold` when every point lies beyond it along
  // the iterate's direction; and above Wolfe's own stop radius (sqrt(1e-12) of the largest
  // point: an iterate within it ends the search at 0, but every iterate is a point of the
  // hull, so none gets within the distance). The factor 1 + 1e-6 covers the roundoff of the
  // products (about 1e-15 of the largest point) many times over.
  const double certify_above = (1.0 + 1e-6) * std::max(threshold, 1e-6 * scale);
  return wolfe(points, certify_above) > threshold;
}

}  // namespace primgrasp::detail
