#include <algorithm>
#include <cmath>
#include <primgrasp/physics/positioning_error.hpp>
#include <random>

namespace primgrasp {

namespace {

/// Uniform in [0, 1) from the generator's raw bits (the standard distributions' algorithms
/// differ between libraries; this keeps the samples the same everywhere).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform on the unit sphere (Archimedes: z uniform in [-1, 1]).
Eigen::Vector3d unit_vector(std::mt19937_64& rng) {
  const double z = 2.0 * uniform01(rng) - 1.0, phi = 2.0 * M_PI * uniform01(rng);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace

PlannedGrasp with_positioning_error(const PlannedGrasp& grasp, const PositioningError& error,
                                    const Eigen::Vector3d& direction, const Eigen::Vector3d& axis) {
  PlannedGrasp out = grasp;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(error.angle, axis.normalized()).toRotationMatrix();
  out.pose.linear() = R * grasp.pose.linear();
  out.pose.translation() = grasp.pose.translation() + error.distance * direction.normalized();
  out.approach = R * grasp.approach;
  return out;
}

PlannedGrasp with_sampled_positioning_error(const PlannedGrasp& grasp,
                                            const PositioningError& error, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Eigen::Vector3d direction = unit_vector(rng);
  const Eigen::Vector3d axis = unit_vector(rng);
  return with_positioning_error(grasp, error, direction, axis);
}

}  // namespace primgrasp
