#include <Eigen/Geometry>
#include <primgrasp/perception/cylinder_model.hpp>

namespace primgrasp::perception {

std::optional<CylinderModel> cylinder_from_pairs(const Eigen::Vector3d& p0,
                                                 const Eigen::Vector3d& n0,
                                                 const Eigen::Vector3d& p1,
                                                 const Eigen::Vector3d& n1) {
  const Eigen::Vector3d cross = n0.cross(n1);  // thesis eq. 4.10
  const double norm = cross.norm();
  if (!(norm > 1e-3 * n0.norm() * n1.norm())) return std::nullopt;  // parallel normals
  CylinderModel cylinder;
  cylinder.axis = cross / norm;
  // Project both normal lines along the axis onto the plane through p0 normal to it; there
  // they meet on the axis (eq. 4.11-4.12). Least squares in the plane: s n0' - t n1' = p1' - p0.
  const Eigen::Vector3d& a = cylinder.axis;
  const Eigen::Vector3d m0 = n0 - n0.dot(a) * a;
  const Eigen::Vector3d m1 = n1 - n1.dot(a) * a;
  const Eigen::Vector3d q1 = p1 - (p1 - p0).dot(a) * a;
  const Eigen::Vector3d r = q1 - p0;
  const double aa = m0.dot(m0), bb = m0.dot(m1), cc = m1.dot(m1);
  const double denominator = aa * cc - bb * bb;
  if (!(denominator > 1e-9)) return std::nullopt;
  const double s = (cc * m0.dot(r) - bb * m1.dot(r)) / denominator;
  cylinder.point = p0 + s * m0;
  cylinder.radius = 0.5 * (axis_distance(cylinder, p0) + axis_distance(cylinder, p1));  // 4.13
  if (!(cylinder.radius > 0.0)) return std::nullopt;
  return cylinder;
}

Eigen::Vector3d surface_normal(const CylinderModel& cylinder, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v = p - cylinder.point;
  const Eigen::Vector3d radial = v - v.dot(cylinder.axis) * cylinder.axis;
  const double norm = radial.norm();
  if (norm > 0.0) return radial / norm;
  return cylinder.axis.unitOrthogonal();
}

}  // namespace primgrasp::perception
