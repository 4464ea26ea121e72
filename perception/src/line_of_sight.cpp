#include "line_of_sight.hpp"

#include <cmath>

namespace primgrasp::perception {

bool hidden_by(const Cloud& cloud, const std::vector<int>& occluders,
               const Eigen::Vector3d& viewpoint, const Eigen::Vector3d& target) {
  const Eigen::Vector3d ray = target - viewpoint;
  const double range = ray.norm();
  const Eigen::Vector3d direction = ray / range;
  const double cos_limit = std::cos(1.5 * M_PI / 180.0);
  for (int i : occluders) {
    const Eigen::Vector3d q =
        cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>() - viewpoint;
    const double distance = q.norm();
    if (distance < range && direction.dot(q) > cos_limit * distance) return true;
  }
  return false;
}

}  // namespace primgrasp::perception
