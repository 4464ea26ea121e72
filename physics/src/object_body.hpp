#pragma once
/// The Bullet body of an object: its true shape (exact Bullet shapes for primitives, all of an
/// object's primitives in one btCompoundShape; a mesh through its convex decomposition), its
/// mass, centre of mass and inertia.
#include <BulletCollision/CollisionShapes/btCompoundShape.h>

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <primgrasp/objects/object.hpp>
#include <vector>

namespace primgrasp::physics_detail {

struct ObjectBody {
  /// The body's shape in the body frame (centre of mass, principal axes of inertia).
  std::unique_ptr<btCompoundShape> shape;
  std::vector<std::unique_ptr<btCollisionShape>> children;      ///< owned by this, used by shape
  double mass = 0.0;                                            ///< kg
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();  ///< kg m^2, about the body axes
  /// The body frame in the object's frame (the scene frame for a scene's object).
  Eigen::Isometry3d T_object_body = Eigen::Isometry3d::Identity();
};

/// Collision margin of every convex hull piece (m): Bullet pads hulls by their margin, so it
/// is kept at half a millimetre (the default 4 cm would float a can 4 cm above the table).
inline constexpr double kShapeMargin = 5e-4;

/// The body of `object`: the mesh when it has one (its convex decomposition), else its
/// primitives (sphere, cylinder and box as Bullet's exact shapes; a cone frustum as the convex
/// hull of its two rims, 48 points each; a plane patch as its slab). `mass` kg is spread over
/// the pieces by volume; the centre of mass is objects/'s mass_properties() (the centre_of_mass
/// override included); the inertia sums each piece's own (Bullet's, about its centre) and its
/// parallel-axis term about that centre, diagonalised for the body frame.
ObjectBody make_object_body(const Object& object, double mass);

/// The volume of `object`'s body (objects/'s mass_properties()).
double body_volume(const Object& object);

/// kg: volume x `density` when given (or when the object has no positive mass: then x
/// `default_density`), else the object's mass.
double object_mass(const Object& object, std::optional<double> density, double default_density);

}  // namespace primgrasp::physics_detail
