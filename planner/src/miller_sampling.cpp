#include "miller_sampling.hpp"

#include <cmath>

namespace primgrasp {

int floor_mm(double length_m, double unit_mm) {
  return static_cast<int>(std::floor(length_m * 1000.0 / unit_mm + 1e-9));
}

int azimuth_steps(int mode, double radius) {
  switch (mode) {
    case 1:
      return 4 * floor_mm(radius, 100.0) + 4;
    case 2:
      return 8 * floor_mm(radius, 100.0) + 8;
    default:
      return 16 * floor_mm(radius, 50.0) + 16;
  }
}

Eigen::Vector3d azimuth_zero(const Eigen::Matrix3d& frame, const Eigen::Vector3d& axis) {
  for (int column = 0; column < 2; ++column) {
    const Eigen::Vector3d t = frame.col(column) - frame.col(column).dot(axis) * axis;
    if (t.norm() > 0.42) return t.normalized();  // sin 25 deg, as Miller's sampling
  }
  return axis.unitOrthogonal();  // unreachable for an orthonormal frame
}

}  // namespace primgrasp
