#include "antipodal_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <type_traits>
#include <variant>

#include "miller_sampling.hpp"

namespace primgrasp {
namespace {

using Eigen::Vector3d;

/// 2 density - 1 evenly spaced positions strictly inside [-L/2, L/2]: 0; -L/4, 0, L/4; ...
std::vector<double> inner_positions(int density, double length) {
  const int n = 2 * density - 1;
  std::vector<double> positions;
  for (int k = 1; k <= n; ++k) positions.push_back(-0.5 * length + k * length / (n + 1));
  return positions;
}

/// Collects the pairs of one primitive that pass the width gate and the cone test.
class PairSink {
 public:
  explicit PairSink(const AntipodalRequest& request)
      : request_(request), min_cos_(1.0 / std::sqrt(1.0 + request.mu * request.mu)) {}

  void add(const Vector3d& p1, const Vector3d& n1, const Vector3d& p2, const Vector3d& n2,
           std::string label) {
    const Vector3d d = p2 - p1;
    const double width = d.norm();
    if (width < request_.min_width || width > request_.max_width || width <= 0.0) return;
    const Vector3d u = d / width;
    // The pads push along +u at p1 and -u at p2: within atan(mu) of the inward normals.
    if (-n1.dot(u) < min_cos_ || n2.dot(u) < min_cos_) return;
    pairs_.push_back({p1, n1, p2, n2, width, std::move(label)});
  }

  const AntipodalRequest& request() const { return request_; }
  std::vector<AntipodalPair> take() { return std::move(pairs_); }

 private:
  const AntipodalRequest& request_;
  double min_cos_;  ///< cos atan(mu)
  std::vector<AntipodalPair> pairs_;
};

void pairs_of(const Box& box, PairSink& sink) {
  const Eigen::Matrix3d R = box.orientation.normalized().toRotationMatrix();
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const Vector3d n = R.col(i);
    const std::vector<double> us = inner_positions(sink.request().density, box.size[j]);
    const std::vector<double> vs = inner_positions(sink.request().density, box.size[k]);
    for (std::size_t a = 0; a < us.size(); ++a)
      for (std::size_t b = 0; b < vs.size(); ++b) {
        const Vector3d in_face = box.center + us[a] * R.col(j) + vs[b] * R.col(k);
        sink.add(
            in_face - 0.5 * box.size[i] * n, -n, in_face + 0.5 * box.size[i] * n, n,
            std::string("box ") + names[i] + " g" + std::to_string(a) + "." + std::to_string(b));
      }
  }
}

void pairs_of(const Cylinder& cylinder, PairSink& sink) {
  const AntipodalRequest& request = sink.request();
  const Vector3d& axis = cylinder.axis;
  const Vector3d e0 = azimuth_zero(request.sampling_frame, axis);
  const Vector3d e1 = axis.cross(e0);
  const int pairs = std::max(azimuth_steps(request.density, cylinder.radius) / 2, 1);
  const std::vector<double> heights = inner_positions(request.density, cylinder.height);
  for (std::size_t h = 0; h < heights.size(); ++h)
    for (int s = 0; s < pairs; ++s) {
      const double phi = M_PI * s / pairs;
      const Vector3d r = std::cos(phi) * e0 + std::sin(phi) * e1;
      const Vector3d centre = cylinder.center + heights[h] * axis;
      sink.add(centre - cylinder.radius * r, -r, centre + cylinder.radius * r, r,
               "cylinder side h" + std::to_string(h) + " s" + std::to_string(s));
    }
  const Vector3d half = 0.5 * cylinder.height * axis;
  sink.add(cylinder.center - half, -axis, cylinder.center + half, axis, "cylinder ends");
}

void pairs_of(const Cone& cone, PairSink& sink) {
  const AntipodalRequest& request = sink.request();
  const Vector3d& axis = cone.axis;
  const Vector3d e0 = azimuth_zero(request.sampling_frame, axis);
  const Vector3d e1 = axis.cross(e0);
  const double tan_half = std::tan(cone.half_angle);
  const double base_radius = (cone.offset + cone.height) * tan_half;
  const int pairs = std::max(azimuth_steps(request.density, base_radius) / 2, 1);
  const double middle = cone.offset + 0.5 * cone.height;  // from the apex
  for (double position : inner_positions(request.density, cone.height)) {
    const double along = middle + position;
    const double radius = along * tan_half;
    for (int s = 0; s < pairs; ++s) {
      const double phi = M_PI * s / pairs;
      const Vector3d r = std::cos(phi) * e0 + std::sin(phi) * e1;
      // The side's outward normal leans back towards the apex by the half-angle.
      const Vector3d n = std::cos(cone.half_angle) * r - std::sin(cone.half_angle) * axis;
      const Vector3d n_opposite = -std::cos(cone.half_angle) * r - std::sin(cone.half_angle) * axis;
      const Vector3d centre = cone.apex + along * axis;
      sink.add(centre - radius * r, n_opposite, centre + radius * r, n,
               "cone side a" + format_number(1000.0 * along) + " s" + std::to_string(s));
    }
  }
  if (cone.offset > 0.0)
    sink.add(cone.apex + cone.offset * axis, -axis, cone.apex + (cone.offset + cone.height) * axis,
             axis, "cone caps");
}

void pairs_of(const Sphere& sphere, PairSink& sink) {
  const AntipodalRequest& request = sink.request();
  const Vector3d X = request.sampling_frame.col(0);
  const Vector3d Y = request.sampling_frame.col(1);
  const Vector3d Z = request.sampling_frame.col(2);
  const int steps = azimuth_steps(request.density, sphere.radius);
  const int rings = std::max(steps / 4, 1);  // polar step 2 pi / S over a quarter turn
  for (int ring = 0; ring <= rings; ++ring) {
    const double theta = 0.5 * M_PI * ring / rings;
    // A pair and its reverse are one: the equator's azimuths over a half turn.
    const bool equator = ring == rings;
    const int azimuths =
        ring == 0 ? 1 : static_cast<int>(steps * std::sin(theta) / (equator ? 2 : 1)) + 1;
    for (int s = 0; s < azimuths; ++s) {
      const double phi = (equator ? M_PI : 2.0 * M_PI) * s / azimuths;
      const Vector3d r =
          std::sin(theta) * (std::cos(phi) * X + std::sin(phi) * Y) + std::cos(theta) * Z;
      sink.add(sphere.center - sphere.radius * r, -r, sphere.center + sphere.radius * r, r,
               "sphere ring" + std::to_string(ring) + " s" + std::to_string(s));
    }
  }
}

void pairs_of(const PlanePatch&, PairSink&) {}

void check(const AntipodalRequest& request) {
  if (request.density < 1 || request.density > 3)
    throw InputError("AntipodalRequest.density: must be 1, 2 or 3, got " +
                     std::to_string(request.density));
  if (!(std::isfinite(request.mu) && request.mu > 0.0))
    throw InputError("AntipodalRequest.mu: must be finite and positive, got " +
                     format_number(request.mu));
  if (request.approaches < 1)
    throw InputError("AntipodalRequest.approaches: must be >= 1, got " +
                     std::to_string(request.approaches));
  if (!(std::isfinite(request.standoff) && request.standoff >= 0.0))
    throw InputError("AntipodalRequest.standoff: must be finite and >= 0, got " +
                     format_number(request.standoff));
}

/// The unit "up" of the request: the table's normal, else the sampling frame's z.
Vector3d up_direction(const AntipodalRequest& request) {
  return request.table ? Vector3d(request.table->normal.normalized())
                       : Vector3d(request.sampling_frame.col(2));
}

/// The palm origin that puts the grip point at `target` with rotation R, moved back along the
/// approach when the fingertips would come nearer the table than the clearance (a grasp from
/// above on a low object closes higher, as the heuristic's raised top grasps).
Vector3d palm_origin(const Eigen::Matrix3d& R, const Vector3d& target,
                     const AntipodalRequest& request) {
  Vector3d origin = target - R * request.grip_point;
  if (!request.table) return origin;
  const Vector3d up = request.table->normal.normalized();
  const double offset = request.table->offset / request.table->normal.norm();
  const Vector3d approach = R.col(2);
  const double descent = -approach.dot(up);  // > 0 for an approach from above
  const double tip_height = up.dot(origin + request.finger_reach * approach) + offset;
  if (descent > 1e-6 && tip_height < request.table_clearance)
    origin -= (request.table_clearance - tip_height) / descent * approach;
  return origin;
}

/// The candidates of one pair: `approaches` palm orientations about the pair's line.
void add_pair_candidates(const AntipodalPair& pair, std::size_t primitive_index,
                         const AntipodalRequest& request, std::vector<GraspCandidate>& out) {
  const Vector3d u = (pair.p2 - pair.p1).normalized();
  const Vector3d up = up_direction(request);
  // Approach 0: straight down projected perpendicular to the line (a horizontal one when the
  // line is vertical).
  Vector3d w0 = -up - (-up).dot(u) * u;
  if (w0.norm() < 1e-6) w0 = azimuth_zero(request.sampling_frame, u);
  w0.normalize();
  const Vector3d w1 = u.cross(w0);
  const Vector3d midpoint = 0.5 * (pair.p1 + pair.p2);
  for (int k = 0; k < request.approaches; ++k) {
    const double phi = 2.0 * M_PI * k / request.approaches;
    const Vector3d approach = std::cos(phi) * w0 + std::sin(phi) * w1;
    if (request.table && approach.dot(up) > 1e-9) continue;  // from below the table
    Eigen::Matrix3d R;
    R.col(2) = approach;
    R.col(1) = u;  // the jaws close along the palm's y
    R.col(0) = u.cross(approach);
    GraspCandidate candidate;
    candidate.start_pose.linear() = R;
    candidate.start_pose.translation() =
        palm_origin(R, midpoint, request) - request.standoff * approach;
    candidate.max_approach = request.standoff;
    candidate.pregrasp = Pregrasp::Pinch;
    candidate.roll = phi;
    candidate.primitive_index = primitive_index;
    candidate.label = "antipodal " + pair.label + " a" + std::to_string(k);
    candidate.surface_point = midpoint;
    out.push_back(std::move(candidate));
  }
}

}  // namespace

std::vector<AntipodalPair> antipodal_pairs(const Primitive& primitive,
                                           const AntipodalRequest& request) {
  check(request);
  Primitive checked = primitive;
  validate(checked, "antipodal_pairs: primitive");
  PairSink sink(request);
  std::visit([&](const auto& shape) { pairs_of(shape, sink); }, checked);
  return sink.take();
}

std::vector<GraspCandidate> antipodal_candidates(const Object& object,
                                                 const AntipodalRequest& request) {
  std::vector<GraspCandidate> candidates;
  for (std::size_t p = 0; p < object.primitives.size(); ++p)
    for (const AntipodalPair& pair : antipodal_pairs(object.primitives[p], request))
      add_pair_candidates(pair, p, request, candidates);
  return candidates;
}

namespace {

/// The distance between the hand's first two fingertips at DOF values `dofs`.
double fingertip_gap(const HandModel& hand, const Eigen::VectorXd& dofs) {
  const std::vector<Eigen::Isometry3d> poses = hand.link_poses(hand.joint_values(dofs));
  return (hand.fingertip_position(poses, 0) - hand.fingertip_position(poses, 1)).norm();
}

Eigen::VectorXd closed_dofs(const HandModel& hand) {
  Eigen::VectorXd dofs(static_cast<Eigen::Index>(hand.dofs().size()));
  for (std::size_t d = 0; d < hand.dofs().size(); ++d)
    dofs[static_cast<Eigen::Index>(d)] = hand.dofs()[d].closed_value();
  return dofs;
}

}  // namespace

bool is_two_jaw(const HandModel& hand) {
  const auto closing = std::count_if(hand.dofs().begin(), hand.dofs().end(),
                                     [](const HandDof& dof) { return dof.closes(); });
  if (closing != 1 || hand.fingertips().size() != 2 || hand.pregrasps().empty()) return false;
  return fingertip_gap(hand, closed_dofs(hand)) <
         fingertip_gap(hand, hand.pregrasps().front().dofs);
}

AntipodalRequest antipodal_request_for(const HandModel& hand, const AntipodalRequest& base) {
  AntipodalRequest request = base;
  const Eigen::VectorXd& open = hand.pregrasps().front().dofs;
  constexpr double kPadClearance = 2e-3;  // m each side: the open pads pass around the pair
  request.max_width = fingertip_gap(hand, open) - 2.0 * kPadClearance;
  request.min_width = fingertip_gap(hand, closed_dofs(hand)) + 1e-3;
  request.grip_point = hand.T_palm_tcp().translation();
  const std::vector<Eigen::Isometry3d> poses = hand.link_poses(hand.joint_values(open));
  double reach = 0.0;
  for (std::size_t l = 0; l < hand.links().size(); ++l) {
    if (hand.links()[l].finger < 0) continue;
    for (const Eigen::Vector3d& v : hand.links()[l].mesh.vertices)
      reach = std::max(reach, (poses[l] * v).z());
  }
  request.finger_reach = reach;
  return request;
}

}  // namespace primgrasp
