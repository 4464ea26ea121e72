#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/planner/box_triangle_distance.hpp>

namespace primgrasp {
namespace {

/// The point of the segment u + t w (t in [0, 1]) nearest the box [-h, h]: the squared
/// distance to the box is a convex, continuously differentiable, piecewise quadratic function
/// of t whose pieces end where a coordinate crosses a face plane; its derivative is
/// nondecreasing, so the minimum lies in the first piece where it turns non-negative, where
/// it is one linear equation. Returns t.
double segment_box_parameter(const Eigen::Vector3d& h, const Eigen::Vector3d& u,
                             const Eigen::Vector3d& w) {
  // Half the derivative of the squared distance at t.
  auto slope = [&](double t) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double x = u[k] + t * w[k];
      if (x > h[k])
        s += (x - h[k]) * w[k];
      else if (x < -h[k])
        s += (x + h[k]) * w[k];
    }
    return s;
  };
  if (slope(0.0) >= 0.0) return 0.0;
  double breaks[7];
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    if (w[k] == 0.0) continue;
    for (double bound : {-h[k], h[k]}) {
      const double t = (bound - u[k]) / w[k];
      if (t > 0.0 && t < 1.0) breaks[count++] = t;
    }
  }
  std::sort(breaks, breaks + count);
  breaks[count++] = 1.0;
  double previous = 0.0;
  for (int i = 0; i < count; ++i) {
    const double t_end = breaks[i];
    if (i + 1 < count && slope(t_end) < 0.0) {
      previous = t_end;
      continue;
    }
    // The minimum lies in [previous, t_end]: there the outside coordinates (and the face each
    // is outside of) do not change; the slope is linear and vanishes at num / den.
    const double mid = 0.5 * (previous + t_end);
    double num = 0.0, den = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double x = u[k] + mid * w[k];
      if (x > h[k])
        num += (h[k] - u[k]) * w[k], den += w[k] * w[k];
      else if (x < -h[k])
        num += (-h[k] - u[k]) * w[k], den += w[k] * w[k];
    }
    if (den <= 0.0) return previous;  // flat there: any t of the piece
    return std::clamp(num / den, previous, t_end);
  }
  return 1.0;
}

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
