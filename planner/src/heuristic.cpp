#include "heuristic.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <string>
#include <variant>

namespace primgrasp {
namespace {

using Eigen::Vector3d;

/// Where the line through `aim` (inside or on the primitive) along the unit `direction`
/// first meets the surface, coming from outside: sphere tracing on the exact signed distance,
/// which never steps past the surface. The aim point itself if the line only touches it there.
Vector3d first_hit(const Primitive& primitive, const Vector3d& aim, const Vector3d& direction) {
  // Farther from the aim point than any surface point: certainly outside.
  const double far = max_distance_to_surface(primitive, aim) + 0.1;
  const Vector3d origin = aim - far * direction;
  double t = 0.0;
  for (int step = 0; step < 10000 && t < far; ++step) {
    const double distance = signed_distance(primitive, origin + t * direction);
    if (distance < 1e-12) break;
    t += distance;
  }
  return origin + std::min(t, far) * direction;
}

/// Unit vector along the part of `v` perpendicular to the unit `up`; zero when that part is
/// shorter than `min_length`.
Vector3d horizontal(const Vector3d& v, const Vector3d& up, double min_length = 1e-6) {
  const Vector3d h = v - v.dot(up) * up;
  const double length = h.norm();
  return length > min_length ? Vector3d(h / length) : Vector3d::Zero();
}

/// The middle of a cylinder's or cone frustum's axis segment, and its axis.
struct AxisSegment {
  Vector3d middle;
  Vector3d axis;
};

AxisSegment axis_segment(const Cylinder& cylinder) { return {cylinder.center, cylinder.axis}; }

AxisSegment axis_segment(const Cone& cone) {
  return {cone.apex + (cone.offset + 0.5 * cone.height) * cone.axis, cone.axis};
}

void check_request(const Object& object, const HeuristicRequest& request) {
  const std::string where = "heuristic: object '" + object.name + "': ";
  if (object.primitives.empty()) {
    throw InputError(where + "primitives: the heuristic needs at least one, got none");
  }
  if (request.primitive_index && *request.primitive_index >= object.primitives.size()) {
    throw InputError(where + "primitive_index: must be below " +
                     std::to_string(object.primitives.size()) + ", got " +
                     std::to_string(*request.primitive_index));
  }
  if (!request.view_direction.allFinite() || request.view_direction.norm() < 1e-12) {
    throw InputError("heuristic: view_direction: must be finite and non-zero");
  }
  if (!std::isfinite(request.standoff) || request.standoff < 0.0) {
    throw InputError("heuristic: standoff: must be finite and >= 0, got " +
                     format_number(request.standoff));
  }
  if (request.table &&
      (!request.table->normal.allFinite() || std::abs(request.table->normal.norm() - 1.0) > 1e-6 ||
       !std::isfinite(request.table->offset))) {
    throw InputError("heuristic: table: normal must be a unit vector and offset finite");
  }
}

/// The thesis rule chosen for a primitive: from the side along the view, or from the top.
struct HeuristicRule {
  bool top = false;
  Pregrasp pregrasp = Pregrasp::Cylindrical;
  Vector3d aim = Vector3d::Zero();  ///< the point the approach line passes through
  Vector3d top_thumb;               ///< top grasps: the thumb's direction (away from the camera)
  std::string label;
};

/// The approach of side grasps: the view projected on the table (camera straight above: the
/// object frame's x, or y if x is vertical).
Vector3d side_approach(const HeuristicRequest& request, const Vector3d& up) {
  Vector3d side = horizontal(request.view_direction.normalized(), up, 1e-3);
  if (side.isZero()) side = horizontal(Vector3d::UnitX(), up, 0.5);
  if (side.isZero()) side = horizontal(Vector3d::UnitY(), up, 0.5);
  return side;
}

/// `across` (horizontal, or `side` when it is vertical) turned away from the camera.
Vector3d away_from_camera(Vector3d across, const Vector3d& side) {
  if (across.isZero()) across = side;
  // A view along the long axis leaves the axis's own sense (which moves with the shape,
  // unlike a fixed tie-break).
  if (across.dot(side) < -1e-9) across = -across;
  return across;
}

/// A sphere: from the top, spherical unless small.
void choose_rule(const Sphere& sphere, const HeuristicRequest& request, const Vector3d&,
                 const Vector3d&, HeuristicRule& rule) {
  rule.top = true;
  rule.aim = sphere.center;
  const bool small = sphere.radius < request.small_sphere_radius;
  rule.pregrasp = small ? Pregrasp::Cylindrical : Pregrasp::Spherical;
  rule.label += small ? " small top" : " top";
}

/// A cylinder or cone frustum: standing from the side, lying from the top across its axis.
template <typename Round>
void choose_round_rule(const Round& shape, const HeuristicRequest& request, const Vector3d& up,
                       const Vector3d& side, HeuristicRule& rule) {
  const AxisSegment segment = axis_segment(shape);
  rule.aim = segment.middle;
  const bool lying = std::abs(segment.axis.dot(up)) < std::cos(request.lying_angle);
  if (!lying) {
    rule.label += " standing side";
    return;
  }
  rule.top = true;
  // Across the axis: horizontal and perpendicular to it, pointing away from the camera where
  // the view says which way that is.
  Vector3d across = up.cross(segment.axis).normalized();
  if (across.dot(side) < 0.0) across = -across;
  rule.top_thumb = across;
  rule.label += " lying top";
}

void choose_rule(const Cylinder& cylinder, const HeuristicRequest& request, const Vector3d& up,
                 const Vector3d& side, HeuristicRule& rule) {
  choose_round_rule(cylinder, request, up, side, rule);
}

void choose_rule(const Cone& cone, const HeuristicRequest& request, const Vector3d& up,
                 const Vector3d& side, HeuristicRule& rule) {
  choose_round_rule(cone, request, up, side, rule);
}

/// A box lies flat when its axis nearest to up is its shortest (a sponge, a book): like a
/// lying cylinder it is taken from the top, since a side grasp through its middle would put
/// the palm, wider than the box is high, into the table. The thumb goes across the longer
/// horizontal axis (the fingers close over the shorter side), away from the camera.
void choose_rule(const Box& box, const HeuristicRequest&, const Vector3d& up, const Vector3d& side,
                 HeuristicRule& rule) {
  rule.aim = box.center;
  const Eigen::Matrix3d axes = box.orientation.normalized().toRotationMatrix();
  Eigen::Index vertical = 0;
  (axes.transpose() * up).cwiseAbs().maxCoeff(&vertical);
  const Eigen::Index a = (vertical + 1) % 3;
  const Eigen::Index b = (vertical + 2) % 3;
  if (!(box.size(vertical) < std::min(box.size(a), box.size(b)))) {
    rule.label += " side";
    return;
  }
  rule.top = true;
  const Eigen::Index across_index = box.size(a) <= box.size(b) ? a : b;
  rule.top_thumb = away_from_camera(horizontal(axes.col(across_index), up), side);
  rule.label += " flat top";
}

/// A face turned up (normal within lying_angle of up) is the top of something flat on the
/// table: from the top, thumb along the patch's shorter side. Any other face from the side.
void choose_rule(const PlanePatch& patch, const HeuristicRequest& request, const Vector3d& up,
                 const Vector3d& side, HeuristicRule& rule) {
  rule.aim = patch.center;
  if (!(patch.normal.normalized().dot(up) > std::cos(request.lying_angle))) {
    rule.label += " side";
    return;
  }
  rule.top = true;
  const Vector3d x = patch.x_axis.normalized();
  const Vector3d y = patch.normal.normalized().cross(x);
  rule.top_thumb = away_from_camera(horizontal(patch.width <= patch.height ? x : y, up), side);
  rule.label += " up top";
}

/// The candidate of a rule: the palm `standoff` back from where the approach line first meets
/// the surface; a top grasp too low for the open fingers is raised to open_finger_reach above
/// the table and closes where its approach ends (max_approach).
GraspCandidate candidate_of(const Primitive& primitive, std::size_t index, HeuristicRule rule,
                            const Vector3d& side, const Vector3d& up,
                            const HeuristicRequest& request) {
  GraspCandidate candidate;
  candidate.pregrasp = rule.pregrasp;
  candidate.primitive_index = index;
  const Vector3d approach = rule.top ? Vector3d(-up) : side;
  // Thumb: top grasps as chosen above; side grasps horizontal across the approach.
  const Vector3d thumb = rule.top ? rule.top_thumb : Vector3d(up.cross(approach).normalized());
  candidate.surface_point = first_hit(primitive, rule.aim, approach);

  Vector3d grasp_point = candidate.surface_point;  // where the palm would close
  if (rule.top && request.table) {
    const double height = up.dot(grasp_point) + request.table->offset;
    if (height < request.open_finger_reach) {
      grasp_point += (request.open_finger_reach - height) * up;
      candidate.max_approach = request.standoff;
      rule.label += " raised";
    }
  }
  const Vector3d y = -thumb;
  candidate.start_pose.linear().col(0) = y.cross(approach);
  candidate.start_pose.linear().col(1) = y;
  candidate.start_pose.linear().col(2) = approach;
  candidate.start_pose.translation() = grasp_point - request.standoff * approach;
  candidate.roll = 0.0;  // the heuristic has one orientation; its thumb is described above
  candidate.label = rule.label;
  return candidate;
}

}  // namespace

GraspCandidate heuristic_grasp(const Object& object, const HeuristicRequest& request) {
  check_request(object, request);
  const std::size_t index = request.primitive_index.value_or(0);
  Primitive primitive = object.primitives[index];
  validate(primitive,
           "heuristic: object '" + object.name + "': primitives[" + std::to_string(index) + "]");
  const Vector3d up = request.table ? request.table->normal : Vector3d::UnitZ();
  const Vector3d side = side_approach(request, up);
  HeuristicRule rule;
  rule.top_thumb = side;  // top grasps: thumb away from the camera
  rule.label = "heuristic " + type_name(primitive);
  std::visit([&](const auto& shape) { choose_rule(shape, request, up, side, rule); }, primitive);
  return candidate_of(primitive, index, rule, side, up, request);
}

}  // namespace primgrasp
