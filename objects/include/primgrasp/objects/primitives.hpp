#pragma once
/// Shape primitives (docs/design.md section 2). SI units; all positions/directions in the frame of
/// the object (or scene) that holds them.
#include <Eigen/Geometry>
#include <string>
#include <variant>

namespace primgrasp {

/// A solid ball.
struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< m, > 0
};

/// A solid right circular cylinder; `center` is the middle of its axis segment.
struct Cylinder {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit
  double radius = 0.0;                              ///< m, > 0
  double height = 0.0;                              ///< m, > 0, full length along the axis
};

/// A solid cone frustum: the part of the infinite cone with apex `apex`, axis `axis` (pointing
/// from the apex into the cone) and half-angle `half_angle` that lies between the distances
/// `offset` and `offset + height` from the apex, measured along the axis.
/// offset = 0 gives a full cone with its tip at the apex.
struct Cone {
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, apex -> base
  double half_angle = 0.0;                          ///< rad, in (0, pi/2)
  double offset = 0.0;                              ///< m, >= 0, apex -> near cap
  double height = 0.0;                              ///< m, > 0, near cap -> far cap
};

/// A solid box. `size` holds the full edge lengths along the box's own x, y, z axes.
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();                   ///< m, each > 0
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< box frame in object frame
};

/// A bounded planar patch (a face seen by the sensor). Rectangle with its centre at `center`,
/// extent `width` along `x_axis` and `height` along normal x x_axis. It has no volume; as a
/// body (tessellation, collision) it is a slab of `kPlanePatchThickness` behind the face, so
/// the face itself is the surface on the +normal side.
struct PlanePatch {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, points out of the object
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();  ///< unit, perpendicular to normal
  double width = 0.0;                                 ///< m, > 0, along x_axis
  double height = 0.0;                                ///< m, > 0, along normal x x_axis
};

/// Thickness of the slab that stands for a plane patch as a body (m).
inline constexpr double kPlanePatchThickness = 2e-3;

using Primitive = std::variant<Sphere, Cylinder, Cone, Box, PlanePatch>;

/// "sphere", "cylinder", "cone", "box", "plane" (the scene-file type names).
std::string type_name(const Primitive& primitive);

/// Throws InputError "<where>: <field>: <rule>, got <value>" unless every number is finite,
/// sizes are positive, axes are unit (within 1e-6; pass normalize=true to accept any non-zero
/// axis and have it normalised in place), the plane's x_axis is perpendicular to its normal.
void validate(Primitive& primitive, const std::string& where, bool normalize = false);

/// The same primitive moved by the rigid transform `T_new_old`.
Primitive transformed(const Primitive& primitive, const Eigen::Isometry3d& T_new_old);

/// The same primitive with every length (positions, sizes, offsets) multiplied by `factor`
/// about the origin; angles and directions unchanged (e.g. 0.001 to read millimetres).
Primitive scaled(const Primitive& primitive, double factor);

/// Signed distance from p to the surface: negative inside, positive outside, exact (not a
/// bound) for every type.
double signed_distance(const Primitive& primitive, const Eigen::Vector3d& p);

/// Unit outward normal of the surface point nearest to p (at an edge, one of the adjacent
/// faces' normals).
Eigen::Vector3d outward_normal(const Primitive& primitive, const Eigen::Vector3d& p);

/// The point of the surface nearest to p.
Eigen::Vector3d closest_surface_point(const Primitive& primitive, const Eigen::Vector3d& p);

/// Analytic volume (m^3); 0 for a plane patch.
double volume(const Primitive& primitive);

/// Analytic centroid of the solid (the cone frustum's too); the centre for a plane patch.
Eigen::Vector3d centroid(const Primitive& primitive);

/// Axis-aligned bounds of the solid (of the slab for a plane patch), tight for every type.
Eigen::AlignedBox3d bounding_box(const Primitive& primitive);

/// The slab that stands for a plane patch as a body: the face on the +normal side, the box
/// extending kPlanePatchThickness behind it.
Box plane_patch_slab(const PlanePatch& plane);

/// Largest distance from `point` to the primitive's surface (e.g. GraspIt!'s max radius about
/// the centre of mass), analytic.
double max_distance_to_surface(const Primitive& primitive, const Eigen::Vector3d& point);

}  // namespace primgrasp
