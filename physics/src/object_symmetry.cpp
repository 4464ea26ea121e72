#include "object_symmetry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <primgrasp/objects/coaxial_union.hpp>

namespace primgrasp::physics_detail {

double ObjectSymmetry::turn(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) const {
  switch (kind) {
    case Kind::Point:
      return 0.0;
    case Kind::Axis: {
      const double c = std::clamp((R_a * axis).dot(R_b * axis), -1.0, 1.0);
      return std::acos(c);
    }
    case Kind::None:
      break;
  }
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

ObjectSymmetry object_symmetry(const Object& object) {
  ObjectSymmetry symmetry;
  if (object.mesh || object.primitives.empty()) return symmetry;
  const std::optional<Line> line = common_axis(object.primitives);
  if (!line) return symmetry;
  const bool concentric_spheres =
      std::all_of(object.primitives.begin(), object.primitives.end(), [&](const Primitive& p) {
        const Sphere* s = std::get_if<Sphere>(&p);
        return s != nullptr &&
               (s->center - std::get<Sphere>(object.primitives.front()).center).norm() < 1e-9;
      });
  symmetry.kind = concentric_spheres ? ObjectSymmetry::Kind::Point : ObjectSymmetry::Kind::Axis;
  symmetry.axis = line->direction.normalized();
  return symmetry;
}

}  // namespace primgrasp::physics_detail
