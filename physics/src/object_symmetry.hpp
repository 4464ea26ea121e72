#pragma once
/// The rotations that leave an object's body unchanged, so that "the object turned" ignores
/// them: a can spinning about its own axis inside a wrap grasp is still held as it was.
#include <Eigen/Core>
#include <optional>
#include <primgrasp/objects/object.hpp>

namespace primgrasp::physics_detail {

struct ObjectSymmetry {
  enum class Kind { None, Axis, Point };
  Kind kind = Kind::None;  ///< Axis: a solid of revolution; Point: concentric spheres
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, object frame (Kind::Axis)

  /// The angle (rad) between two orientations of the object (object frame -> some frame), up to
  /// the symmetry: the full relative rotation (None), the tilt of the axis (Axis), 0 (Point).
  double turn(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) const;
};

/// The symmetry of the object's body. A mesh: a revolved profile (every vertex on a ring of at
/// least 8 about a principal axis of the vertices) has its axis, a sphere (every vertex one
/// distance from their mean) the point, any other mesh none. Primitives (objects/'s
/// common_axis()): a union of coaxial spheres, cylinders and cones has its axis, spheres of
/// one centre the point; a box or a plane patch none.
ObjectSymmetry object_symmetry(const Object& object);

}  // namespace primgrasp::physics_detail
