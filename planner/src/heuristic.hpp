#pragma once
/// The pre-grasp heuristic of the source thesis (section 4.4; docs/design.md section 7): one grasp
/// from an object's best primitive, to be executed and scored like a planner candidate.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <optional>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/candidates.hpp>

namespace primgrasp {

/// Options of the heuristic. Everything in the object frame; lengths in metres.
struct HeuristicRequest {
  /// The table the object stands on. Its normal is "up". Without one, up is the object
  /// frame's +z and the table-clearance rule (raising top grasps) is off.
  std::optional<Table> table;
  /// Camera -> object (any length > 0). Default: a camera on the +x side looking down at
  /// 45 deg, as a robot's head camera sees a table: (-1, 0, -1) / sqrt 2 in a z-up frame.
  Eigen::Vector3d view_direction = Eigen::Vector3d(-1.0, 0.0, -1.0).normalized();
  double standoff = 0.08;  ///< m, >= 0: the start pose's distance before the surface
  /// The primitive to grasp. Empty: the first, the best one, since perception lists an
  /// object's primitives in the order it accepts them (largest support first), as the
  /// thesis takes its best particle.
  std::optional<std::size_t> primitive_index;
  /// Spheres smaller than this (m) get the cylindrical pre-grasp from the top: the thesis's
  /// massage ball (Table 5.2) and sponge.
  double small_sphere_radius = 0.04;
  /// A cylinder or cone whose axis is farther than this (rad) from the table normal lies on
  /// the table and is taken from the top. Default 60 deg: within 30 deg of the table plane.
  double lying_angle = M_PI / 3.0;
  /// m: how far the open Barrett fingers reach beyond the palm surface along the approach:
  /// inner link 70 mm plus the 50 mm fingertip at its 42 deg offset (50 cos 42 = 37 mm), about
  /// 107 mm, plus 8 mm margin. Closing only lifts the fingertips, so a top grasp whose palm
  /// stays this high above the table never drives a finger into it.
  double open_finger_reach = 0.115;
};

/// The heuristic's grasp of `object`:
///   sphere, radius >= small_sphere_radius: spherical pre-grasp from the top (approach
///     -up through the centre);
///   smaller sphere: cylindrical pre-grasp from the top;
///   cylinder or cone standing (axis within lying_angle of up), plane patch facing sideways,
///     box standing: cylindrical pre-grasp approaching along the viewing direction projected
///     on the table (if the camera looks straight down: the object frame's x projected),
///     through the middle of the axis segment (the centre for patch and box), thumb
///     horizontal (up x approach);
///   cylinder or cone lying: cylindrical pre-grasp from the top through the middle of the
///     axis segment, thumb across the axis (horizontal, perpendicular to it);
///   box lying flat (its axis nearest to up is strictly its shortest: a sponge, a book), and
///     plane patch facing up (normal within lying_angle of up: the top of something flat):
///     cylindrical pre-grasp from the top through the centre, thumb along the shorter
///     horizontal side (box axis, patch side) so the hand closes across it, as across a
///     lying cylinder. A side grasp through the middle of a flat box would put the palm,
///     wider than the box is high, into the table.
/// The thumb of top grasps points away from the camera (along the projected view), for a
/// lying axis or a flat box the direction chosen above with that sense (a box's or patch's
/// own axis sense when that direction is perpendicular to the view). The surface point is where the
/// approach line through that aim point first meets the primitive; the start pose lies `standoff`
/// before it. Raise rule (top grasps, with a table): the palm must close at least open_finger_reach
/// above the table. When the surface point is lower, the grasp pose is lifted along up to that
/// height, start = lifted pose - standoff * approach and max_approach = standoff: the hand closes
/// at the lifted pose (or at an earlier contact). Otherwise max_approach is empty and the hand
/// approaches to contact like a planner candidate. primitive_index is set; labels read "heuristic
/// <primitive> <rule>", e.g. "heuristic cylinder lying top raised", "heuristic box flat top
/// raised", "heuristic plane up top". Throws InputError for an object without primitives, an index
/// out of range, a zero or non-finite viewing direction, a negative standoff, a table normal that
/// is not unit.
GraspCandidate heuristic_grasp(const Object& object, const HeuristicRequest& request = {});

}  // namespace primgrasp
