#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <primgrasp/perception/cylinder_caps.hpp>

namespace primgrasp::perception {

bool is_cylinder_cap(const Cylinder& cylinder, const PlanePatch& patch, double angle, double gap) {
  if (std::getenv("PRIMGRASP_DEBUG_SHAPES")) {
    const Eigen::Vector3d v = patch.center - cylinder.center;
    const double t = v.dot(cylinder.axis);
    std::fprintf(stderr, "cap? dot %.3f t %.4f h/2 %.4f off %.4f r %.4f w %.3f %.3f\n",
                 patch.normal.dot(cylinder.axis), t, 0.5 * cylinder.height,
                 (v - t * cylinder.axis).norm(), cylinder.radius, patch.width, patch.height);
  }
  if (std::abs(patch.normal.dot(cylinder.axis)) < std::cos(angle)) return false;
  const Eigen::Vector3d v = patch.center - cylinder.center;
  const double t = v.dot(cylinder.axis);
  const double off_axis = (v - t * cylinder.axis).norm();
  if (off_axis > cylinder.radius) return false;
  // A cap no wider than the cylinder (the lid of a can, not the table-sized face beside it).
  if (std::max(patch.width, patch.height) > 2.0 * cylinder.radius + gap) return false;
  return std::abs(std::abs(t) - 0.5 * cylinder.height) <= gap;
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
