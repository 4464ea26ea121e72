#include <algorithm>
#include <cmath>
#include <primgrasp/objects/overloaded.hpp>
#include <primgrasp/perception/particle_filter.hpp>

namespace primgrasp::perception {

namespace {

Eigen::Vector3d gaussian3(double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const double x = normal(rng), y = normal(rng), z = normal(rng);
  return sigma * Eigen::Vector3d(x, y, z);
}

double gaussian(double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return sigma * normal(rng);
}

// A small random rotation: rotation vector with N(0, sigma^2) components.
Eigen::Matrix3d small_rotation(double sigma, std::mt19937_64& rng) {
  const Eigen::Vector3d omega = gaussian3(sigma, rng);
  const double angle = omega.norm();
  if (!(angle > 0.0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

}  // namespace

Primitive perturbed(const Primitive& primitive, const ParticleNoise& noise, std::mt19937_64& rng) {
  constexpr double kMinRadius = 1e-3;
  constexpr double kAngleMargin = 0.01;
  return std::visit(
      Overloaded{
          [&](const Sphere& s) -> Primitive {
            Sphere out = s;
            out.center += gaussian3(noise.position, rng);
            out.radius = std::max(kMinRadius, s.radius + gaussian(noise.radius, rng));
            return out;
          },
          [&](const Cylinder& c) -> Primitive {
            Cylinder out = c;
            out.center += gaussian3(noise.position, rng);
            out.axis = (small_rotation(noise.angle, rng) * c.axis).normalized();
            out.radius = std::max(kMinRadius, c.radius + gaussian(noise.radius, rng));
            return out;
          },
          [&](const Cone& c) -> Primitive {
            Cone out = c;
            out.apex += gaussian3(noise.position, rng);
            out.axis = (small_rotation(noise.angle, rng) * c.axis).normalized();
            out.half_angle = std::clamp(c.half_angle + gaussian(noise.half_angle, rng),
                                        kAngleMargin, 0.5 * M_PI - kAngleMargin);
            return out;
          },
          [&](const Box& b) -> Primitive {
            Box out = b;
            out.center += gaussian3(noise.position, rng);
            out.orientation =
                (Eigen::Quaterniond(small_rotation(noise.angle, rng)) * b.orientation).normalized();
            return out;
          },
          [&](const PlanePatch& p) -> Primitive {
            PlanePatch out = p;
            out.center += gaussian3(noise.position, rng);
            const Eigen::Matrix3d R = small_rotation(noise.angle, rng);
            out.normal = (R * p.normal).normalized();
            // Keep x_axis exactly perpendicular to the normal after rounding.
            out.x_axis = (R * p.x_axis - (R * p.x_axis).dot(out.normal) * out.normal).normalized();
            return out;
          }},
      primitive);
}

Eigen::Isometry3d sensor_motion(const Eigen::Isometry3d& T_world_previous,
                                const Eigen::Isometry3d& T_world_current) {
  return T_world_previous.inverse() * T_world_current;  // thesis eq. 4.39
}

Primitive predicted(const Primitive& particle_previous, const Eigen::Isometry3d& M) {
  // eq. 4.40-4.41: transformed() applies M^-1 to points and its rotation to directions.
  return transformed(particle_previous, M.inverse());
}

std::vector<double> group_weights(const std::vector<double>& support, double selectivity) {
  std::vector<double> weights(support.size(), 0.0);
  const double best = support.empty() ? 0.0 : *std::max_element(support.begin(), support.end());
  if (!(best > 0.0)) return weights;
  const double exponent = selectivity * std::sqrt(best);
  for (std::size_t i = 0; i < support.size(); ++i) {
    const double ratio = support[i] / best;
    weights[i] = ratio > 0.0 ? std::pow(ratio, exponent) : 0.0;
  }
  return weights;
}

std::vector<std::size_t> systematic_resample(const std::vector<double>& weights, std::size_t count,
                                             std::mt19937_64& rng) {
  std::vector<std::size_t> chosen;
  if (weights.empty() || count == 0) return chosen;
  double total = 0.0;
  for (double w : weights) total += w;
  chosen.reserve(count);
  const double step = total / static_cast<double>(count);
  std::uniform_real_distribution<double> uniform(0.0, step);
  double pointer = uniform(rng);
  double cumulative = weights[0];
  std::size_t i = 0;
  for (std::size_t k = 0; k < count; ++k) {
    while (pointer > cumulative && i + 1 < weights.size()) cumulative += weights[++i];
    chosen.push_back(i);
    pointer += step;
  }
  return chosen;
}

}  // namespace primgrasp::perception
