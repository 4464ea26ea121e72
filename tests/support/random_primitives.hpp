#pragma once
// Seeded random primitives and rigid motions for the property tests (objects, planner).
#include <primgrasp/objects/primitives.hpp>
#include <random>

namespace primgrasp::testing {

inline Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d v(g(rng), g(rng), g(rng));
  return v.normalized();
}

inline Eigen::Isometry3d random_motion(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

/// A primitive of the given type index (0 sphere, 1 cylinder, 2 cone, 3 full cone, 4 box,
/// 5 plane) with sizes (across) uniform in [min_size, max_size], placed and turned at random.
inline Primitive random_primitive(int type, std::mt19937_64& rng, double min_size = 0.01,
                                  double max_size = 0.5) {
  std::uniform_real_distribution<double> size(min_size, max_size);
  std::uniform_real_distribution<double> pos(-0.3, 0.3);
  std::uniform_real_distribution<double> angle(0.1, 1.2);
  const Eigen::Vector3d c(pos(rng), pos(rng), pos(rng));
  switch (type) {
    case 0:
      return Sphere{c, 0.5 * size(rng)};
    case 1:
      return Cylinder{c, random_unit(rng), 0.5 * size(rng), size(rng)};
    case 2:
    case 3: {
      // Keep the base diameter within the size range too.
      const double height = size(rng);
      const double half_angle = angle(rng);
      const double offset = type == 3 ? 0.0 : 0.5 * size(rng);
      const double base_diameter = 2.0 * (offset + height) * std::tan(half_angle);
      const double shrink = std::min(1.0, max_size / base_diameter);
      return Cone{c, random_unit(rng), half_angle, offset * shrink,
                  std::max(height * shrink, min_size)};
    }
    case 4: {
      std::normal_distribution<double> g(0.0, 1.0);
      Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
      return Box{c, Eigen::Vector3d(size(rng), size(rng), size(rng)), q.normalized()};
    }
    default: {
      const Eigen::Vector3d n = random_unit(rng);
      const Eigen::Vector3d x = n.cross(random_unit(rng)).normalized();
      return PlanePatch{c, n, x, size(rng), size(rng)};
    }
  }
}

inline constexpr int kPrimitiveKinds = 6;

}  // namespace primgrasp::testing
