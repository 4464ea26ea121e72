#include "expanding_polytope.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace primgrasp::detail {
namespace {

using Points = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Point = Eigen::Matrix<double, 6, 1>;

/// A simplicial facet of the growing polytope with its six neighbours: neighbours[k] is the
/// facet across the ridge that omits vertices[k] (quickhull's adjacency), so the horizon of a
/// new point is found by walking from the facet it sees, not by matching all ridges.
struct Facet {
  std::array<int, 6> vertices{};
  std::array<int, 6> neighbours{};
  Point normal;         // unit, pointing away from the interior point
  double offset = 0.0;  // normal . x = offset on the facet
  bool alive = true;
  bool exact = true;  // plane from the QR of its edges, not from its neighbours' planes
};

/// Gives `facet` the vertices and the plane normal . x = offset, flipped if need be so that
/// `interior` lies beneath it.
void set_plane(Facet& facet, const std::array<int, 6>& vertices, const Point& normal, double offset,
               const Point& interior) {
  const bool flip = normal.dot(interior) > offset;
  facet.vertices = vertices;
  facet.normal = flip ? Point(-normal) : normal;
  facet.offset = flip ? -offset : offset;
}

/// The hyperplane through `vertices`, oriented away from `interior`. False when the six
/// points are (numerically) flat: the smallest diagonal of the QR of the edges below 1e-13 of
/// the point scale.
bool facet_plane(const Points& points, const std::array<int, 6>& vertices, const Point& interior,
                 double scale, Facet& facet) {
  Eigen::Matrix<double, 6, 5> edges;
  const Point origin = points.col(vertices[0]);
  for (int k = 0; k < 5; ++k) edges.col(k) = points.col(vertices[k + 1]) - origin;
  // Householder reflections by hand: the normal is the last column of Q, i.e. the unit
  // vector e_6 reflected back through the five reflections; no Q matrix is formed.
  std::array<Point, 5> reflectors;
  std::array<double, 5> betas{};
  for (int k = 0; k < 5; ++k) {
    const auto x = edges.col(k).tail(6 - k);
    const double norm = x.norm();
    if (norm < 1e-13 * scale) return false;  // |R_kk| = norm: flat
    Point v = Point::Zero();
    v.tail(6 - k) = x;
    v(k) += x(0) >= 0.0 ? norm : -norm;
    const double beta = 2.0 / v.tail(6 - k).squaredNorm();
    reflectors[k] = v;
    betas[k] = beta;
    for (int j = k + 1; j < 5; ++j) {
      const double dot = v.tail(6 - k).dot(edges.col(j).tail(6 - k));
      edges.col(j).tail(6 - k) -= beta * dot * v.tail(6 - k);
    }
  }
  Point normal = Point::Unit(5);
  for (int k = 4; k >= 0; --k) {
    const double dot = reflectors[k].tail(6 - k).dot(normal.tail(6 - k));
    normal.tail(6 - k) -= betas[k] * dot * reflectors[k].tail(6 - k);
  }
  set_plane(facet, vertices, normal, normal.dot(origin), interior);
  return true;
}

/// The plane through the horizon ridge between the visible facet `seen` and the hidden
/// facet `hidden`, and the point p: every hyperplane through that ridge has its normal in
/// the span of the two facets' normals, and a h_seen + b h_hidden = 0 (h the heights of p
/// above the two planes) puts p on it. Twenty flops instead of a QR; false when roundoff
/// leaves one of the six vertices farther than 1e-13 of the scale from the plane (nearly
/// coplanar neighbours), and the caller falls back to facet_plane().
bool pencil_plane(const Points& points, const Facet& seen, const Facet& hidden, const Point& p,
                  const std::array<int, 6>& vertices, const Point& interior, double scale,
                  Facet& facet) {
  const double h_seen = seen.normal.dot(p) - seen.offset;
  const double h_hidden = hidden.normal.dot(p) - hidden.offset;
  Point normal = h_seen * hidden.normal - h_hidden * seen.normal;
  const double length = normal.norm();
  if (!(length > 0.0)) return false;
  normal /= length;
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (int v : vertices) {
    const double height = normal.dot(points.col(v));
    low = std::min(low, height);
    high = std::max(high, height);
  }
  if (high - low > 1e-13 * scale) return false;
  set_plane(facet, vertices, normal, 0.5 * (low + high), interior);
  facet.exact = false;
  return true;
}

/// Seven affinely independent points spanning a large simplex (greedy: each next point is
/// the farthest from the affine hull of those chosen), or empty.
std::optional<std::array<int, 7>> initial_simplex(const Points& points, double scale) {
  std::array<int, 7> chosen{};
  Eigen::Index first = 0;
  points.row(0).maxCoeff(&first);
  chosen[0] = static_cast<int>(first);
  // Residuals of all points against the affine hull of those chosen, updated in place by
  // one orthonormal direction per step (modified Gram-Schmidt).
  Points residuals = points.colwise() - points.col(first);
  for (int k = 1; k < 7; ++k) {
    Eigen::Index best = 0;
    const double best_squared = residuals.colwise().squaredNorm().maxCoeff(&best);
    if (std::sqrt(best_squared) < 1e-9 * scale) return std::nullopt;
    chosen[k] = static_cast<int>(best);
    const Point direction = residuals.col(best) / std::sqrt(best_squared);
    residuals -= direction * (direction.transpose() * residuals);
  }
  return chosen;
}

/// The ridges of the new facets that contain the apex, each shared by exactly two new facets:
/// a small open-addressing table keyed by the ridge's four other vertices pairs them.
class ApexRidgeTable {
 public:
  /// Starts a round; `entries` bounds the insertions of the round.
  void clear(std::size_t entries) {
    for (std::size_t slot : used_) keys_[slot] = kEmpty;
    used_.clear();
    std::size_t size = 64;
    while (size < 2 * entries) size *= 2;
    if (size > keys_.size()) {
      keys_.assign(size, kEmpty);
      owners_.resize(size);
    }
  }
  /// Records that `slot` of facet `facet` is the ridge named by `key`; returns the facet
  /// and slot recorded earlier under the same key, or {-1, -1} for the first. A third
  /// facet on one ridge (roundoff broke the surface) gives {-2, -2}.
  std::pair<int, int> pair(std::uint64_t key, int facet, int slot) {
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t i = (key * 0x9E3779B97F4A7C15ull) >> 40 & mask;; i = (i + 1) & mask) {
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        owners_[i] = {facet, slot};
        used_.push_back(i);
        return {-1, -1};
      }
      if (keys_[i] == key) {
        const std::pair<int, int> first = owners_[i];
        if (first.first < 0) return {-2, -2};
        owners_[i] = {-2, -2};  // paired: a third claim is an error
        return first;
      }
    }
  }
  /// Whether every ridge recorded this round was paired.
  bool all_paired() const {
    for (std::size_t slot : used_) {
      if (owners_[slot].first >= 0) return false;
    }
    return true;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::vector<std::uint64_t> keys_;
  std::vector<std::pair<int, int>> owners_;
  std::vector<std::size_t> used_;
};

/// The name of a ridge by four vertex indices (< 2^16), independent of their order.
std::uint64_t ridge_key(std::array<int, 4> v) {
  const auto order = [&v](int a, int b) {
    if (v[a] > v[b]) std::swap(v[a], v[b]);
  };
  order(0, 1);
  order(2, 3);
  order(0, 2);
  order(1, 3);
  order(1, 2);
  return static_cast<std::uint64_t>(v[0]) << 48 | static_cast<std::uint64_t>(v[1]) << 32 |
         static_cast<std::uint64_t>(v[2]) << 16 | static_cast<std::uint64_t>(v[3]);
}

}  // namespace

std::optional<NearestFacet> nearest_hull_facet(const Points& points, double stop_above) {
  // Ridge names pack vertex indices in 16 bits; larger sets go to qhull.
  if (points.cols() < 7 || points.cols() > 65535) return std::nullopt;
  const double scale = std::sqrt(points.colwise().squaredNorm().maxCoeff());
  const auto simplex = initial_simplex(points, scale);
  if (!simplex) return std::nullopt;
  Point interior = Point::Zero();
  for (int v : *simplex) interior += points.col(v) / 7.0;

  std::vector<Facet> facets;
  facets.reserve(512);
  // Facet k omits simplex vertex k; its neighbour across vertex j (j != k) omits j too.
  for (int skip = 0; skip < 7; ++skip) {
    std::array<int, 6> vertices{};
    std::array<int, 6> neighbours{};
    for (int k = 0, m = 0; k < 7; ++k) {
      if (k == skip) continue;
      vertices[m] = (*simplex)[k];
      neighbours[m] = k;
      ++m;
    }
    Facet facet;
    if (!facet_plane(points, vertices, interior, scale, facet)) return std::nullopt;
    facet.neighbours = neighbours;
    facets.push_back(facet);
  }

  using Entry = std::pair<double, int>;  // offset, facet index; dead facets are skipped
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> nearest_first;
  for (int f = 0; f < 7; ++f) nearest_first.emplace(facets[f].offset, f);

  // A point counts as beyond a facet when farther than this: roundoff of the plane offsets.
  const double tolerance = 1e-12 * scale;
  // Per-iteration state, reused: the visible facets and the facets classified this round.
  std::vector<int> visible;
  std::vector<int> stack;
  std::vector<int> stamp;  // iteration in which a facet was classified, per facet
  std::vector<char> seen_beyond;
  ApexRidgeTable apex_ridges;
  Eigen::Matrix<double, 1, Eigen::Dynamic> heights(1, points.cols());
  for (int iteration = 0; iteration < 10000 && !nearest_first.empty(); ++iteration) {
    const int nearest = nearest_first.top().second;
    if (!facets[nearest].alive) {
      nearest_first.pop();
      continue;
    }
    if (facets[nearest].offset > stop_above) {
      // Every facet of the polytope is at least this far: so is the hull's boundary.
      return NearestFacet{facets[nearest].offset, facets[nearest].normal, true};
    }
    Eigen::Index apex = 0;
    heights.noalias() = facets[nearest].normal.transpose() * points;
    const double support = heights.maxCoeff(&apex);
    if (support - facets[nearest].offset <= tolerance) {
      if (!facets[nearest].exact) {
        // The answer's plane from its own vertices, as qhull computes it; the search goes
        // on should that plane differ (it moves by roundoff only).
        Facet& facet = facets[nearest];
        const auto neighbours = facet.neighbours;
        if (!facet_plane(points, facet.vertices, interior, scale, facet)) return std::nullopt;
        facet.neighbours = neighbours;
        facet.exact = true;
        nearest_first.pop();
        nearest_first.emplace(facet.offset, nearest);
        continue;
      }
      return NearestFacet{facets[nearest].offset, facets[nearest].normal};
    }
    // Beneath-beyond: remove the facets the new point sees (a connected set containing the
    // nearest facet), cone the new point to their horizon.
    const Point p = points.col(apex);
    stamp.resize(facets.size(), -1);
    seen_beyond.resize(facets.size(), 0);
    visible.clear();
    stack.assign(1, nearest);
    stamp[nearest] = iteration;
    seen_beyond[nearest] = 1;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      visible.push_back(f);
      for (int g : facets[f].neighbours) {
        if (stamp[g] == iteration) continue;
        stamp[g] = iteration;
        const bool beyond = facets[g].normal.dot(p) - facets[g].offset > tolerance;
        seen_beyond[g] = beyond;
        if (beyond) stack.push_back(g);
      }
    }
    std::size_t horizon = 0;
    for (int f : visible) {
      for (int g : facets[f].neighbours) horizon += !seen_beyond[g];
    }
    apex_ridges.clear(5 * horizon);
    for (int f : visible) {
      for (int k = 0; k < 6; ++k) {
        const int g = facets[f].neighbours[k];
        if (seen_beyond[g]) continue;
        // Horizon ridge: f's vertices without vertices[k]; the new facet puts the apex there.
        std::array<int, 6> vertices = facets[f].vertices;
        vertices[k] = static_cast<int>(apex);
        Facet facet;
        if (!pencil_plane(points, facets[f], facets[g], p, vertices, interior, scale, facet) &&
            !facet_plane(points, vertices, interior, scale, facet)) {
          return std::nullopt;
        }
        const int created = static_cast<int>(facets.size());
        facet.neighbours.fill(-1);
        facet.neighbours[k] = g;
        auto& back = facets[g].neighbours;
        const auto link = std::find(back.begin(), back.end(), f);
        if (link == back.end()) return std::nullopt;  // broken adjacency: give up
        *link = created;
        for (int m = 0; m < 6; ++m) {
          if (m == k) continue;
          std::array<int, 4> others{};
          for (int j = 0, n = 0; j < 6; ++j) {
            if (j != k && j != m) others[n++] = vertices[j];
          }
          const auto [twin, twin_slot] = apex_ridges.pair(ridge_key(others), created, m);
          if (twin == -2) return std::nullopt;  // not a closed simplicial surface
          if (twin >= 0) {
            facet.neighbours[m] = twin;
            facets[twin].neighbours[twin_slot] = created;
          }
        }
        facets.push_back(facet);
        nearest_first.emplace(facet.offset, created);
      }
    }
    for (int f : visible) facets[f].alive = false;
    if (!apex_ridges.all_paired()) return std::nullopt;  // roundoff broke the surface
  }
  return std::nullopt;
}

}  // namespace primgrasp::detail
