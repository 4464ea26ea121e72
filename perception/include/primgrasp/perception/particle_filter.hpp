#pragma once
/// The pieces of the particle filter over primitives (docs/design.md 3.7, thesis 4.3): noise,
/// the motion model, the normalisation of a group's weights and low-variance resampling.
/// PrimitiveTracker puts them together.
#include <Eigen/Geometry>
#include <primgrasp/objects/primitives.hpp>
#include <random>
#include <vector>

namespace primgrasp::perception {

/// Gaussian noise added to a particle's parameters (standard deviations). Sizes (heights,
/// widths, box edges, cone offsets) stay as detected: the sensor model's counts do not pin
/// an extent that the view does not show, so noise on it would only random-walk.
struct ParticleNoise {
  double position = 1e-3;    ///< m, per axis, on a centre / apex
  double angle = 0.01;       ///< rad, rotation of an axis / normal about a random direction
  double radius = 5e-4;      ///< m, on a sphere's or cylinder's radius
  double half_angle = 5e-3;  ///< rad, on a cone's half-angle
};

/// The primitive with noise drawn from `rng` (the same draws for the same rng state).
/// Radii stay >= 1 mm and half-angles within [0.01, pi/2 - 0.01].
Primitive perturbed(const Primitive& primitive, const ParticleNoise& noise, std::mt19937_64& rng);

/// Thesis eq. 4.39-4.41: the camera moved by M = T_prev^-1 T_curr (the current camera frame
/// in the previous one), so a particle seen in the previous camera frame is, in the current
/// one, p' = M^-1 p (points) and d' = R^-1 d (directions).
Eigen::Isometry3d sensor_motion(const Eigen::Isometry3d& T_world_previous,
                                const Eigen::Isometry3d& T_world_current);
Primitive predicted(const Primitive& particle_previous, const Eigen::Isometry3d& M);

/// Thesis 4.3.3, the normalisation within a group by its best weight, tempered: with support
/// scores s_i (counts, or kernel-weighted counts) and the best s_b, w_i = (s_i / s_b)^(selectivity
/// * sqrt(s_b)). s_i / s_b is the thesis's ratio; the exponent makes a particle that lacks the
/// count's own (Poisson) spread sqrt(s_b) weigh about 1/e of the best, for small and large groups
/// alike, so resampling concentrates the group instead of keeping every particle within a few per
/// cent of the best. All zeros when s_b = 0.
std::vector<double> group_weights(const std::vector<double>& support, double selectivity);

/// Low-variance (systematic) resampling: `count` indices drawn with replacement, index i about
/// count * weights[i] / sum times, from one uniform draw. Weights >= 0 with a positive sum.
std::vector<std::size_t> systematic_resample(const std::vector<double>& weights, std::size_t count,
                                             std::mt19937_64& rng);

}  // namespace primgrasp::perception
