#include <Eigen/Geometry>
#include <primgrasp/perception/sphere_model.hpp>

namespace primgrasp::perception {

std::optional<SphereModel> sphere_from_pairs(const Eigen::Vector3d& p0, const Eigen::Vector3d& n0,
                                             const Eigen::Vector3d& p1, const Eigen::Vector3d& n1) {
  // Closest points of the lines p0 + s n0 and p1 + t n1 (thesis eq. 4.16: their gap).
  const Eigen::Vector3d w = p0 - p1;
  const double a = n0.dot(n0), b = n0.dot(n1), c = n1.dot(n1);
  const double d = n0.dot(w), e = n1.dot(w);
  const double denominator = a * c - b * b;
  if (!(denominator > 1e-6 * a * c)) return std::nullopt;  // parallel normals
  const double s = (b * e - c * d) / denominator;
  const double t = (a * e - b * d) / denominator;
  const Eigen::Vector3d q0 = p0 + s * n0;
  const Eigen::Vector3d q1 = p1 + t * n1;
  SphereModel sphere;
  sphere.center = 0.5 * (q0 + q1);
  sphere.radius = 0.5 * ((p0 - sphere.center).norm() + (p1 - sphere.center).norm());  // eq. 4.17
  if (!(sphere.radius > 0.0) || (q0 - q1).norm() > sphere.radius) return std::nullopt;
  return sphere;
}

Eigen::Vector3d surface_normal(const SphereModel& sphere, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v = p - sphere.center;
  const double norm = v.norm();
  return norm > 0.0 ? Eigen::Vector3d(v / norm) : Eigen::Vector3d::UnitZ();
}

}  // namespace primgrasp::perception
