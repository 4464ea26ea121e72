#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <vector>

namespace primgrasp {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

struct ProfilePoint {
  double rho;  // distance from the axis (0 only at the first or last point: a tip)
  double t;    // position along the axis
};

// Sweeps a profile (rho_i, t_i), t increasing, around the axis with n segments. A first or
// last point with rho = 0 becomes one tip vertex; otherwise the end is closed by a flat cap
// fanned from its centre. Triangles are counter-clockwise seen from outside. With sectors > 0
// only the first `sectors` of the n longitude sectors are built (an open strip, its vertices
// the closed sweep's own).
TriangleMesh sweep(const Vector3d& base, const Vector3d& axis, const std::vector<ProfilePoint>& pr,
                   int n, int sectors = 0) {
  const Vector3d u =
      axis.cross(std::abs(axis.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY()).normalized();
  const Vector3d v = axis.cross(u);  // u x v = axis
  const bool closed = sectors <= 0;
  const int built = closed ? n : sectors;
  const int columns = closed ? n : sectors + 1;  // vertices per ring
  TriangleMesh mesh;
  const bool tip_first = pr.front().rho == 0.0;
  const bool tip_last = pr.back().rho == 0.0;
  const int first_ring = tip_first ? 1 : 0;
  const int last_ring = static_cast<int>(pr.size()) - (tip_last ? 2 : 1);
  std::vector<int> ring_start;
  for (int i = first_ring; i <= last_ring; ++i) {
    ring_start.push_back(static_cast<int>(mesh.vertices.size()));
    for (int k = 0; k < columns; ++k) {
      const double phi = 2.0 * M_PI * k / n;
      mesh.vertices.push_back(base + pr[i].t * axis +
                              pr[i].rho * (std::cos(phi) * u + std::sin(phi) * v));
    }
  }
  auto ring = [&](int r, int k) { return ring_start[r] + (closed ? k % n : k); };
  const int rings = static_cast<int>(ring_start.size());
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < built; ++k) {
      mesh.triangles.emplace_back(ring(r, k), ring(r, k + 1), ring(r + 1, k + 1));
      mesh.triangles.emplace_back(ring(r, k), ring(r + 1, k + 1), ring(r + 1, k));
    }
  // The near end (smallest t): a tip or the centre of the near cap; both see the ring from -axis.
  const int near_centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(base + pr.front().t * axis);
  for (int k = 0; k < built; ++k)
    mesh.triangles.emplace_back(near_centre, ring(0, k + 1), ring(0, k));
  const int far_centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(base + pr.back().t * axis);
  for (int k = 0; k < built; ++k)
    mesh.triangles.emplace_back(far_centre, ring(rings - 1, k), ring(rings - 1, k + 1));
  return mesh;
}

// Ring radius factor that gives a regular n-gon the area of its circle: the mesh then keeps the
// analytic cross-section area, the vertices lying slightly outside the surface and the chord
// midpoints slightly inside it.
double area_preserving_scale(int n) {
  return std::sqrt(2.0 * M_PI / (n * std::sin(2.0 * M_PI / n)));
}

// Fewest segments (>= min_segments) for a circle of radius r whose area-preserving polygon
// stays within max_error of the circle on both sides.
int segments_for_radius(double r, const TessellationRequest& request) {
  const double e = request.max_chord_error;
  auto error = [&](int n) {
    const double s = area_preserving_scale(n);
    return std::max(r * (s - 1.0), r - r * s * std::cos(M_PI / n));
  };
  // Vertices are outside by about r pi^2 / (3 n^2): start a little below that estimate. The
  // estimate is taken in double, as a huge radius overflows an int.
  const double estimate = 0.9 * M_PI * std::sqrt(r / (3.0 * e));
  int n = std::max(request.min_segments,
                   static_cast<int>(std::min(estimate, double(request.max_segments))));
  while (n < request.max_segments && error(n) > e) ++n;
  return n;
}

void check_request(const TessellationRequest& request) {
  if (!(request.max_chord_error > 0.0) || !std::isfinite(request.max_chord_error))
    throw InputError("tessellation request: max_chord_error: must be finite and positive, got " +
                     format_number(request.max_chord_error));
  if (request.min_segments < 3 || request.min_segments > 100000)
    throw InputError("tessellation request: min_segments: must be in [3, 100000], got " +
                     std::to_string(request.min_segments));
  if (request.max_segments < request.min_segments || request.max_segments > 100000)
    throw InputError("tessellation request: max_segments: must be in [min_segments (" +
                     std::to_string(request.min_segments) + "), 100000], got " +
                     std::to_string(request.max_segments));
}

TriangleMesh tessellate_box(const Box& b) {
  const Eigen::Matrix3d R = b.orientation.normalized().toRotationMatrix();
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    const Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    mesh.vertices.push_back(b.center + R * s.cwiseProduct(b.size));
  }
  // Each face from its four corners (bit `axis` of the index fixed), wound so its normal points
  // away from the centre.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      auto corner = [&](int i, int j) { return (side << axis) | (i << a1) | (j << a2); };
      // (a1, a2, axis) is a cyclic order, so going 00 -> 10 -> 11 winds around +axis.
      Vector3i t1(corner(0, 0), corner(1, 0), corner(1, 1));
      Vector3i t2(corner(0, 0), corner(1, 1), corner(0, 1));
      if (side == 0) {
        std::swap(t1[1], t1[2]);
        std::swap(t2[1], t2[2]);
      }
      mesh.triangles.push_back(t1);
      mesh.triangles.push_back(t2);
    }
  return mesh;
}

// The profile of a unit sphere of m latitude bands, pole to pole.
std::vector<ProfilePoint> unit_sphere_profile(int m) {
  std::vector<ProfilePoint> profile;
  for (int i = 0; i <= m; ++i) {
    const double theta = M_PI * i / m;
    profile.push_back({i == 0 || i == m ? 0.0 : std::sin(theta), -std::cos(theta)});
  }
  return profile;
}

// How far a unit sphere swept with m bands and 2m longitudes, scaled radially to the analytic
// volume, strays from the surface (relative to the radius): its vertices lie outside by the
// scale, and each triangle's nearest point to the centre is its deepest. Every longitude sector
// is the same, so one sector gives both the volume (2m times the sector's, as cones from the
// centre) and the deepest point, at O(m) instead of the whole mesh's O(m^2).
double unit_sphere_error(int m) {
  const TriangleMesh sector =
      sweep(Vector3d::Zero(), Vector3d::UnitZ(), unit_sphere_profile(m), 2 * m, 1);
  double six_v = 0.0, deepest = 1.0;
  for (const Vector3i& t : sector.triangles) {
    const Vector3d &a = sector.vertices[t[0]], &b = sector.vertices[t[1]],
                   &c = sector.vertices[t[2]];
    six_v += a.dot(b.cross(c));
    deepest = std::min(deepest, closest_point_on_triangle(a, b, c, Vector3d::Zero()).norm());
  }
  const double scale = std::cbrt(4.0 / 3.0 * M_PI / (2 * m * six_v / 6.0));
  return std::max(scale - 1.0, 1.0 - scale * deepest);
}

TriangleMesh tessellate_sphere(const Sphere& s, const TessellationRequest& request) {
  const double r = s.radius, e = request.max_chord_error;
  // Latitude bands m, longitudes 2m (near-square quads at the equator). Build on the unit sphere,
  // scale radially so the volume is the analytic one, and accept the first m whose surface stays
  // within e of the sphere: vertices are its farthest points, and each triangle's nearest point
  // to the centre is its deepest.
  const int most_bands = std::max((request.min_segments + 1) / 2, request.max_segments / 2);
  const double estimate = 0.8 * M_PI * std::sqrt(r / (12.0 * e));
  int m = std::max((request.min_segments + 1) / 2,
                   static_cast<int>(std::min(estimate, double(most_bands))));
  while (m < most_bands && r * unit_sphere_error(m) > e)
    m = std::min(most_bands, m + std::max(1, m / 20));
  TriangleMesh mesh = sweep(Vector3d::Zero(), Vector3d::UnitZ(), unit_sphere_profile(m), 2 * m);
  const double scale = std::cbrt(4.0 / 3.0 * M_PI / signed_volume(mesh));
  return transformed(mesh, Eigen::Translation3d(s.center) * Eigen::Isometry3d::Identity(),
                     r * scale);
}

}  // namespace

TriangleMesh tessellate(const Primitive& primitive, const TessellationRequest& request) {
  check_request(request);
  Primitive checked = primitive;
  validate(checked, "tessellate " + type_name(primitive));
  if (const auto* s = std::get_if<Sphere>(&checked)) return tessellate_sphere(*s, request);
  if (const auto* c = std::get_if<Cylinder>(&checked)) {
    const int n = segments_for_radius(c->radius, request);
    const double rho = c->radius * area_preserving_scale(n);
    return sweep(c->center, c->axis, {{rho, -0.5 * c->height}, {rho, 0.5 * c->height}}, n);
  }
  if (const auto* c = std::get_if<Cone>(&checked)) {
    const double tan_a = std::tan(c->half_angle);
    const double r0 = c->offset * tan_a, r1 = (c->offset + c->height) * tan_a;
    const int n = segments_for_radius(r1, request);
    // Both rings scaled alike: every cross-section keeps its analytic area, so does the volume.
    const double s = area_preserving_scale(n);
    return sweep(c->apex, c->axis, {{r0 * s, c->offset}, {r1 * s, c->offset + c->height}}, n);
  }
  if (const auto* b = std::get_if<Box>(&checked)) return tessellate_box(*b);
  return tessellate_box(plane_patch_slab(std::get<PlanePatch>(checked)));
}

}  // namespace primgrasp
