#pragma once
// Private: ContactWorld's closed-form path for exact primitive pieces.
#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Geometry>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/contact_world.hpp>

#include "primitive_distance.hpp"

namespace primgrasp {

/// The distance of a link shape (`type`, its box's half extents `half` as ContactWorld keeps
/// them: a cylinder's are (radius, radius, half length); posed by T_object_shape) to an object
/// piece (FCL geometry posed by `piece_pose`) by primitive_distance.hpp, within `tolerance`:
/// first the link, second the piece. nullopt for a pair it has no closed form for, or whose
/// bounds are not within the tolerance (FCL's GJK decides those).
std::optional<ShapePairNearest> closed_form_piece_distance(LinkShape::Type type,
                                                           const Eigen::Vector3d& half,
                                                           const Eigen::Isometry3d& T_object_shape,
                                                           const fcl::CollisionGeometryd& piece,
                                                           const Eigen::Isometry3d& piece_pose,
                                                           const DistanceTolerance& tolerance);

}  // namespace primgrasp
