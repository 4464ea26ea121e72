#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <unordered_map>
#include <vector>

namespace primgrasp {

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& T_new_old,
                         double scale) {
  TriangleMesh out;
  out.triangles = mesh.triangles;
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) out.vertices.push_back(T_new_old * (scale * v));
  return out;
}

void append(TriangleMesh& a, const TriangleMesh& b) {
  const int base = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  a.triangles.reserve(a.triangles.size() + b.triangles.size());
  for (const Eigen::Vector3i& t : b.triangles)
    a.triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

Eigen::Vector3d face_normal(const TriangleMesh& mesh, int t) {
  const Eigen::Vector3i& f = mesh.triangles[t];
  const Eigen::Vector3d& a = mesh.vertices[f[0]];
  const Eigen::Vector3d& b = mesh.vertices[f[1]];
  const Eigen::Vector3d& c = mesh.vertices[f[2]];
  return (b - a).cross(c - a).normalized();
}

Eigen::AlignedBox3d bounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.extend(v);
  return box;
}

namespace {
std::uint64_t edge_key(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
         static_cast<std::uint32_t>(to);
}
}  // namespace

bool is_closed(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  // Closed and consistently oriented iff each directed edge occurs once and its reverse occurs
  // once too: the directed edges, sorted and without repeats, are the reversed ones sorted.
  // Sorting two flat arrays: a plan builds its mesh objects afresh and checks this each time,
  // and a hash map of the edges was 1% of planning GraspIt!'s mug.
  std::vector<std::uint64_t> directed, reversed;
  directed.reserve(3 * mesh.triangles.size());
  reversed.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
    for (int i = 0; i < 3; ++i) {
      directed.push_back(edge_key(t[i], t[(i + 1) % 3]));
      reversed.push_back(edge_key(t[(i + 1) % 3], t[i]));
    }
  }
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;
  std::sort(reversed.begin(), reversed.end());
  return directed == reversed;
}

int count_edges(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, int> undirected;
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      const int a = t[i], b = t[(i + 1) % 3];
      ++undirected[edge_key(std::min(a, b), std::max(a, b))];
    }
  return static_cast<int>(undirected.size());
}

double signed_volume(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return 0.0;
  // Tetrahedra from a point near the mesh keep the sum well conditioned far from the origin.
  const Eigen::Vector3d ref = mesh.vertices.front();
  double six_v = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    six_v += (mesh.vertices[t[0]] - ref)
                 .dot((mesh.vertices[t[1]] - ref).cross(mesh.vertices[t[2]] - ref));
  return six_v / 6.0;
}

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c, const Eigen::Vector3d& p) {
  // Voronoi regions of the vertices, then of the edges, else the face (barycentric).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (denom == 0.0) return a;  // degenerate triangle: all regions empty
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

double winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  // Van Oosterom and Strackee's solid angle of each triangle seen from p.
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - p;
    const Eigen::Vector3d b = mesh.vertices[t[1]] - p;
    const Eigen::Vector3d c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * M_PI);
}

double signed_distance(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], p);
    best = std::min(best, (q - p).squaredNorm());
  }
  best = std::sqrt(best);
  return winding_number(mesh, p) > 0.5 ? -best : best;
}

}  // namespace primgrasp
