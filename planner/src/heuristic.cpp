#include "heuristic.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>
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
                     std::to_string(request.standoff));
  }
  if (request.table &&
      (!request.table->normal.allFinite() || std::abs(request.table->normal.norm() - 1.0) > 1e-6 ||
       !std::isfinite(request.table->offset))) {
    throw InputError("heuristic: table: normal must be a unit vector and offset finite");
  }
}

}  // namespace

GraspCandidate heuristic_grasp(const Object& object, const HeuristicRequest& request) {
  check_request(object, request);
  const std::size_t index = request.primitive_index.value_or(0);
  Primitive primitive = object.primitives[index];
  validate(primitive,
           "heuristic: object '" + object.name + "': primitives[" + std::to_string(index) + "]");

  const Vector3d up = request.table ? request.table->normal : Vector3d::UnitZ();
  // The approach of side grasps: the view projected on the table (camera straight above:
  // the object frame's x, or y if x is vertical).
  Vector3d side = horizontal(request.view_direction.normalized(), up, 1e-3);
  if (side.isZero()) side = horizontal(Vector3d::UnitX(), up, 0.5);
  if (side.isZero()) side = horizontal(Vector3d::UnitY(), up, 0.5);

  enum class Rule { SideView, Top };
  Rule rule = Rule::SideView;
  Pregrasp pregrasp = Pregrasp::Cylindrical;
  Vector3d aim = Vector3d::Zero();
  Vector3d top_thumb = side;  // top grasps: thumb away from the camera
  std::string label = "heuristic " + type_name(primitive);

  std::visit(
      [&](const auto& shape) {
        using Shape = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<Shape, Sphere>) {
          rule = Rule::Top;
          aim = shape.center;
          const bool small = shape.radius < request.small_sphere_radius;
          pregrasp = small ? Pregrasp::Cylindrical : Pregrasp::Spherical;
          label += small ? " small top" : " top";
        } else if constexpr (std::is_same_v<Shape, Cylinder> || std::is_same_v<Shape, Cone>) {
          const AxisSegment segment = axis_segment(shape);
          aim = segment.middle;
          const bool lying = std::abs(segment.axis.dot(up)) < std::cos(request.lying_angle);
          if (lying) {
            rule = Rule::Top;
            // Across the axis: horizontal and perpendicular to it, pointing away from the
            // camera where the view says which way that is.
            Vector3d across = up.cross(segment.axis).normalized();
            if (across.dot(side) < 0.0) across = -across;
            top_thumb = across;
            label += " lying top";
          } else {
            label += " standing side";
          }
        } else if constexpr (std::is_same_v<Shape, Box>) {
          aim = shape.center;
          // A box lies flat when its axis nearest to up is its shortest (a sponge, a book):
          // like a lying cylinder it is taken from the top, since a side grasp through its
          // middle would put the palm, wider than the box is high, into the table. The
          // thumb goes across the longer horizontal axis (the fingers close over the
          // shorter side), away from the camera.
          const Eigen::Matrix3d axes = shape.orientation.normalized().toRotationMatrix();
          Eigen::Index vertical = 0;
          (axes.transpose() * up).cwiseAbs().maxCoeff(&vertical);
          const Eigen::Index a = (vertical + 1) % 3;
          const Eigen::Index b = (vertical + 2) % 3;
          if (shape.size(vertical) < std::min(shape.size(a), shape.size(b))) {
            rule = Rule::Top;
            const Eigen::Index across_index = shape.size(a) <= shape.size(b) ? a : b;
            Vector3d across = horizontal(axes.col(across_index), up);
            if (across.isZero()) across = side;
            // Away from the camera; a view along the long axis leaves the box axis's own sense
            // (which moves with the box, unlike a fixed tie-break).
            if (across.dot(side) < -1e-9) across = -across;
            top_thumb = across;
            label += " flat top";
          } else {
            label += " side";
          }
        } else {
          aim = shape.center;
          // A face turned up (normal within lying_angle of up) is the top of something flat
          // on the table: from the top, thumb along the patch's shorter side.
          if (shape.normal.normalized().dot(up) > std::cos(request.lying_angle)) {
            rule = Rule::Top;
            const Vector3d x = shape.x_axis.normalized();
            const Vector3d y = shape.normal.normalized().cross(x);
            Vector3d across = horizontal(shape.width <= shape.height ? x : y, up);
            if (across.isZero()) across = side;
            if (across.dot(side) < -1e-9) across = -across;  // as for the box
            top_thumb = across;
            label += " up top";
          } else {
            label += " side";
          }
        }
      },
      primitive);

  GraspCandidate candidate;
  candidate.pregrasp = pregrasp;
  candidate.primitive_index = index;
  const Vector3d approach = rule == Rule::Top ? Vector3d(-up) : side;
  // Thumb: top grasps as chosen above; side grasps horizontal across the approach.
  const Vector3d thumb = rule == Rule::Top ? top_thumb : Vector3d(up.cross(approach).normalized());
  candidate.surface_point = first_hit(primitive, aim, approach);

  Vector3d grasp_point = candidate.surface_point;  // where the palm would close
  if (rule == Rule::Top && request.table) {
    const double height = up.dot(grasp_point) + request.table->offset;
    if (height < request.open_finger_reach) {
      grasp_point += (request.open_finger_reach - height) * up;
      candidate.max_approach = request.standoff;
      label += " raised";
    }
  }
  const Vector3d y = -thumb;
  candidate.start_pose.linear().col(0) = y.cross(approach);
  candidate.start_pose.linear().col(1) = y;
  candidate.start_pose.linear().col(2) = approach;
  candidate.start_pose.translation() = grasp_point - request.standoff * approach;
  candidate.roll = 0.0;  // the heuristic has one orientation; its thumb is described above
  candidate.label = label;
  return candidate;
}

}  // namespace primgrasp
