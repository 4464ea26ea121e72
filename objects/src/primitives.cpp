#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/overloaded.hpp>
#include <primgrasp/objects/primitives.hpp>

namespace primgrasp {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

/// Any unit vector perpendicular to the unit vector `a`.
Vector3d any_perpendicular(const Vector3d& a) {
  const Vector3d helper = std::abs(a.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return a.cross(helper).normalized();
}

// A cylinder and a cone frustum are solids of revolution: their geometry reduces to a 2D
// profile in (rho, t), rho the distance from the axis and t the position along it. The profile
// boundary is near cap (0,t0)-(r0,t0), side (r0,t0)-(r1,t1), far cap (r1,t1)-(0,t1); the axis
// itself is inside the solid, not boundary.
struct Profile {
  Vector3d base;  // the point t = 0 of the axis
  Vector3d axis;  // unit
  double t0, t1, r0, r1;
};

Profile profile_of(const Cylinder& c) {
  return {c.center, c.axis, -0.5 * c.height, 0.5 * c.height, c.radius, c.radius};
}

Profile profile_of(const Cone& c) {
  const double tan_a = std::tan(c.half_angle);
  return {c.apex,           c.axis,
          c.offset,         c.offset + c.height,
          c.offset * tan_a, (c.offset + c.height) * tan_a};
}

struct ProfileQuery {
  double distance;   // signed
  Vector3d closest;  // on the surface
  Vector3d normal;   // outward, unit
};

Vector2d closest_on_segment(const Vector2d& a, const Vector2d& b, const Vector2d& p) {
  const Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  if (len2 == 0.0) return a;
  const double s = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
  return a + s * d;
}

ProfileQuery query_profile(const Profile& pr, const Vector3d& p) {
  const Vector3d rel = p - pr.base;
  const double t = rel.dot(pr.axis);
  const Vector3d radial = rel - t * pr.axis;
  const double rho = radial.norm();
  const Vector3d radial_dir = rho > 1e-15 ? Vector3d(radial / rho) : any_perpendicular(pr.axis);
  const Vector2d q(rho, t);

  const Vector2d corners[4] = {{0.0, pr.t0}, {pr.r0, pr.t0}, {pr.r1, pr.t1}, {0.0, pr.t1}};
  double best = std::numeric_limits<double>::infinity();
  Vector2d best_point = corners[0];
  Vector2d best_normal(0.0, -1.0);
  for (int s = 0; s < 3; ++s) {
    const Vector2d& a = corners[s];
    const Vector2d& b = corners[s + 1];
    if ((b - a).squaredNorm() == 0.0) continue;  // the tip of a full cone: no near cap
    const Vector2d c = closest_on_segment(a, b, q);
    const double d = (q - c).norm();
    if (d < best) {
      best = d;
      best_point = c;
      const Vector2d dir = (b - a).normalized();
      best_normal = Vector2d(dir.y(), -dir.x());  // boundary runs counter-clockwise: right side
    }
  }
  const double r_at_t = pr.r0 + (pr.r1 - pr.r0) * (t - pr.t0) / (pr.t1 - pr.t0);
  const bool inside = t >= pr.t0 && t <= pr.t1 && rho <= r_at_t;
  // Outside, the gradient of the distance is the direction from the closest point (this is the
  // face normal except beyond an edge, where it turns smoothly around the edge).
  if (!inside && best > 1e-12) best_normal = (q - best_point) / best;
  ProfileQuery result;
  result.distance = inside ? -best : best;
  result.closest = pr.base + best_point.y() * pr.axis + best_point.x() * radial_dir;
  result.normal = (best_normal.y() * pr.axis + best_normal.x() * radial_dir).normalized();
  return result;
}

struct BoxQuery {
  double distance;
  Vector3d closest;
  Vector3d normal;
};

BoxQuery query_box(const Box& box, const Vector3d& p) {
  const Eigen::Matrix3d R = box.orientation.normalized().toRotationMatrix();
  const Vector3d q = R.transpose() * (p - box.center);
  const Vector3d h = 0.5 * box.size;
  const Vector3d excess = q.cwiseAbs() - h;
  BoxQuery result;
  if (excess.maxCoeff() > 0.0) {
    const Vector3d c = q.cwiseMax(-h).cwiseMin(h);
    const double d = (q - c).norm();
    result.distance = d;
    result.closest = box.center + R * c;
    result.normal = R * ((q - c) / d);
    return result;
  }
  // Inside or on the surface: the nearest face is the one with the largest (least negative)
  // excess.
  int axis = 0;
  excess.maxCoeff(&axis);
  const double sign = q[axis] >= 0.0 ? 1.0 : -1.0;
  Vector3d c = q;
  c[axis] = sign * h[axis];
  result.distance = excess[axis];
  result.closest = box.center + R * c;
  result.normal = R.col(axis) * sign;
  return result;
}

std::string got(double v) { return ", got " + format_number(v); }

void check_finite(double v, const std::string& where, const char* field) {
  if (!std::isfinite(v)) throw InputError(where + ": " + field + ": must be finite" + got(v));
}

void check_finite(const Vector3d& v, const std::string& where, const char* field) {
  if (!v.allFinite())
    throw InputError(where + ": " + field + ": must be finite, got " + format_vector(v));
}

void check_positive(double v, const std::string& where, const char* field) {
  check_finite(v, where, field);
  if (!(v > 0.0)) throw InputError(where + ": " + field + ": must be positive" + got(v));
}

void check_unit(Vector3d& v, const std::string& where, const char* field, bool normalize) {
  check_finite(v, where, field);
  const double n = v.norm();
  if (!(n > 1e-12))
    throw InputError(where + ": " + field + ": must be non-zero, got " + format_vector(v));
  if (normalize) {
    v /= n;
  } else if (std::abs(n - 1.0) > 1e-6) {
    throw InputError(where + ": " + field + ": must be a unit vector, got " + format_vector(v) +
                     " (norm " + format_number(n) + ")");
  }
}

}  // namespace

std::string type_name(const Primitive& primitive) {
  return std::visit(
      Overloaded{[](const Sphere&) { return "sphere"; }, [](const Cylinder&) { return "cylinder"; },
                 [](const Cone&) { return "cone"; }, [](const Box&) { return "box"; },
                 [](const PlanePatch&) { return "plane"; }},
      primitive);
}

void validate(Primitive& primitive, const std::string& where, bool normalize) {
  std::visit(
      Overloaded{
          [&](Sphere& s) {
            check_finite(s.center, where, "center");
            check_positive(s.radius, where, "radius");
          },
          [&](Cylinder& c) {
            check_finite(c.center, where, "center");
            check_unit(c.axis, where, "axis", normalize);
            check_positive(c.radius, where, "radius");
            check_positive(c.height, where, "height");
          },
          [&](Cone& c) {
            check_finite(c.apex, where, "apex");
            check_unit(c.axis, where, "axis", normalize);
            check_finite(c.half_angle, where, "half_angle");
            if (!(c.half_angle > 0.0 && c.half_angle < M_PI / 2))
              throw InputError(where + ": half_angle: must be in (0, pi/2) rad" +
                               got(c.half_angle));
            check_finite(c.offset, where, "offset");
            if (!(c.offset >= 0.0))
              throw InputError(where + ": offset: must be non-negative" + got(c.offset));
            check_positive(c.height, where, "height");
          },
          [&](Box& b) {
            check_finite(b.center, where, "center");
            check_finite(b.size, where, "size");
            for (int i = 0; i < 3; ++i)
              if (!(b.size[i] > 0.0))
                throw InputError(where + ": size: every edge length must be positive, got " +
                                 format_vector(b.size));
            const Eigen::Vector4d q = b.orientation.coeffs();
            if (!q.allFinite() || !(q.norm() > 1e-12))
              throw InputError(where + ": orientation: must be a finite non-zero quaternion");
            if (normalize) {
              b.orientation.normalize();
            } else if (std::abs(q.norm() - 1.0) > 1e-6) {
              throw InputError(where + ": orientation: must be a unit quaternion, norm " +
                               format_number(q.norm()));
            }
          },
          [&](PlanePatch& p) {
            check_finite(p.center, where, "center");
            check_unit(p.normal, where, "normal", normalize);
            check_unit(p.x_axis, where, "x_axis", normalize);
            const double dot = p.normal.dot(p.x_axis);
            if (normalize && std::abs(dot) < 0.99) {
              // Fitted planes carry small errors: keep the x direction, make it exact.
              p.x_axis = (p.x_axis - dot * p.normal).normalized();
            } else if (std::abs(dot) > 1e-6) {
              throw InputError(where + ": x_axis: must be perpendicular to normal, dot product " +
                               format_number(dot));
            }
            check_positive(p.width, where, "width");
            check_positive(p.height, where, "height");
          }},
      primitive);
}

Primitive transformed(const Primitive& primitive, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return std::visit(
      Overloaded{
          [&](const Sphere& s) -> Primitive {
            return Sphere{T * s.center, s.radius};
          },
          [&](const Cylinder& c) -> Primitive {
            return Cylinder{T * c.center, R * c.axis, c.radius, c.height};
          },
          [&](const Cone& c) -> Primitive {
            return Cone{T * c.apex, R * c.axis, c.half_angle, c.offset, c.height};
          },
          [&](const Box& b) -> Primitive {
            return Box{T * b.center, b.size, (Eigen::Quaterniond(R) * b.orientation).normalized()};
          },
          [&](const PlanePatch& p) -> Primitive {
            return PlanePatch{T * p.center, R * p.normal, R * p.x_axis, p.width, p.height};
          }},
      primitive);
}

Primitive scaled(const Primitive& primitive, double f) {
  return std::visit(
      Overloaded{[&](const Sphere& s) -> Primitive {
                   return Sphere{f * s.center, f * s.radius};
                 },
                 [&](const Cylinder& c) -> Primitive {
                   return Cylinder{f * c.center, c.axis, f * c.radius, f * c.height};
                 },
                 [&](const Cone& c) -> Primitive {
                   return Cone{f * c.apex, c.axis, c.half_angle, f * c.offset, f * c.height};
                 },
                 [&](const Box& b) -> Primitive {
                   return Box{f * b.center, f * b.size, b.orientation};
                 },
                 [&](const PlanePatch& p) -> Primitive {
                   return PlanePatch{f * p.center, p.normal, p.x_axis, f * p.width, f * p.height};
                 }},
      primitive);
}

Box plane_patch_slab(const PlanePatch& p) {
  Eigen::Matrix3d R;
  R.col(0) = p.x_axis;
  R.col(1) = p.normal.cross(p.x_axis);
  R.col(2) = p.normal;
  return Box{p.center - 0.5 * kPlanePatchThickness * p.normal,
             Vector3d(p.width, p.height, kPlanePatchThickness), Eigen::Quaterniond(R).normalized()};
}

double signed_distance(const Primitive& primitive, const Vector3d& p) {
  return std::visit(
      Overloaded{[&](const Sphere& s) { return (p - s.center).norm() - s.radius; },
                 [&](const Cylinder& c) { return query_profile(profile_of(c), p).distance; },
                 [&](const Cone& c) { return query_profile(profile_of(c), p).distance; },
                 [&](const Box& b) { return query_box(b, p).distance; },
                 [&](const PlanePatch& pl) { return query_box(plane_patch_slab(pl), p).distance; }},
      primitive);
}

Vector3d outward_normal(const Primitive& primitive, const Vector3d& p) {
  return std::visit(
      Overloaded{[&](const Sphere& s) -> Vector3d {
                   const Vector3d d = p - s.center;
                   const double n = d.norm();
                   return n > 1e-15 ? Vector3d(d / n) : Vector3d::UnitZ();
                 },
                 [&](const Cylinder& c) { return query_profile(profile_of(c), p).normal; },
                 [&](const Cone& c) { return query_profile(profile_of(c), p).normal; },
                 [&](const Box& b) { return query_box(b, p).normal; },
                 [&](const PlanePatch& pl) { return query_box(plane_patch_slab(pl), p).normal; }},
      primitive);
}

Vector3d closest_surface_point(const Primitive& primitive, const Vector3d& p) {
  return std::visit(
      Overloaded{[&](const Sphere& s) -> Vector3d {
                   const Vector3d d = p - s.center;
                   const double n = d.norm();
                   const Vector3d dir = n > 1e-15 ? Vector3d(d / n) : Vector3d::UnitZ();
                   return s.center + s.radius * dir;
                 },
                 [&](const Cylinder& c) { return query_profile(profile_of(c), p).closest; },
                 [&](const Cone& c) { return query_profile(profile_of(c), p).closest; },
                 [&](const Box& b) { return query_box(b, p).closest; },
                 [&](const PlanePatch& pl) { return query_box(plane_patch_slab(pl), p).closest; }},
      primitive);
}

namespace {
// Frustum between radii r0 (near) and r1 (far), length h: volume and the centroid's distance
// from the near cap.
double frustum_volume(double r0, double r1, double h) {
  return M_PI * h / 3.0 * (r0 * r0 + r0 * r1 + r1 * r1);
}
double frustum_centroid_from_near(double r0, double r1, double h) {
  return h * (r0 * r0 + 2.0 * r0 * r1 + 3.0 * r1 * r1) / (4.0 * (r0 * r0 + r0 * r1 + r1 * r1));
}

// Largest distance from p to the circle of radius r about centre c in the plane normal to a.
double max_distance_to_circle(const Vector3d& c, const Vector3d& a, double r, const Vector3d& p) {
  const Vector3d rel = p - c;
  const double along = rel.dot(a);
  const double rho = (rel - along * a).norm();
  return std::hypot(along, rho + r);
}

std::array<Vector3d, 8> box_corners(const Box& b) {
  const Eigen::Matrix3d R = b.orientation.normalized().toRotationMatrix();
  std::array<Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    corners[i] = b.center + R * s.cwiseProduct(b.size);
  }
  return corners;
}

// Bounds of a disc of radius r about c, normal a (unit): extent r sqrt(1 - a_i^2) per axis.
Eigen::AlignedBox3d disc_bounds(const Vector3d& c, const Vector3d& a, double r) {
  const Vector3d e = r * (Vector3d::Ones() - a.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  return Eigen::AlignedBox3d(c - e, c + e);
}
}  // namespace

double volume(const Primitive& primitive) {
  return std::visit(
      Overloaded{[](const Sphere& s) { return 4.0 / 3.0 * M_PI * std::pow(s.radius, 3); },
                 [](const Cylinder& c) { return M_PI * c.radius * c.radius * c.height; },
                 [](const Cone& c) {
                   const Profile pr = profile_of(c);
                   return frustum_volume(pr.r0, pr.r1, c.height);
                 },
                 [](const Box& b) { return b.size.prod(); }, [](const PlanePatch&) { return 0.0; }},
      primitive);
}

Vector3d centroid(const Primitive& primitive) {
  return std::visit(
      Overloaded{
          [](const Sphere& s) { return s.center; }, [](const Cylinder& c) { return c.center; },
          [](const Cone& c) -> Vector3d {
            const Profile pr = profile_of(c);
            return c.apex +
                   (c.offset + frustum_centroid_from_near(pr.r0, pr.r1, c.height)) * c.axis;
          },
          [](const Box& b) { return b.center; }, [](const PlanePatch& p) { return p.center; }},
      primitive);
}

Eigen::AlignedBox3d bounding_box(const Primitive& primitive) {
  auto of_box = [](const Box& b) {
    Eigen::AlignedBox3d box;
    for (const Vector3d& c : box_corners(b)) box.extend(c);
    return box;
  };
  return std::visit(
      Overloaded{[](const Sphere& s) {
                   return Eigen::AlignedBox3d(s.center - Vector3d::Constant(s.radius),
                                              s.center + Vector3d::Constant(s.radius));
                 },
                 [](const Cylinder& c) {
                   Eigen::AlignedBox3d box =
                       disc_bounds(c.center - 0.5 * c.height * c.axis, c.axis, c.radius);
                   return box.extend(
                       disc_bounds(c.center + 0.5 * c.height * c.axis, c.axis, c.radius));
                 },
                 [](const Cone& c) {
                   const Profile pr = profile_of(c);
                   Eigen::AlignedBox3d box = disc_bounds(c.apex + pr.t0 * c.axis, c.axis, pr.r0);
                   return box.extend(disc_bounds(c.apex + pr.t1 * c.axis, c.axis, pr.r1));
                 },
                 of_box, [&](const PlanePatch& p) { return of_box(plane_patch_slab(p)); }},
      primitive);
}

double max_distance_to_surface(const Primitive& primitive, const Vector3d& point) {
  // Every primitive is convex, so its farthest point from `point` is an extreme point: on a
  // sphere opposite the point, on a cap circle, or at a box corner.
  auto of_box = [&](const Box& b) {
    double m = 0.0;
    for (const Vector3d& c : box_corners(b)) m = std::max(m, (c - point).norm());
    return m;
  };
  auto of_profile = [&](const Profile& pr) {
    return std::max(max_distance_to_circle(pr.base + pr.t0 * pr.axis, pr.axis, pr.r0, point),
                    max_distance_to_circle(pr.base + pr.t1 * pr.axis, pr.axis, pr.r1, point));
  };
  return std::visit(
      Overloaded{[&](const Sphere& s) { return (point - s.center).norm() + s.radius; },
                 [&](const Cylinder& c) { return of_profile(profile_of(c)); },
                 [&](const Cone& c) { return of_profile(profile_of(c)); }, of_box,
                 [&](const PlanePatch& p) { return of_box(plane_patch_slab(p)); }},
      primitive);
}

}  // namespace primgrasp
