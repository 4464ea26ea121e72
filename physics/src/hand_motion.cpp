#include "hand_motion.hpp"

#include <algorithm>
#include <cmath>

namespace primgrasp::physics_detail {

namespace {

/// Ramp time and peak speed of the profile over `length`.
void profile(double length, double speed, double acceleration, double& ramp, double& peak) {
  ramp = speed / acceleration;
  peak = speed;
  if (acceleration * ramp * ramp > length) {  // no cruise: a triangle
    ramp = std::sqrt(length / acceleration);
    peak = acceleration * ramp;
  }
}

}  // namespace

double StraightMove::duration() const {
  const double length = (to - from).norm();
  if (length == 0.0) return 0.0;
  double ramp = 0, peak = 0;
  profile(length, speed, acceleration, ramp, peak);
  return 2.0 * ramp + (length - acceleration * ramp * ramp) / peak;
}

Eigen::Vector3d StraightMove::at(double t) const {
  const double length = (to - from).norm();
  const double total = duration();
  if (length == 0.0 || t >= total) return to;
  if (t <= 0.0) return from;
  double ramp = 0, peak = 0;
  profile(length, speed, acceleration, ramp, peak);
  double s = 0.0;
  if (t < ramp)
    s = 0.5 * acceleration * t * t;
  else if (t < total - ramp)
    s = 0.5 * acceleration * ramp * ramp + peak * (t - ramp);
  else
    s = length - 0.5 * acceleration * (total - t) * (total - t);
  return from + (to - from) * (std::clamp(s, 0.0, length) / length);
}

double shake_offset(double t, double amplitude, double frequency, double duration) {
  if (t <= 0.0 || t >= duration) return 0.0;
  const double window = std::sin(M_PI * t / duration);
  return amplitude * std::sin(2.0 * M_PI * frequency * t) * window * window;
}

}  // namespace primgrasp::physics_detail
