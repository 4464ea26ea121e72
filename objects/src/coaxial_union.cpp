#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <primgrasp/objects/coaxial_union.hpp>
#include <primgrasp/objects/overloaded.hpp>

namespace primgrasp {
namespace {

using Eigen::Vector3d;

// The points that must lie on the common axis: a sphere's centre, the two ends of a cylinder's
// or a cone's axis segment. `axial` is false for a sphere (no direction of its own).
struct AxisSegment {
  Vector3d a, b;
  bool axial = true;
};

std::optional<AxisSegment> axis_segment(const Primitive& primitive) {
  return std::visit(
      Overloaded{
          [](const Sphere& s) -> std::optional<AxisSegment> {
            return AxisSegment{s.center, s.center, false};
          },
          [](const Cylinder& c) -> std::optional<AxisSegment> {
            return AxisSegment{c.center - 0.5 * c.height * c.axis,
                               c.center + 0.5 * c.height * c.axis};
          },
          [](const Cone& c) -> std::optional<AxisSegment> {
            return AxisSegment{c.apex + c.offset * c.axis, c.apex + (c.offset + c.height) * c.axis};
          },
          [](const Box&) -> std::optional<AxisSegment> { return std::nullopt; },
          [](const PlanePatch&) -> std::optional<AxisSegment> { return std::nullopt; }},
      primitive);
}

double distance_to_line(const Line& line, const Vector3d& p) {
  const Vector3d rel = p - line.origin;
  return (rel - rel.dot(line.direction) * line.direction).norm();
}

// One member's radius profile along the axis, z measured from the line's origin: r(z)^2 on
// [z0, z1] is a quadratic, evaluated from the member's own parameters (better conditioned than
// expanded coefficients).
struct RadiusProfile {
  enum class Kind { Constant, Linear, Sphere } kind = Kind::Constant;
  double z0 = 0.0, z1 = 0.0;
  double radius = 0.0;  // Constant: the radius; Sphere: the sphere's radius
  double slope = 0.0;   // Linear: r(z) = slope * (z - root)
  double root = 0.0;    // Linear: the cone's apex; Sphere: the centre

  double squared_radius(double z) const {
    switch (kind) {
      case Kind::Constant:
        return radius * radius;
      case Kind::Linear: {
        const double r = slope * (z - root);
        return r * r;
      }
      case Kind::Sphere: {
        const double d = z - root;
        return std::max(0.0, radius * radius - d * d);
      }
    }
    return 0.0;
  }

  // r(z)^2 as f0 + f1 w + f2 w^2 in w = z - m.
  std::array<double, 3> quadratic_about(double m) const {
    switch (kind) {
      case Kind::Constant:
        return {radius * radius, 0.0, 0.0};
      case Kind::Linear: {
        const double s2 = slope * slope, e = m - root;
        return {s2 * e * e, 2.0 * s2 * e, s2};
      }
      case Kind::Sphere: {
        const double e = m - root;
        return {radius * radius - e * e, -2.0 * e, -1.0};
      }
    }
    return {0.0, 0.0, 0.0};
  }
};

RadiusProfile radius_profile(const Primitive& primitive, const Line& line) {
  RadiusProfile p;
  std::visit(Overloaded{[&](const Sphere& s) {
                          p.kind = RadiusProfile::Kind::Sphere;
                          p.root = (s.center - line.origin).dot(line.direction);
                          p.radius = s.radius;
                          p.z0 = p.root - s.radius;
                          p.z1 = p.root + s.radius;
                        },
                        [&](const Cylinder& c) {
                          p.kind = RadiusProfile::Kind::Constant;
                          const double zc = (c.center - line.origin).dot(line.direction);
                          p.radius = c.radius;
                          p.z0 = zc - 0.5 * c.height;
                          p.z1 = zc + 0.5 * c.height;
                        },
                        [&](const Cone& c) {
                          // t = s (z - z_apex) from the apex along the cone's own axis.
                          p.kind = RadiusProfile::Kind::Linear;
                          const double s = c.axis.dot(line.direction) >= 0.0 ? 1.0 : -1.0;
                          p.root = (c.apex - line.origin).dot(line.direction);
                          p.slope = s * std::tan(c.half_angle);
                          const double za = p.root + s * c.offset;
                          const double zb = p.root + s * (c.offset + c.height);
                          p.z0 = std::min(za, zb);
                          p.z1 = std::max(za, zb);
                        },
                        [](const Box&) {}, [](const PlanePatch&) {}},
             primitive);
  return p;
}

// Roots of f0 + f1 w + f2 w^2 strictly inside (-half, half), appended to `roots` shifted by m.
// A tangency (no sign change) may be missed: the max of the profiles does not switch there.
void crossings(const std::array<double, 3>& f, double m, double half, std::vector<double>& roots) {
  // In u = w / half the interval is (-1, 1) and the coefficients comparable.
  const double a = f[2] * half * half, b = f[1] * half, c = f[0];
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0.0) return;  // identical profiles
  auto keep = [&](double u) {
    if (std::abs(u) < 1.0) roots.push_back(m + u * half);
  };
  if (std::abs(a) <= 1e-12 * scale) {
    if (std::abs(b) > 1e-12 * scale) keep(-c / b);
    return;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return;
  // The stable pair: q = -(b + sign(b) sqrt(disc)) / 2, roots q / a and c / q.
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  keep(q / a);
  if (q != 0.0) keep(c / q);
}

}  // namespace

std::optional<Line> common_axis(const std::vector<Primitive>& primitives) {
  if (primitives.empty()) return std::nullopt;
  std::vector<AxisSegment> segments;
  Eigen::AlignedBox3d extent;
  for (const Primitive& p : primitives) {
    const std::optional<AxisSegment> s = axis_segment(p);
    if (!s) return std::nullopt;
    segments.push_back(*s);
    extent.extend(bounding_box(p));
  }
  const double tolerance = kCoaxialTolerance * extent.diagonal().norm();
  // The reference: the longest axis segment (its direction is the best known), else the line
  // through the two farthest apart sphere centres.
  Line line;
  const AxisSegment* longest = nullptr;
  for (const AxisSegment& s : segments)
    if (s.axial && (!longest || (s.b - s.a).norm() > (longest->b - longest->a).norm()))
      longest = &s;
  if (longest) {
    line.origin = 0.5 * (longest->a + longest->b);
    line.direction = (longest->b - longest->a).normalized();
  } else {
    line.origin = segments.front().a;
    const AxisSegment* farthest = &segments.front();
    for (const AxisSegment& s : segments)
      if ((s.a - line.origin).norm() > (farthest->a - line.origin).norm()) farthest = &s;
    if ((farthest->a - line.origin).norm() > tolerance)
      line.direction = (farthest->a - line.origin).normalized();
  }
  for (const AxisSegment& s : segments)
    if (distance_to_line(line, s.a) > tolerance || distance_to_line(line, s.b) > tolerance)
      return std::nullopt;
  return line;
}

std::optional<SolidMoments> coaxial_union_moments(const std::vector<Primitive>& primitives) {
  std::optional<Line> axis = common_axis(primitives);
  if (!axis) return std::nullopt;
  // z from the middle of the union's extent along the axis: small numbers, no cancellation.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Primitive& p : primitives) {
    const RadiusProfile r = radius_profile(p, *axis);
    lo = std::min(lo, r.z0);
    hi = std::max(hi, r.z1);
  }
  axis->origin += 0.5 * (lo + hi) * axis->direction;
  std::vector<RadiusProfile> profiles;
  for (const Primitive& p : primitives) profiles.push_back(radius_profile(p, *axis));

  // Breakpoints: where members start and end and where two members' profiles cross.
  std::vector<double> breaks;
  for (const RadiusProfile& p : profiles) breaks.insert(breaks.end(), {p.z0, p.z1});
  for (size_t i = 0; i < profiles.size(); ++i)
    for (size_t j = i + 1; j < profiles.size(); ++j) {
      const double a = std::max(profiles[i].z0, profiles[j].z0);
      const double b = std::min(profiles[i].z1, profiles[j].z1);
      if (!(b > a)) continue;
      const double m = 0.5 * (a + b);
      const std::array<double, 3> fi = profiles[i].quadratic_about(m);
      const std::array<double, 3> fj = profiles[j].quadratic_about(m);
      crossings({fi[0] - fj[0], fi[1] - fj[1], fi[2] - fj[2]}, m, 0.5 * (b - a), breaks);
    }
  std::sort(breaks.begin(), breaks.end());

  // Per piece the union's profile is its widest member's; the disc at z has area pi r^2, its
  // own second moments pi r^4 / 2 about the axis and pi r^4 / 4 about a diameter.
  static constexpr std::array<double, 3> kNode = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static constexpr std::array<double, 3> kWeight = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double volume = 0.0, first = 0.0, axial = 0.0, transverse = 0.0;  // the last two about z = 0
  for (size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double a = breaks[k], b = breaks[k + 1];
    if (!(b > a)) continue;
    const double m = 0.5 * (a + b), half = 0.5 * (b - a);
    const RadiusProfile* widest = nullptr;
    double widest_r2 = -1.0;
    for (const RadiusProfile& p : profiles)
      if (p.z0 <= m && m <= p.z1 && p.squared_radius(m) > widest_r2) {
        widest = &p;
        widest_r2 = p.squared_radius(m);
      }
    if (!widest) continue;  // a gap between disjoint members
    for (int n = 0; n < 3; ++n) {
      const double z = m + half * kNode[n], w = half * kWeight[n];
      const double r2 = widest->squared_radius(z);
      volume += w * r2;
      first += w * r2 * z;
      axial += w * 0.5 * r2 * r2;
      transverse += w * (0.25 * r2 * r2 + r2 * z * z);
    }
  }
  if (!(volume > 0.0)) return std::nullopt;
  SolidMoments out;
  out.volume = M_PI * volume;
  const double z_bar = first / volume;
  out.centroid = axis->origin + z_bar * axis->direction;
  const double i_axial = M_PI * axial;
  const double i_transverse = M_PI * (transverse - volume * z_bar * z_bar);  // parallel axes
  const Vector3d& d = axis->direction;
  out.inertia = i_transverse * (Eigen::Matrix3d::Identity() - d * d.transpose()) +
                i_axial * d * d.transpose();
  return out;
}

}  // namespace primgrasp
