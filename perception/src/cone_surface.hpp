#pragma once
/// A cone with its half-angle's cosine and sine computed once: the per-point loops of the
/// shape search (support counts, fit quality, the refinement's residuals) evaluate one cone on
/// thousands of points, and the trigonometry per point was most of their time.
#include <Eigen/Core>
#include <cmath>
#include <primgrasp/perception/cone_model.hpp>

namespace primgrasp::perception {

class ConeSurface {
 public:
  explicit ConeSurface(const ConeModel& cone)
      : apex_(cone.apex),
        axis_(cone.axis),
        cos_half_(std::cos(cone.half_angle)),
        sin_half_(std::sin(cone.half_angle)) {}

  /// As signed_distance(const ConeModel&, p).
  double signed_distance(const Eigen::Vector3d& p) const { return distance(meridian(p)); }

  /// As surface_normal(const ConeModel&, p).
  Eigen::Vector3d surface_normal(const Eigen::Vector3d& p) const { return normal(p, meridian(p)); }

  /// As supports(const ConeModel&, ...), the point's meridian computed once for both tests.
  bool supports(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double inlier_distance,
                double cos_alpha) const {
    const Meridian m = meridian(p);
    if (std::abs(distance(m)) >= inlier_distance) return false;
    return std::abs(normal(p, m).dot(n)) >= cos_alpha;
  }

 private:
  // The point in the cone's meridian coordinates: t along the axis, rho from it, and the
  // radial unit vector.
  struct Meridian {
    double t;
    double rho;
    Eigen::Vector3d radial;
  };

  Meridian meridian(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = p - apex_;
    Meridian m;
    m.t = v.dot(axis_);
    const Eigen::Vector3d r = v - m.t * axis_;
    m.rho = r.norm();
    m.radial = m.rho > 0.0 ? Eigen::Vector3d(r / m.rho) : axis_.unitOrthogonal();
    return m;
  }

  // In front of the apex along the generator (cos, sin) in (t, rho): the distance to the
  // generator line; behind it, to the apex.
  bool before_apex(const Meridian& m) const { return m.t * cos_half_ + m.rho * sin_half_ >= 0.0; }

  double distance(const Meridian& m) const {
    if (before_apex(m)) return m.rho * cos_half_ - m.t * sin_half_;
    return std::hypot(m.t, m.rho);
  }

  Eigen::Vector3d normal(const Eigen::Vector3d& p, const Meridian& m) const {
    if (before_apex(m)) return cos_half_ * m.radial - sin_half_ * axis_;
    const Eigen::Vector3d v = p - apex_;
    const double norm = v.norm();
    return norm > 0.0 ? Eigen::Vector3d(v / norm) : Eigen::Vector3d(-axis_);
  }

  Eigen::Vector3d apex_;
  Eigen::Vector3d axis_;
  double cos_half_;
  double sin_half_;
};

inline double signed_distance(const ConeSurface& cone, const Eigen::Vector3d& p) {
  return cone.signed_distance(p);
}
inline Eigen::Vector3d surface_normal(const ConeSurface& cone, const Eigen::Vector3d& p) {
  return cone.surface_normal(p);
}
inline bool supports(const ConeSurface& cone, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                     double inlier_distance, double cos_alpha) {
  return cone.supports(p, n, inlier_distance, cos_alpha);
}

/// The form of a model to evaluate on many points: the model itself, or for a cone its
/// ConeSurface.
template <typename Model>
const Model& surface_of(const Model& model) {
  return model;
}
inline ConeSurface surface_of(const ConeModel& cone) { return ConeSurface(cone); }

}  // namespace primgrasp::perception
