#include "swept_mesh.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace primgrasp::trial {

namespace {

bool is_pole(const Ring& ring) { return ring.size() == 1; }

void check_rings(const std::vector<Ring>& rings) {
  if (rings.size() < 3) throw std::invalid_argument("sweep_rings: needs at least 3 rings");
  if (!is_pole(rings.front()) || !is_pole(rings.back()))
    throw std::invalid_argument("sweep_rings: the first and the last ring must be poles");
  const std::size_t n = rings[1].size();
  if (n < 3) throw std::invalid_argument("sweep_rings: a full ring needs >= 3 points");
  for (std::size_t i = 1; i + 1 < rings.size(); ++i)
    if (rings[i].size() != n)
      throw std::invalid_argument("sweep_rings: ring " + std::to_string(i) + " has " +
                                  std::to_string(rings[i].size()) + " points, ring 1 has " +
                                  std::to_string(n));
}

}  // namespace

TriangleMesh sweep_rings(const std::vector<Ring>& rings) {
  check_rings(rings);
  TriangleMesh mesh;
  std::vector<int> first_index;  // of each ring's first vertex
  for (const Ring& ring : rings) {
    first_index.push_back(static_cast<int>(mesh.vertices.size()));
    mesh.vertices.insert(mesh.vertices.end(), ring.begin(), ring.end());
  }
  const int n = static_cast<int>(rings[1].size());
  auto at = [&](std::size_t ring, int k) { return first_index[ring] + (k % n); };
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    for (int k = 0; k < n; ++k) {
      if (is_pole(rings[i])) {
        // Rings run counter-clockwise about the sweep direction: seen from the start pole
        // (outside, looking along the sweep) they run clockwise, so the fan takes k+1 first.
        mesh.triangles.emplace_back(first_index[i], at(i + 1, k + 1), at(i + 1, k));
      } else if (is_pole(rings[i + 1])) {
        mesh.triangles.emplace_back(at(i, k), at(i, k + 1), first_index[i + 1]);
      } else {
        mesh.triangles.emplace_back(at(i, k), at(i, k + 1), at(i + 1, k + 1));
        mesh.triangles.emplace_back(at(i, k), at(i + 1, k + 1), at(i + 1, k));
      }
    }
  }
  if (!(signed_volume(mesh) > 0.0))
    throw std::invalid_argument(
        "sweep_rings: the swept solid is inside out (rings must run counter-clockwise about "
        "the sweep direction)");
  return mesh;
}

Ring ellipse_ring(const Eigen::Vector3d& center, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                  double a, double b, int segments) {
  Ring ring;
  ring.reserve(static_cast<std::size_t>(segments));
  for (int k = 0; k < segments; ++k) {
    const double t = 2.0 * M_PI * k / segments;
    ring.push_back(center + a * std::cos(t) * u + b * std::sin(t) * v);
  }
  return ring;
}

TriangleMesh sweep_ellipses(const std::vector<EllipseStation>& stations,
                            const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                            const Eigen::Vector3d& u, int segments) {
  const Eigen::Vector3d w = axis.normalized();
  const Eigen::Vector3d uu = (u - u.dot(w) * w).normalized();
  const Eigen::Vector3d v = w.cross(uu);
  std::vector<Ring> rings;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const EllipseStation& s = stations[i];
    if (i > 0 && s.t < stations[i - 1].t)
      throw std::invalid_argument("sweep_ellipses: station " + std::to_string(i) +
                                  ": t must not decrease");
    const Eigen::Vector3d center = origin + s.t * w + s.lift * v;
    if (s.a == 0.0 && s.b == 0.0)
      rings.push_back({center});
    else
      rings.push_back(ellipse_ring(center, uu, v, s.a, s.b, segments));
  }
  return sweep_rings(rings);
}

}  // namespace primgrasp::trial
