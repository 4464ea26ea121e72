#include "shape_refinement.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

#include "cone_surface.hpp"

namespace primgrasp::perception {

namespace {

// At most this many points enter the least squares (an even stride over the inliers): the
// fit does not get better from more points of one surface, only slower.
constexpr std::size_t kMaxRefinePoints = 3000;

// Two unit vectors completing `axis` to an orthonormal frame.
void tangent_basis(const Eigen::Vector3d& axis, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  u = axis.unitOrthogonal();
  v = axis.cross(u);
}

// Each type's update by a small parameter step (a local parametrisation: axes stay unit).
SphereModel step(const SphereModel& m, const Eigen::VectorXd& d) {
  return {m.center + d.head<3>(), m.radius + d(3)};
}

CylinderModel step(const CylinderModel& m, const Eigen::VectorXd& d) {
  Eigen::Vector3d u, v;
  tangent_basis(m.axis, u, v);
  CylinderModel out;
  out.axis = (m.axis + d(0) * u + d(1) * v).normalized();
  out.point = m.point + d(2) * u + d(3) * v;
  out.radius = m.radius + d(4);
  return out;
}

ConeModel step(const ConeModel& m, const Eigen::VectorXd& d) {
  Eigen::Vector3d u, v;
  tangent_basis(m.axis, u, v);
  ConeModel out;
  out.axis = (m.axis + d(0) * u + d(1) * v).normalized();
  out.apex = m.apex + d.segment<3>(2);
  out.half_angle = m.half_angle + d(5);
  return out;
}

constexpr int parameters(const SphereModel&) { return 4; }
constexpr int parameters(const CylinderModel&) { return 5; }
constexpr int parameters(const ConeModel&) { return 6; }

template <typename Model>
Eigen::VectorXd residuals(const Model& model, const std::vector<Eigen::Vector3d>& points) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(points.size()));
  const auto& surface = surface_of(model);
  for (std::size_t i = 0; i < points.size(); ++i) {
    r(static_cast<Eigen::Index>(i)) = signed_distance(surface, points[i]);
  }
  return r;
}

// Levenberg-Marquardt with a forward-difference Jacobian on the geometric distances.
template <typename Model>
Model levenberg_marquardt(Model model, const std::vector<Eigen::Vector3d>& points,
                          int max_iterations) {
  const int n = parameters(model);
  if (static_cast<int>(points.size()) <= n) return model;
  Eigen::VectorXd r = residuals(model, points);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  const double h = 1e-7;
  Eigen::MatrixXd J(r.size(), n);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
      d(k) = h;
      J.col(k) = (residuals(step(model, d), points) - r) / h;
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd Jtr = J.transpose() * r;
    bool improved = false;
    while (lambda < 1e10) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += lambda * (JtJ.diagonal().array() + 1e-12).matrix();
      const Eigen::VectorXd delta = A.ldlt().solve(-Jtr);
      const Model trial = step(model, delta);
      const Eigen::VectorXd trial_r = residuals(trial, points);
      const double trial_cost = trial_r.squaredNorm();
      if (std::isfinite(trial_cost) && trial_cost < cost) {
        const double gain = (cost - trial_cost) / cost;
        model = trial;
        r = trial_r;
        cost = trial_cost;
        lambda = std::max(1e-9, lambda * 0.3);
        improved = gain > 1e-10;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
  }
  return model;
}

PlaneModel fit_plane(const PlaneModel& initial, const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return initial;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d normal = solver.eigenvectors().col(0);
  if (normal.dot(initial.normal) < 0.0) normal = -normal;
  return {normal, -normal.dot(mean)};
}

// The axis point nearest to the points' centroid: keeps the parametrisation well conditioned.
CylinderModel recentre(CylinderModel m, const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  m.point += (mean - m.point).dot(m.axis) * m.axis;
  return m;
}

}  // namespace

ShapeModel refine_shape(const ShapeModel& initial, const std::vector<Eigen::Vector3d>& points,
                        int max_iterations) {
  std::vector<Eigen::Vector3d> used;
  if (points.size() > kMaxRefinePoints) {
    const double stride = static_cast<double>(points.size()) / kMaxRefinePoints;
    for (std::size_t i = 0; i < kMaxRefinePoints; ++i) {
      used.push_back(points[static_cast<std::size_t>(i * stride)]);
    }
  } else {
    used = points;
  }
  if (used.empty()) return initial;
  if (const auto* plane = std::get_if<PlaneModel>(&initial)) return fit_plane(*plane, used);
  if (const auto* sphere = std::get_if<SphereModel>(&initial)) {
    return levenberg_marquardt(*sphere, used, max_iterations);
  }
  if (const auto* cylinder = std::get_if<CylinderModel>(&initial)) {
    return recentre(levenberg_marquardt(recentre(*cylinder, used), used, max_iterations), used);
  }
  return levenberg_marquardt(std::get<ConeModel>(initial), used, max_iterations);
}

}  // namespace primgrasp::perception
