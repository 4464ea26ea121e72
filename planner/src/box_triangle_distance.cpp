#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/planner/box_triangle_distance.hpp>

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
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double norm = n.norm();
  if (norm > 0.0) gap = std::max(gap, (std::abs(n.dot(a)) - n.cwiseAbs().dot(half)) / norm);
  if (gap >= enough) return gap;
  const Eigen::Vector3d edges[3] = {b - a, c - b, a - c};
  for (const Eigen::Vector3d& f : edges) {
    // e_k x f for the box's axes e_k, without the multiplications by zero.
    const Eigen::Vector3d axes[3] = {
        {0.0, -f.z(), f.y()}, {f.z(), 0.0, -f.x()}, {-f.y(), f.x(), 0.0}};
    for (const Eigen::Vector3d& axis : axes) {
      const double length_squared = axis.squaredNorm();
      if (length_squared <= 1e-24) continue;  // f along e_k: the other axes decide
      const double pa = axis.dot(a), pb = axis.dot(b), pc = axis.dot(c);
      const double t_lo = std::min({pa, pb, pc}), t_hi = std::max({pa, pb, pc});
      const double r = axis.cwiseAbs().dot(half);
      // The gap on this axis is separation / |axis|: the square root only when it may win.
      const double separation = std::max(t_lo - r, -r - t_hi);
      if (separation <= 0.0 || (gap > 0.0 && separation * separation <= gap * gap * length_squared))
        continue;
      gap = separation / std::sqrt(length_squared);
      if (gap >= enough) return gap;
    }
  }
  return gap;
}

BoxTriangleNearest disjoint_box_triangle_distance(const Eigen::Vector3d& half,
                                                  const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b,
                                                  const Eigen::Vector3d& c) {
  // Of two disjoint convex polytopes some nearest pair is vertex-face or edge-edge. A pair
  // with its triangle point on an edge of the triangle is that edge's nearest point to the
  // box (three segment-box distances). One with its triangle point inside the triangle has
  // the box's point where the box comes nearest the triangle's plane, on one side of it
  // (were the box across the plane, the point nearest the plane would be on it): the box's
  // support vertex towards the plane, or, when a box edge or face is parallel to the plane
  // and that vertex's foot falls outside the triangle, another nearest pair has its triangle
  // point on an edge.
  BoxTriangleNearest best;
  double best_squared = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d* vertices[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector3d& u = *vertices[e];
    const Eigen::Vector3d w = *vertices[(e + 1) % 3] - u;
    const Eigen::Vector3d x = u + segment_box_parameter(half, u, w) * w;
    consider(x.cwiseMax(-half).cwiseMin(half), x, best_squared, best);
  }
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
          (a - c).cross(q - c).dot(n) >= 0.0)
        consider(v, q, best_squared, best);
    }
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
