#pragma once
// Private: the segment-box step of the exact box-triangle and box-primitive distances
// (inline: it is on the mesh descent's hot path).
#include <Eigen/Core>
#include <algorithm>
#include <utility>

namespace primgrasp {

/// The point of the segment u + t w (t in [0, 1]) nearest the box [-h, h]: the squared
/// distance to the box is a convex, continuously differentiable, piecewise quadratic function
/// of t whose pieces end where a coordinate crosses a face plane; its derivative is
/// nondecreasing, so the minimum lies in the first piece where it turns non-negative, where
/// it is one linear equation. Returns t.
inline double segment_box_parameter(const Eigen::Vector3d& h, const Eigen::Vector3d& u,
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
  // At most six: an insertion sort (std::sort here draws a false -Warray-bounds from GCC 12).
  for (int i = 1; i < count; ++i)
    for (int j = i; j > 0 && breaks[j] < breaks[j - 1]; --j) std::swap(breaks[j], breaks[j - 1]);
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

}  // namespace primgrasp
