#include "cylinder_caps.hpp"

#include <cmath>

namespace primgrasp::perception {

bool is_cylinder_cap(const Cylinder& cylinder, const PlanePatch& patch, double angle, double gap) {
  if (std::abs(patch.normal.dot(cylinder.axis)) < std::cos(angle)) return false;
  const Eigen::Vector3d v = patch.center - cylinder.center;
  const double t = v.dot(cylinder.axis);
  const double off_axis = (v - t * cylinder.axis).norm();
  if (off_axis > cylinder.radius) return false;
  // A cap is a disc of the cylinder's diameter (the lid of a can), in both directions of its
  // own frame: not a face wider than the cylinder, nor a strip of a box's side.
  const double diameter = 2.0 * cylinder.radius;
  if (std::max(patch.width, patch.height) > diameter + gap) return false;
  if (std::min(patch.width, patch.height) < 0.7 * diameter) return false;
  return std::abs(std::abs(t) - 0.5 * cylinder.height) <= gap;
}

bool is_hidden_cylinder_cap(const Cylinder& cylinder, const PlanePatch& patch,
                            const std::vector<Eigen::Vector3d>& points, double angle, double gap) {
  constexpr double kInsideFraction = 0.95;
  if (points.empty() || std::abs(patch.normal.dot(cylinder.axis)) < std::cos(angle)) return false;
  const double t = (patch.center - cylinder.center).dot(cylinder.axis);
  if (std::abs(std::abs(t) - 0.5 * cylinder.height) > gap) return false;
  if (std::max(patch.width, patch.height) < 0.7 * 2.0 * cylinder.radius) return false;
  std::size_t inside = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d v = p - cylinder.center;
    if ((v - v.dot(cylinder.axis) * cylinder.axis).norm() <= cylinder.radius + gap) ++inside;
  }
  return static_cast<double>(inside) >= kInsideFraction * static_cast<double>(points.size());
}

Cylinder with_cap(const Cylinder& cylinder, const PlanePatch& cap) {
  const double t = (cap.center - cylinder.center).dot(cylinder.axis);
  double low = -0.5 * cylinder.height, high = 0.5 * cylinder.height;
  if (t > 0.0) {
    high = std::max(high, t);
  } else {
    low = std::min(low, t);
  }
  Cylinder out = cylinder;
  out.center = cylinder.center + 0.5 * (low + high) * cylinder.axis;
  out.height = high - low;
  return out;
}

}  // namespace primgrasp::perception
