#include "star_shaped_mesh.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace primgrasp::trial {

namespace {

TriangleMesh icosahedron() {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.vertices = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  for (Eigen::Vector3d& v : m.vertices) v.normalize();
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  return m;
}

/// Each triangle into four through its edge midpoints (shared between neighbours), pushed out
/// to the unit sphere.
TriangleMesh subdivide(const TriangleMesh& m) {
  TriangleMesh out;
  out.vertices = m.vertices;
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const std::pair<int, int> key = std::minmax(a, b);
    const auto found = midpoint.find(key);
    if (found != midpoint.end()) return found->second;
    out.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
    const int index = static_cast<int>(out.vertices.size()) - 1;
    midpoint.emplace(key, index);
    return index;
  };
  for (const Eigen::Vector3i& t : m.triangles) {
    const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.triangles.emplace_back(t[0], ab, ca);
    out.triangles.emplace_back(t[1], bc, ab);
    out.triangles.emplace_back(t[2], ca, bc);
    out.triangles.emplace_back(ab, bc, ca);
  }
  return out;
}

}  // namespace

TriangleMesh icosphere(int subdivisions) {
  if (subdivisions < 0 || subdivisions > 7)
    throw std::invalid_argument("icosphere: subdivisions must be in 0..7, got " +
                                std::to_string(subdivisions));
  TriangleMesh m = icosahedron();
  for (int i = 0; i < subdivisions; ++i) m = subdivide(m);
  return m;
}

TriangleMesh star_shaped_mesh(const RadialFunction& radius, const Eigen::Vector3d& center,
                              int subdivisions) {
  TriangleMesh m = icosphere(subdivisions);
  for (Eigen::Vector3d& v : m.vertices) {
    const double r = radius(v);
    if (!(std::isfinite(r) && r > 0.0))
      throw std::invalid_argument("star_shaped_mesh: radius must be finite and positive, got " +
                                  std::to_string(r));
    v = center + r * v;
  }
  return m;
}

double ray_exit_by_bisection(const std::function<bool(const Eigen::Vector3d&)>& inside,
                             const Eigen::Vector3d& center, const Eigen::Vector3d& direction,
                             double t_max) {
  double lo = 0.0, hi = t_max;
  while (hi - lo > 1e-9) {
    const double t = 0.5 * (lo + hi);
    (inside(center + t * direction) ? lo : hi) = t;
  }
  return 0.5 * (lo + hi);
}

}  // namespace primgrasp::trial
