#include <cmath>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/view_arc.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>

namespace primgrasp {

std::vector<Eigen::Isometry3d> view_arc_poses(const ViewArc& arc, int count) {
  if (count < 1) throw InputError("views: must be at least 1, got " + std::to_string(count));
  if (!arc.target.allFinite()) throw InputError("arc.target: must be finite");
  if (!arc.up.allFinite() || arc.up.norm() == 0)
    throw InputError("arc.up: must be a finite non-zero vector");
  if (!(std::isfinite(arc.radius) && arc.radius > 0))
    throw InputError("arc.radius: must be positive (m), got " + format_number(arc.radius));
  if (!(std::isfinite(arc.elevation) && std::abs(arc.elevation) < M_PI / 2))
    throw InputError("arc.elevation: must lie strictly between -90 and 90 deg, got " +
                     format_number(arc.elevation * 180 / M_PI) + " deg");
  if (!std::isfinite(arc.azimuth))
    throw InputError("arc.azimuth: must be finite, got " + format_number(arc.azimuth));
  if (!(std::isfinite(arc.span) && arc.span >= 0))
    throw InputError("arc.span: must be >= 0, got " + format_number(arc.span * 180 / M_PI) +
                     " deg");

  const Eigen::Vector3d up = arc.up.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - up.x() * up;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - up.y() * up;
  x.normalize();
  const Eigen::Vector3d y = up.cross(x);

  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double a =
        count == 1 ? arc.azimuth : arc.azimuth - arc.span / 2 + arc.span * i / (count - 1);
    const Eigen::Vector3d direction =
        std::cos(arc.elevation) * (std::cos(a) * x + std::sin(a) * y) +
        std::sin(arc.elevation) * up;
    poses.push_back(look_at(arc.target + arc.radius * direction, arc.target, up));
  }
  return poses;
}

}  // namespace primgrasp
