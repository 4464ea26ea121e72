#include "box_triangle_distance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "segment_box_parameter.hpp"

namespace primgrasp {
namespace {

/// Replaces `best` by the pair (on_box, on_triangle) when nearer.
void consider(const Eigen::Vector3d& on_box, const Eigen::Vector3d& on_triangle,
              double& best_squared, BoxTriangleNearest& best) {
  const double d2 = (on_triangle - on_box).squaredNorm();
  if (d2 < best_squared) {
    best_squared = d2;
    best.on_box = on_box;
    best.on_triangle = on_triangle;
  }
}

}  // namespace

double box_triangle_gap(const Eigen::Vector3d& half, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, const Eigen::Vector3d& c, double enough) {
  const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
  double gap = std::max((lo - half).maxCoeff(), (-half - hi).maxCoeff());
  if (gap >= enough) return gap;
  // The triangle's normal n: |n| times the gap on it; the square root only when it may win.
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double plane = std::abs(n.dot(a)) - n.cwiseAbs().dot(half);
  if (plane > 0.0) {
    const double nn = n.squaredNorm();
    if (gap <= 0.0 || plane * plane > gap * gap * nn) gap = plane / std::sqrt(nn);
    if (gap >= enough) return gap;
  }
  // The cross products e_k x f of the box's axes e_k and the edges f = q - p (opposite
  // vertex o), written out without the multiplications by zero. p and q project on e_k x f
  // alike, and o lands n_k further along: (e_k x f) . (o - p) = e_k . (f x (o - p)), and
  // f x (o - p) is the normal n for each of the three edges taken in turn. The axes across
  // the box's longest axis first: their box radius is made of the two shorter half extents,
  // so they separate most often, and an early return skips the rest.
  const Eigen::Vector3d* vertices[3] = {&a, &b, &c};
  int order[3] = {0, 1, 2};
  if (half[order[1]] > half[order[0]]) std::swap(order[0], order[1]);
  if (half[order[2]] > half[order[1]]) std::swap(order[1], order[2]);
  if (half[order[1]] > half[order[0]]) std::swap(order[0], order[1]);
  for (const int k : order) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const double h_i = half[i], h_j = half[j];
    const double n_k = n[k];
    const double step_lo = std::min(0.0, n_k), step_hi = std::max(0.0, n_k);
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d& p = *vertices[e];
      const Eigen::Vector3d& q = *vertices[e == 2 ? 0 : e + 1];
      // The axis: component i is -f_j, component j is f_i (e_k x f for e_k = e_x: (0, -f_z,
      // f_y); the cyclic relabelling i = k + 1, j = k + 2 gives the others).
      const double f_i = q[i] - p[i], f_j = q[j] - p[j];
      const double t = f_i * p[j] - f_j * p[i];                    // (e_k x f) . p
      const double r = std::abs(f_j) * h_i + std::abs(f_i) * h_j;  // the box's radius
      const double separation = std::max(t + step_lo - r, -r - t - step_hi);
      if (separation <= 0.0) continue;
      const double length_squared = f_i * f_i + f_j * f_j;
      if (length_squared <= 1e-24) continue;  // f along e_k: the other axes decide
      // The gap on this axis is separation / |axis|: the square root only when it may win.
      if (gap > 0.0 && separation * separation <= gap * gap * length_squared) continue;
      gap = separation / std::sqrt(length_squared);
      if (gap >= enough) return gap;
    }
  }
  return gap;
}

BoxTriangleNearest disjoint_box_triangle_distance(const Eigen::Vector3d& half,
                                                  const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b,
                                                  const Eigen::Vector3d& c, double beyond) {
  // Of two disjoint convex polytopes some nearest pair is vertex-face or edge-edge. A pair
  // with its triangle point inside the triangle has the box's point where the box comes
  // nearest the triangle's plane, on one side of it (were the box across the plane, the point
  // nearest the plane would be on it): the box's support vertex towards the plane, or, when a
  // box edge or face is parallel to the plane and that vertex's foot falls outside the
  // triangle, another nearest pair has its triangle point on an edge. When that foot falls
  // inside, the pair is nearest outright: no point of the triangle is nearer the box than
  // its plane is. Otherwise a nearest pair has its triangle point on an edge of the triangle:
  // that edge's nearest point to the box (three segment-box distances, each skipped when the
  // box is no nearer the edge's bounding box than the best pair so far, or than `beyond`).
  BoxTriangleNearest best;
  double best_squared = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0.0) {
    const double centre = -n.dot(a);  // n . (0 - a): the box centre's side of the plane
    const double radius = n.cwiseAbs().dot(half);
    if (std::abs(centre) > radius) {
      const double side = centre > 0.0 ? 1.0 : -1.0;
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) v[k] = (n[k] * side > 0.0 ? -half[k] : half[k]);
      const Eigen::Vector3d q = v - (n.dot(v - a) / nn) * n;
      if ((b - a).cross(q - a).dot(n) >= 0.0 && (c - b).cross(q - b).dot(n) >= 0.0 &&
          (a - c).cross(q - c).dot(n) >= 0.0) {
        best.on_box = v;
        best.on_triangle = q;
        best.distance = (q - v).norm();
        return best;
      }
    }
  }
  const double beyond_squared = beyond * beyond;
  const Eigen::Vector3d* vertices[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector3d& u = *vertices[e];
    const Eigen::Vector3d& u_next = *vertices[e == 2 ? 0 : e + 1];
    // The box's distance to the edge's bounding box bounds its distance to the edge.
    const Eigen::Vector3d outside =
        (u.cwiseMin(u_next) - half).cwiseMax(-half - u.cwiseMax(u_next)).cwiseMax(0.0);
    if (outside.squaredNorm() >= std::min(best_squared, beyond_squared)) continue;
    const Eigen::Vector3d w = u_next - u;
    const Eigen::Vector3d x = u + segment_box_parameter(half, u, w) * w;
    consider(x.cwiseMax(-half).cwiseMin(half), x, best_squared, best);
  }
  best.distance = std::sqrt(best_squared);
  return best;
}

BoxTriangleNearest box_triangle_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& a,
                                         const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  if (box_triangle_gap(half, a, b, c) > 0.0) return disjoint_box_triangle_distance(half, a, b, c);
  BoxTriangleNearest touching;
  touching.on_triangle = touching.on_box = (a + b + c) / 3.0;
  return touching;
}

}  // namespace primgrasp
