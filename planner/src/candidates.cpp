#include <cmath>
#include <optional>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/candidates.hpp>
#include <string>
#include <type_traits>
#include <variant>

#include "miller_sampling.hpp"

namespace primgrasp {
namespace {

using Eigen::Vector3d;

/// P, S, R and the flips of one density mode (see the header's table).
struct Density {
  int planes = 1;
  int steps = 4;
  int rolls = 2;
  bool flips = false;
};

Density revolution_density(int mode, double radius, double length) {
  switch (mode) {
    case 1:
      return {1, azimuth_steps(mode, radius), 2, false};
    case 2:
      return {2 * floor_mm(length, 100.0) + 1, azimuth_steps(mode, radius), 4, false};
    default:
      return {2 * floor_mm(length, 80.0) + 3, azimuth_steps(mode, radius), 4, true};
  }
}

int grid_points(int mode, double side) {
  switch (mode) {
    case 1:
      return 1;
    case 2:
      return 2 * floor_mm(side, 100.0) + 1;
    default:
      return 2 * floor_mm(side, 50.0) + 1;
  }
}

/// Builds candidates of one primitive: keeps the request and the label prefix in one place.
class CandidateSink {
 public:
  explicit CandidateSink(const CandidateRequest& request) : request_(request) {}

  /// A candidate whose thumb is cos(roll) e0 + sin(roll) (approach x e0); e0 unit and
  /// perpendicular to the unit approach.
  void add(const Vector3d& surface_point, const Vector3d& approach, const Vector3d& e0, double roll,
           Pregrasp pregrasp, std::string label) {
    const Vector3d thumb = std::cos(roll) * e0 + std::sin(roll) * approach.cross(e0);
    const Vector3d z = approach;
    const Vector3d y = -thumb;
    const Vector3d x = y.cross(z);
    GraspCandidate candidate;
    candidate.start_pose.linear().col(0) = x;
    candidate.start_pose.linear().col(1) = y;
    candidate.start_pose.linear().col(2) = z;
    candidate.start_pose.translation() = surface_point - request_.standoff * approach;
    candidate.pregrasp = pregrasp;
    candidate.roll = roll;
    candidate.label = std::move(label);
    candidate.surface_point = surface_point;
    candidates_.push_back(std::move(candidate));
  }

  /// R candidates evenly rolled about the approach (spherical unless told otherwise).
  void add_rolls(const Vector3d& surface_point, const Vector3d& approach, const Vector3d& e0,
                 int rolls, const std::string& label, Pregrasp pregrasp = Pregrasp::Spherical) {
    for (int k = 0; k < rolls; ++k) {
      add(surface_point, approach, e0, 2.0 * M_PI * k / rolls, pregrasp,
          label + " r" + std::to_string(k));
    }
  }

  const CandidateRequest& request() const { return request_; }
  std::vector<GraspCandidate> take() { return std::move(candidates_); }

 private:
  const CandidateRequest& request_;
  std::vector<GraspCandidate> candidates_;
};

void sample(const Sphere& sphere, const Density& d, CandidateSink& sink) {
  const CandidateRequest& request = sink.request();
  if (2.0 * sphere.radius > request.max_span) return;
  // A small sphere is also wrapped (the thesis heuristic's grasp of it): its spherical
  // candidates all close as three fingertips at its equator.
  const bool wraps = sphere.radius < request.small_sphere_wrap_radius;
  const auto add_approach = [&](const Vector3d& out, const Vector3d& e0, const std::string& label) {
    const Vector3d surface_point = sphere.center + sphere.radius * out;
    sink.add_rolls(surface_point, -out, e0, d.rolls, label);
    if (wraps)
      sink.add_rolls(surface_point, -out, e0, d.rolls, label + " wrap", Pregrasp::Cylindrical);
  };
  const Vector3d X = request.sampling_frame.col(0);
  const Vector3d Y = request.sampling_frame.col(1);
  const Vector3d Z = request.sampling_frame.col(2);
  const int rings = d.steps / 2;  // polar step 2 pi / S from pole to pole
  for (int ring = 0; ring <= rings; ++ring) {
    const double theta = M_PI * ring / rings;
    if (ring == 0 || ring == rings) {
      add_approach(ring == 0 ? Z : Vector3d(-Z), X,
                   ring == 0 ? "sphere pole top" : "sphere pole bottom");
      continue;
    }
    // GraspIt!'s azimuth count per ring, each azimuth once (GraspIt! repeats phi = 0 at 2 pi).
    const int azimuths = static_cast<int>(d.steps * std::sin(theta)) + 1;
    for (int step = 0; step < azimuths; ++step) {
      const double phi = 2.0 * M_PI * step / azimuths;
      const Vector3d out =
          std::sin(theta) * (std::cos(phi) * X + std::sin(phi) * Y) + std::cos(theta) * Z;
      const Vector3d east = -std::sin(phi) * X + std::cos(phi) * Y;
      add_approach(out, east, "sphere ring" + std::to_string(ring) + " s" + std::to_string(step));
    }
  }
}

/// Cylindrical candidates with the thumb along `wrap` (roll 0) and rotated 90 deg (roll pi/2),
/// plus both flipped in mode 3. `allow_wrap`/`allow_other` are the size gates of the two.
void add_side_pair(CandidateSink& sink, const Vector3d& surface_point, const Vector3d& approach,
                   const Vector3d& wrap, bool flips, bool allow_wrap, bool allow_other,
                   const std::string& label, const char* other_name) {
  const int orientations = flips ? 4 : 2;
  for (int k = 0; k < orientations; ++k) {
    const bool is_wrap = k % 2 == 0;
    if (is_wrap ? !allow_wrap : !allow_other) continue;
    std::string name = label + " " + (is_wrap ? "wrap" : other_name);
    if (k >= 2) name += " flip";
    sink.add(surface_point, approach, wrap, M_PI_2 * k, Pregrasp::Cylindrical, name);
  }
}

void sample(const Cylinder& cylinder, const Density& d, CandidateSink& sink) {
  const CandidateRequest& request = sink.request();
  const Vector3d& axis = cylinder.axis;
  const Vector3d e0 = azimuth_zero(request.sampling_frame, axis);
  const Vector3d e1 = axis.cross(e0);
  const double diameter = 2.0 * cylinder.radius;
  const Vector3d top = cylinder.center + 0.5 * cylinder.height * axis;
  const Vector3d bottom = cylinder.center - 0.5 * cylinder.height * axis;
  if (diameter >= request.min_span && diameter <= request.max_span) {
    sink.add_rolls(top, -axis, e0, d.rolls, "cylinder end top");
    sink.add_rolls(bottom, axis, e0, d.rolls, "cylinder end bottom");
  }
  const bool allow_wrap =
      diameter <= request.max_span && cylinder.height >= request.min_wrap_height;
  const bool allow_axial = cylinder.height <= request.max_span;
  for (int plane = 0; plane < d.planes; ++plane) {
    const double t = -0.5 * cylinder.height + (plane + 1) * cylinder.height / (d.planes + 1);
    for (int step = 0; step < d.steps; ++step) {
      const double phi = 2.0 * M_PI * step / d.steps;
      const Vector3d radial = std::cos(phi) * e0 + std::sin(phi) * e1;
      const Vector3d approach = -radial;
      const Vector3d wrap = approach.cross(axis).normalized();  // tangential
      add_side_pair(sink, cylinder.center + t * axis + cylinder.radius * radial, approach, wrap,
                    d.flips, allow_wrap, allow_axial,
                    "cylinder side p" + std::to_string(plane) + " s" + std::to_string(step),
                    "axial");
    }
  }
}

void sample(const Cone& cone, const Density& d, CandidateSink& sink) {
  const CandidateRequest& request = sink.request();
  const Vector3d& axis = cone.axis;  // apex -> base
  const Vector3d e0 = azimuth_zero(request.sampling_frame, axis);
  const Vector3d e1 = axis.cross(e0);
  const double tan_a = std::tan(cone.half_angle);
  const double far = cone.offset + cone.height;  // apex -> base cap
  const double base_radius = far * tan_a;
  const double near_radius = cone.offset * tan_a;
  const double slant = cone.height / std::cos(cone.half_angle);  // of the frustum
  const double base_diameter = 2.0 * base_radius;
  if (base_diameter >= request.min_span) {
    if (2.0 * near_radius <= request.max_span) {
      sink.add_rolls(cone.apex + cone.offset * axis, axis, e0, d.rolls, "cone end apex");
    }
    if (base_diameter <= request.max_span) {
      sink.add_rolls(cone.apex + far * axis, -axis, e0, d.rolls, "cone end base");
    }
  }
  const bool allow_wrap_length = slant >= request.min_wrap_height;
  const bool allow_slant = slant <= request.max_span;
  const double cos_a = std::cos(cone.half_angle);
  const double sin_a = std::sin(cone.half_angle);
  for (int plane = 0; plane < d.planes; ++plane) {
    const double s = (plane + 1) * slant / (d.planes + 1);  // from the base rim
    const double along = far - s * cos_a;                   // apex -> foot, along the axis
    const double radius = along * tan_a;
    const bool allow_wrap = allow_wrap_length && 2.0 * radius <= request.max_span;
    for (int step = 0; step < d.steps; ++step) {
      const double phi = 2.0 * M_PI * step / d.steps;
      const Vector3d radial = std::cos(phi) * e0 + std::sin(phi) * e1;
      const Vector3d normal = cos_a * radial - sin_a * axis;  // outward, normal to the slant
      const Vector3d approach = -normal;
      const Vector3d wrap = approach.cross(axis).normalized();
      add_side_pair(sink, cone.apex + along * axis + radius * radial, approach, wrap, d.flips,
                    allow_wrap, allow_slant,
                    "cone side p" + std::to_string(plane) + " s" + std::to_string(step), "slant");
    }
  }
  const bool allow_rim_wrap = allow_wrap_length && base_diameter <= request.max_span;
  for (int step = 0; step < d.steps; ++step) {
    const double phi = 2.0 * M_PI * step / d.steps;
    const Vector3d radial = std::cos(phi) * e0 + std::sin(phi) * e1;
    const Vector3d slant_normal = cos_a * radial - sin_a * axis;
    // Bisector of the base cap's normal (+axis) and the slant's normal, pointing out.
    const Vector3d approach = -(axis + slant_normal).normalized();
    const Vector3d wrap = approach.cross(axis).normalized();
    add_side_pair(sink, cone.apex + far * axis + base_radius * radial, approach, wrap, d.flips,
                  allow_rim_wrap, allow_slant, "cone rim s" + std::to_string(step), "slant");
  }
}

/// A grid of n_u x n_v points at -L/2 + k L/(n+1) over a face with centre `center`, unit
/// in-face axes u, v and extents; cylindrical with the thumb along u (t0) and rotated 90 deg
/// (t90), plus t180, t270 for orientations = 4. `thumb_extent(k)` is the object's extent along the
/// thumb of orientation k for the size gate.
template <class ExtentAlongThumb>
void sample_face(CandidateSink& sink, int mode, int orientations, const Vector3d& center,
                 const Vector3d& approach, const Vector3d& u, double extent_u, const Vector3d& v,
                 double extent_v, const std::string& label, ExtentAlongThumb thumb_extent) {
  const int n_u = grid_points(mode, extent_u);
  const int n_v = grid_points(mode, extent_v);
  for (int a = 0; a < n_u; ++a) {
    for (int b = 0; b < n_v; ++b) {
      const Vector3d point = center + (-0.5 + (a + 1.0) / (n_u + 1)) * extent_u * u +
                             (-0.5 + (b + 1.0) / (n_v + 1)) * extent_v * v;
      for (int k = 0; k < orientations; ++k) {
        if (thumb_extent(k) > sink.request().max_span) continue;
        sink.add(point, approach, u, M_PI_2 * k, Pregrasp::Cylindrical,
                 label + " g" + std::to_string(a) + "," + std::to_string(b) + " t" +
                     std::to_string(90 * k));
      }
    }
  }
}

void sample(const Box& box, int mode, CandidateSink& sink) {
  const Eigen::Matrix3d R = box.orientation.normalized().toRotationMatrix();
  const char* axis_names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const int k = (i + 2) % 3;
    for (int sign : {1, -1}) {
      const Vector3d out = sign * R.col(i);
      // The face centre is half the extent from the box centre (GraspIt! used the full one).
      const Vector3d face_center = box.center + 0.5 * box.size(i) * out;
      const Vector3d approach = -out;
      const Vector3d u = R.col(j);
      // Thumb of orientation m: along u for even m, along approach x u (= axis k) for odd m.
      auto extent = [&](int m) { return m % 2 == 0 ? box.size(j) : box.size(k); };
      sample_face(sink, mode, mode == 3 || sink.request().box_face_flips ? 4 : 2, face_center,
                  approach, u, box.size(j), R.col(k), box.size(k),
                  std::string("box face ") + (sign > 0 ? "+" : "-") + axis_names[i], extent);
    }
  }
}

void sample(const PlanePatch& patch, int mode, CandidateSink& sink) {
  const Vector3d y_axis = patch.normal.cross(patch.x_axis);
  auto extent = [&](int m) { return m % 2 == 0 ? patch.width : patch.height; };
  sample_face(sink, mode, mode == 3 ? 4 : 2, patch.center, -patch.normal, patch.x_axis, patch.width,
              y_axis, patch.height, "plane", extent);
}

void check_request(const CandidateRequest& request) {
  if (request.density < 1 || request.density > 3) {
    throw InputError("candidates: density: must be 1, 2 or 3, got " +
                     std::to_string(request.density));
  }
  if (!std::isfinite(request.standoff) || request.standoff < 0.0) {
    throw InputError("candidates: standoff: must be finite and >= 0, got " +
                     std::to_string(request.standoff));
  }
  for (const double value : {request.max_span, request.min_span, request.min_wrap_height}) {
    if (!std::isfinite(value) || value < 0.0) {
      throw InputError(
          "candidates: spans: max_span, min_span and min_wrap_height must be "
          "finite and >= 0, got " +
          std::to_string(value));
    }
  }
  if (!std::isfinite(request.open_finger_reach) || request.open_finger_reach <= 0.0) {
    throw InputError("candidates: open_finger_reach: must be finite and positive, got " +
                     std::to_string(request.open_finger_reach));
  }
  if (!(request.raise_max_tilt >= 0.0 && request.raise_max_tilt < M_PI_2)) {
    throw InputError("candidates: raise_max_tilt: must be in [0, pi/2), got " +
                     std::to_string(request.raise_max_tilt));
  }
  if (!std::isfinite(request.small_sphere_wrap_radius) || request.small_sphere_wrap_radius < 0.0) {
    throw InputError("candidates: small_sphere_wrap_radius: must be finite and >= 0, got " +
                     std::to_string(request.small_sphere_wrap_radius));
  }
  if (request.table && (!request.table->normal.allFinite() || request.table->normal.norm() < 1e-9 ||
                        !std::isfinite(request.table->offset))) {
    throw InputError("candidates: table: normal must be finite and non-zero, offset finite");
  }
  const Eigen::Matrix3d& F = request.sampling_frame;
  if (!F.allFinite() || !(F.transpose() * F).isIdentity(1e-9) || F.determinant() < 0.0) {
    throw InputError("candidates: sampling_frame: must be a rotation matrix");
  }
}

}  // namespace

std::optional<GraspCandidate> raised_variant(const GraspCandidate& candidate, const Table& table,
                                             double standoff, double open_finger_reach,
                                             double max_tilt) {
  const double scale = table.normal.norm();
  const Vector3d up = table.normal / scale;
  const Vector3d approach = candidate.approach();
  const double cos_tilt = -approach.dot(up);
  if (cos_tilt < std::cos(max_tilt) || cos_tilt <= 0.0) return std::nullopt;
  const double height = up.dot(candidate.surface_point) + table.offset / scale;
  const double short_of_surface = open_finger_reach - height / cos_tilt;
  if (short_of_surface <= 0.0) return std::nullopt;  // the open fingers stay above the table
  GraspCandidate raised = candidate;
  raised.start_pose.translation() =
      candidate.surface_point - (short_of_surface + standoff) * approach;
  raised.max_approach = standoff;
  raised.label += " raised";
  return raised;
}

std::vector<GraspCandidate> sample_candidates(const Primitive& primitive,
                                              const CandidateRequest& request) {
  check_request(request);
  Primitive checked = primitive;
  validate(checked, "candidates: primitive");
  CandidateSink sink(request);
  std::visit(
      [&](const auto& shape) {
        using Shape = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<Shape, Sphere>) {
          sample(shape, revolution_density(request.density, shape.radius, 0.0), sink);
        } else if constexpr (std::is_same_v<Shape, Cylinder>) {
          sample(shape, revolution_density(request.density, shape.radius, shape.height), sink);
        } else if constexpr (std::is_same_v<Shape, Cone>) {
          const double base_radius = (shape.offset + shape.height) * std::tan(shape.half_angle);
          const double slant = shape.height / std::cos(shape.half_angle);
          sample(shape, revolution_density(request.density, base_radius, slant), sink);
        } else {
          sample(shape, request.density, sink);
        }
      },
      checked);
  std::vector<GraspCandidate> sampled = sink.take();
  if (!request.table) return sampled;
  std::vector<GraspCandidate> out;
  out.reserve(sampled.size());
  for (GraspCandidate& candidate : sampled) {
    std::optional<GraspCandidate> raised =
        raised_variant(candidate, *request.table, request.standoff, request.open_finger_reach,
                       request.raise_max_tilt);
    out.push_back(std::move(candidate));
    if (raised) out.push_back(std::move(*raised));
  }
  return out;
}

std::vector<GraspCandidate> sample_candidates(const Object& object,
                                              const CandidateRequest& request) {
  std::vector<GraspCandidate> all;
  for (std::size_t i = 0; i < object.primitives.size(); ++i) {
    std::vector<GraspCandidate> some = sample_candidates(object.primitives[i], request);
    for (GraspCandidate& candidate : some) {
      candidate.primitive_index = i;
      all.push_back(std::move(candidate));
    }
  }
  return all;
}

}  // namespace primgrasp
