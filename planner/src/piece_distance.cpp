#include "piece_distance.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <utility>

namespace primgrasp {

std::optional<ShapePairNearest> closed_form_piece_distance(LinkShape::Type type,
                                                           const Eigen::Vector3d& half,
                                                           const Eigen::Isometry3d& T_object_shape,
                                                           const fcl::CollisionGeometryd& piece,
                                                           const Eigen::Isometry3d& piece_pose,
                                                           const DistanceTolerance& tolerance) {
  const fcl::NODE_TYPE piece_type = piece.getNodeType();
  if (type == LinkShape::Type::Box) {
    switch (piece_type) {
      case fcl::GEOM_SPHERE:
        return box_sphere_distance(half, T_object_shape, piece_pose.translation(),
                                   static_cast<const fcl::Sphered&>(piece).radius);
      case fcl::GEOM_BOX:
        return box_box_distance(half, T_object_shape,
                                0.5 * static_cast<const fcl::Boxd&>(piece).side, piece_pose,
                                tolerance.relative, tolerance.exact_below);
      case fcl::GEOM_CYLINDER: {
        const auto& cylinder = static_cast<const fcl::Cylinderd&>(piece);
        return box_cylinder_distance(half, T_object_shape, cylinder.radius, 0.5 * cylinder.lz,
                                     piece_pose, tolerance.relative, tolerance.exact_below);
      }
      default:
        return std::nullopt;
    }
  }
  if (type == LinkShape::Type::Cylinder && piece_type == fcl::GEOM_SPHERE)
    return cylinder_sphere_distance(half.x(), half.z(), T_object_shape, piece_pose.translation(),
                                    static_cast<const fcl::Sphered&>(piece).radius);
  if (type == LinkShape::Type::Cylinder && piece_type == fcl::GEOM_BOX) {
    // The palm against a box: the box-cylinder distance with the roles swapped.
    std::optional<ShapePairNearest> d =
        box_cylinder_distance(0.5 * static_cast<const fcl::Boxd&>(piece).side, piece_pose, half.x(),
                              half.z(), T_object_shape, tolerance.relative, tolerance.exact_below);
    if (d) std::swap(d->on_first, d->on_second);
    return d;
  }
  return std::nullopt;
}

}  // namespace primgrasp
