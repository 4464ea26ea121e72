#include "expanding_polytope.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace primgrasp::detail {
namespace {

using Points = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Point = Eigen::Matrix<double, 6, 1>;
using Ridge = std::array<int, 5>;

struct Facet {
  std::array<int, 6> vertices;  // ascending
  Point normal;                 // unit, pointing away from the interior point
  double offset;                // normal . x = offset on the facet
};

/// The facet through `vertices` (sorted here), oriented away from `interior`. False when the
/// six points are (numerically) flat.
bool make_facet(const Points& points, std::array<int, 6> vertices, const Point& interior,
                double scale, Facet& facet) {
  std::sort(vertices.begin(), vertices.end());
  Eigen::Matrix<double, 6, 5> edges;
  for (int k = 0; k < 5; ++k) edges.col(k) = points.col(vertices[k + 1]) - points.col(vertices[0]);
  const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 5>> qr(edges);
  const double smallest = qr.matrixQR().diagonal().cwiseAbs().minCoeff();
  if (smallest < 1e-13 * scale) return false;
  Point normal = qr.householderQ() * Point::Unit(5);
  double offset = normal.dot(points.col(vertices[0]));
  if (normal.dot(interior) > offset) {
    normal = -normal;
    offset = -offset;
  }
  facet = {vertices, normal, offset};
  return true;
}

/// Seven affinely independent points spanning a large simplex (greedy: each next point is
/// the farthest from the affine hull of those chosen), or empty.
std::optional<std::array<int, 7>> initial_simplex(const Points& points, double scale) {
  std::array<int, 7> chosen{};
  Eigen::Index first = 0;
  points.row(0).maxCoeff(&first);
  chosen[0] = static_cast<int>(first);
  Eigen::Matrix<double, 6, Eigen::Dynamic> basis(6, 0);  // orthonormal, of the chosen edges
  for (int k = 1; k < 7; ++k) {
    double best = -1.0;
    Point best_residual = Point::Zero();
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      Point r = points.col(i) - points.col(chosen[0]);
      r -= basis * (basis.transpose() * r);
      if (r.squaredNorm() > best) {
        best = r.squaredNorm();
        best_residual = r;
        chosen[k] = static_cast<int>(i);
      }
    }
    if (std::sqrt(best) < 1e-9 * scale) return std::nullopt;
    basis.conservativeResize(6, k);
    basis.col(k - 1) = best_residual.normalized();
  }
  return chosen;
}

}  // namespace

std::optional<NearestFacet> nearest_hull_facet(const Points& points) {
  if (points.cols() < 7) return std::nullopt;
  const double scale = std::sqrt(points.colwise().squaredNorm().maxCoeff());
  const auto simplex = initial_simplex(points, scale);
  if (!simplex) return std::nullopt;
  Point interior = Point::Zero();
  for (int v : *simplex) interior += points.col(v) / 7.0;

  std::vector<Facet> facets;
  for (int skip = 0; skip < 7; ++skip) {
    std::array<int, 6> vertices{};
    for (int k = 0, m = 0; k < 7; ++k) {
      if (k != skip) vertices[m++] = (*simplex)[k];
    }
    Facet facet;
    if (!make_facet(points, vertices, interior, scale, facet)) return std::nullopt;
    facets.push_back(facet);
  }

  // A point counts as beyond a facet when farther than this: roundoff of the plane offsets.
  const double tolerance = 1e-12 * scale;
  std::vector<Ridge> ridges;
  std::vector<Facet> kept;
  for (int iteration = 0; iteration < 10000; ++iteration) {
    const auto nearest =
        std::min_element(facets.begin(), facets.end(),
                         [](const Facet& a, const Facet& b) { return a.offset < b.offset; });
    Eigen::Index apex = 0;
    const double support = (nearest->normal.transpose() * points).maxCoeff(&apex);
    if (support - nearest->offset <= tolerance) {
      return NearestFacet{nearest->offset, nearest->normal};
    }
    // Beneath-beyond: remove the facets the new point sees, cone it to their horizon.
    const Point p = points.col(apex);
    ridges.clear();
    kept.clear();
    for (const Facet& facet : facets) {
      if (facet.normal.dot(p) - facet.offset > tolerance) {
        for (int drop = 0; drop < 6; ++drop) {
          Ridge ridge{};
          for (int k = 0, m = 0; k < 6; ++k) {
            if (k != drop) ridge[m++] = facet.vertices[k];
          }
          ridges.push_back(ridge);
        }
      } else {
        kept.push_back(facet);
      }
    }
    std::sort(ridges.begin(), ridges.end());
    for (std::size_t i = 0; i < ridges.size();) {
      std::size_t j = i + 1;
      while (j < ridges.size() && ridges[j] == ridges[i]) ++j;
      if (j - i == 1) {  // shared with a facet that stays: on the horizon
        std::array<int, 6> vertices{};
        std::copy(ridges[i].begin(), ridges[i].end(), vertices.begin());
        vertices[5] = static_cast<int>(apex);
        Facet facet;
        if (!make_facet(points, vertices, interior, scale, facet)) return std::nullopt;
        kept.push_back(facet);
      }
      i = j;
    }
    facets.swap(kept);
  }
  return std::nullopt;
}

}  // namespace primgrasp::detail
