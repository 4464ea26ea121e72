#include <primgrasp/perception/plane_model.hpp>

namespace primgrasp::perception {

std::optional<PlaneModel> plane_from_points(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                            const Eigen::Vector3d& p2) {
  // thesis eq. 4.14: normal = (p1 - p0) x (p2 - p0)
  const Eigen::Vector3d e1 = p1 - p0;
  const Eigen::Vector3d e2 = p2 - p0;
  const Eigen::Vector3d cross = e1.cross(e2);
  const double norm = cross.norm();
  // Collinear (or coincident) points: the cross product is tiny against the edge lengths.
  if (!(norm > 1e-9 * e1.norm() * e2.norm()) || norm == 0.0) return std::nullopt;
  PlaneModel plane;
  plane.normal = cross / norm;
  plane.offset = -plane.normal.dot(p0);  // thesis eq. 4.15
  return plane;
}

}  // namespace primgrasp::perception
