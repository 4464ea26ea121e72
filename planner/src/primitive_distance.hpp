#pragma once
/// Exact distances between a hand link's convex shape and an object's exact primitive piece in
/// closed form or by closest features, where one exists: the cheap path of ContactWorld's
/// pieces loop (FCL's GJK, several times slower, is left for the pairs these do not decide).
/// Every pose maps the shape's own frame into a common frame (the object frame); the shapes
/// are centred on their frames as FCL's are: a box [-half, half], a cylinder of `radius`
/// along its z from -half_height to half_height, a sphere of `radius` about the origin.
#include <Eigen/Geometry>
#include <limits>
#include <optional>

namespace primgrasp {

/// The nearest points of two convex shapes, in the common frame.
struct ShapePairNearest {
  double distance = 0.0;  ///< m, >= 0: of the two points; 0 when the shapes intersect
  /// m, <= distance: a lower bound of the true distance (`distance` itself when exact).
  double lower = 0.0;
  Eigen::Vector3d on_first = Eigen::Vector3d::Zero();   ///< on the first shape
  Eigen::Vector3d on_second = Eigen::Vector3d::Zero();  ///< on the second shape
};

/// A box and a sphere: the sphere's centre against the box. Exact.
ShapePairNearest box_sphere_distance(const Eigen::Vector3d& half, const Eigen::Isometry3d& T_box,
                                     const Eigen::Vector3d& centre, double radius);

/// A cylinder and a sphere: the sphere's centre against the solid cylinder. Exact.
ShapePairNearest cylinder_sphere_distance(double radius, double half_height,
                                          const Eigen::Isometry3d& T_cylinder,
                                          const Eigen::Vector3d& centre, double sphere_radius);

/// Two boxes: the second box's faces that may hold its nearest point (those facing some point
/// of the first box) as triangles, by the exact box-triangle distance
/// (box_triangle_distance.hpp); 0 when one holds the other. Exact.
ShapePairNearest exact_box_box_distance(const Eigen::Vector3d& half_a, const Eigen::Isometry3d& T_a,
                                        const Eigen::Vector3d& half_b,
                                        const Eigen::Isometry3d& T_b);

/// Two boxes, cheaply where a face plane of one separates them: the largest such gap bounds
/// the distance from below, and the other box's point nearest the plane, clamped onto the
/// face, with its nearest point on the other box, from above; equal (one box in front of a
/// face of the other), the distance is exact. When not, with a tolerance (as in
/// box_cylinder_distance: `relative` in [0, 1), exact below `exact_below`, m) the pair
/// tightened by alternating projections is accepted within it; else exact_box_box_distance.
ShapePairNearest box_box_distance(const Eigen::Vector3d& half_a, const Eigen::Isometry3d& T_a,
                                  const Eigen::Vector3d& half_b, const Eigen::Isometry3d& T_b,
                                  double relative = 0.0, double exact_below = 0.0);

/// A box and a cylinder. The cylinder lies in the capsule of its axis segment and radius, so
/// the box's distance to that segment less the radius bounds the distance from below, and is
/// the exact distance when the segment's nearest point is inside the segment (the capsule's
/// nearest point is then on the cylinder's side). Otherwise (a cap or its rim nearest) the
/// box's nearest point's own distance to the cylinder bounds it from above: the pair of
/// bounds is returned when they are within the tolerance (`lower` >= distance -
/// relative * max(0, distance - exact_below), exact below `exact_below`, m), nullopt when not:
/// the caller asks GJK. `relative` in [0, 1); 0: only exact answers.
std::optional<ShapePairNearest> box_cylinder_distance(
    const Eigen::Vector3d& half, const Eigen::Isometry3d& T_box, double radius, double half_height,
    const Eigen::Isometry3d& T_cylinder, double relative = 0.0, double exact_below = 0.0);

}  // namespace primgrasp
