#pragma once
/// The arm's motions of the palm: straight moves with a trapezoidal velocity profile, and the
/// shake's windowed sinusoid.
#include <Eigen/Core>

namespace primgrasp::physics_detail {

/// A straight move from `from` to `to`: accelerate at `acceleration` to `speed`, cruise, and
/// decelerate to rest (a triangle when the move is too short to reach `speed`).
struct StraightMove {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
  double speed = 0.1;         ///< m/s, > 0
  double acceleration = 2.0;  ///< m/s^2, > 0

  double duration() const;  ///< s
  /// The position at time t (clamped to [0, duration()]).
  Eigen::Vector3d at(double t) const;
};

/// The shake's displacement at time t of a window of `duration` s: amplitude * sin(2 pi f t)
/// * sin^2(pi t / duration), so it starts and ends at rest; 0 outside the window.
double shake_offset(double t, double amplitude, double frequency, double duration);

}  // namespace primgrasp::physics_detail
