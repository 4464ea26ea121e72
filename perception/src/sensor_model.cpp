#include <cmath>
#include <primgrasp/objects/overloaded.hpp>
#include <primgrasp/perception/cone_model.hpp>
#include <primgrasp/perception/sensor_model.hpp>

namespace primgrasp::perception {

namespace {

// |cos| of the angle between a surface direction (any length > 0) and the unit normal n.
inline bool normal_agrees(const Eigen::Vector3d& surface, double surface_norm,
                          const Eigen::Vector3d& n, double cos_alpha) {
  return std::abs(surface.dot(n)) >= cos_alpha * surface_norm;
}

// One support test per type, set up once per particle and run per point: the point's
// |distance| to the surface when it supports the particle, else -1.
struct SphereTest {
  Sphere s;
  double operator()(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double eps,
                    double cos_alpha) const {
    const Eigen::Vector3d v = p - s.center;
    const double rho = v.norm();  // thesis eq. 4.53-4.54
    const double d = std::abs(rho - s.radius);
    return d < eps && rho > 0.0 && normal_agrees(v, rho, n, cos_alpha) ? d : -1.0;
  }
};

struct CylinderTest {
  Cylinder c;
  double operator()(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double eps,
                    double cos_alpha) const {
    const Eigen::Vector3d v = p - c.center;
    const double t = v.dot(c.axis);  // thesis eq. 4.42-4.43: projection on the axis
    if (std::abs(t) > 0.5 * c.height) return -1.0;
    const Eigen::Vector3d radial = v - t * c.axis;  // eq. 4.50
    const double rho = radial.norm();
    const double d = std::abs(rho - c.radius);                                           // eq. 4.49
    return d < eps && rho > 0.0 && normal_agrees(radial, rho, n, cos_alpha) ? d : -1.0;  // 4.51
  }
};

struct ConeTest {
  Cone c;
  ConeModel model;
  double operator()(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double eps,
                    double cos_alpha) const {
    const double t = (p - c.apex).dot(c.axis);
    if (t < c.offset || t > c.offset + c.height) return -1.0;
    const double d = std::abs(signed_distance(model, p));  // eq. 4.45
    if (d >= eps) return -1.0;
    return normal_agrees(surface_normal(model, p), 1.0, n, cos_alpha) ? d : -1.0;  // 4.46-4.47
  }
};

struct PlaneTest {
  PlanePatch patch;
  Eigen::Vector3d y_axis;
  double operator()(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double eps,
                    double cos_alpha) const {
    const Eigen::Vector3d v = p - patch.center;
    const double d = std::abs(v.dot(patch.normal));  // eq. 4.52
    if (d >= eps) return -1.0;
    if (std::abs(v.dot(patch.x_axis)) > 0.5 * patch.width) return -1.0;
    if (std::abs(v.dot(y_axis)) > 0.5 * patch.height) return -1.0;
    return normal_agrees(patch.normal, 1.0, n, cos_alpha) ? d : -1.0;
  }
};

struct BoxTest {
  Primitive box;
  double operator()(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double eps,
                    double cos_alpha) const {
    const double d = std::abs(signed_distance(box, p));
    if (d >= eps) return -1.0;
    return normal_agrees(outward_normal(box, p), 1.0, n, cos_alpha) ? d : -1.0;
  }
};

// Calls f(test) with the test of the particle's type.
template <typename F>
auto with_test(const Primitive& particle, F&& f) {
  return std::visit(Overloaded{[&](const Sphere& s) { return f(SphereTest{s}); },
                               [&](const Cylinder& c) { return f(CylinderTest{c}); },
                               [&](const Cone& c) {
                                 return f(ConeTest{c, ConeModel{c.apex, c.axis, c.half_angle}});
                               },
                               [&](const PlanePatch& pl) {
                                 return f(PlaneTest{pl, pl.normal.cross(pl.x_axis)});
                               },
                               [&](const Box& b) { return f(BoxTest{Primitive(b)}); }},
                    particle);
}

template <typename Test, typename Visit>
void for_each_support(const Test& test, const Eigen::AlignedBox3d& bounds,
                      const OrientedPoints& view, const std::vector<int>& candidates,
                      const SupportThresholds& thresholds, Visit&& visit) {
  const double cos_alpha = std::cos(thresholds.alpha);
  for (int index : candidates) {
    const auto i = static_cast<std::size_t>(index);
    const Eigen::Vector3d& p = view.points[i];
    if (!bounds.contains(p)) continue;
    const Eigen::Vector3d& n = view.normals[i];
    if (!std::isfinite(n.x())) continue;  // no normal: cannot support (thesis 4.3.2)
    const double d = test(p, n, thresholds.inlier_distance, cos_alpha);
    if (d >= 0.0) visit(index, d);
  }
}

}  // namespace

// A cone's supporting point between its caps can lie inlier_distance / cos(half-angle) off its
// surface radially (inlier_distance is measured across the slant).
Eigen::AlignedBox3d support_bounds(const Primitive& particle, double inlier_distance) {
  Eigen::AlignedBox3d bounds = bounding_box(particle);
  double margin = inlier_distance;
  if (const auto* cone = std::get_if<Cone>(&particle)) margin /= std::cos(cone->half_angle);
  bounds.min().array() -= margin;
  bounds.max().array() += margin;
  return bounds;
}

bool supports_particle(const Primitive& particle, const Eigen::Vector3d& p,
                       const Eigen::Vector3d& n, double inlier_distance, double cos_alpha) {
  if (!n.allFinite()) return false;
  return with_test(particle,
                   [&](const auto& test) { return test(p, n, inlier_distance, cos_alpha) >= 0.0; });
}

int count_support(const Primitive& particle, const OrientedPoints& view,
                  const std::vector<int>& candidates, const SupportThresholds& thresholds) {
  const Eigen::AlignedBox3d bounds = support_bounds(particle, thresholds.inlier_distance);
  return with_test(particle, [&](const auto& test) {
    int count = 0;
    for_each_support(test, bounds, view, candidates, thresholds, [&](int, double) { ++count; });
    return count;
  });
}

double support_score(const Primitive& particle, const OrientedPoints& view,
                     const std::vector<int>& candidates, const SupportThresholds& thresholds,
                     SupportKernel kernel) {
  const Eigen::AlignedBox3d bounds = support_bounds(particle, thresholds.inlier_distance);
  const double inverse_square = 1.0 / (thresholds.inlier_distance * thresholds.inlier_distance);
  return with_test(particle, [&](const auto& test) {
    double score = 0.0;
    for_each_support(test, bounds, view, candidates, thresholds, [&](int, double d) {
      score += kernel == SupportKernel::Count ? 1.0 : 1.0 - d * d * inverse_square;
    });
    return score;
  });
}

std::vector<int> supporting_indices(const Primitive& particle, const OrientedPoints& view,
                                    const std::vector<int>& candidates,
                                    const SupportThresholds& thresholds) {
  const Eigen::AlignedBox3d bounds = support_bounds(particle, thresholds.inlier_distance);
  std::vector<int> indices;
  with_test(particle, [&](const auto& test) {
    for_each_support(test, bounds, view, candidates, thresholds,
                     [&](int index, double) { indices.push_back(index); });
    return 0;
  });
  return indices;
}

}  // namespace primgrasp::perception
