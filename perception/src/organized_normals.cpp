#include "organized_normals.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace primgrasp::perception {

std::vector<Eigen::Vector3d> organized_normals(const Cloud& cloud, const std::vector<int>& pixels,
                                               const Eigen::Vector3d& viewpoint,
                                               const OrganizedNormalOptions& options) {
  const Eigen::Vector3d none = Eigen::Vector3d::Constant(std::nan(""));
  std::vector<Eigen::Vector3d> normals(pixels.size(), none);
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const double max_squared = options.max_distance * options.max_distance;
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const int index = pixels[k];
    const auto& centre = cloud.points[static_cast<std::size_t>(index)];
    if (!std::isfinite(centre.x) || !std::isfinite(centre.y) || !std::isfinite(centre.z)) continue;
    const Eigen::Vector3d c = centre.getVector3fMap().cast<double>();
    const int u = index % width, v = index / width;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int count = 0;
    for (int dv = -options.half_window; dv <= options.half_window; ++dv) {
      const int row = v + dv;
      if (row < 0 || row >= height) continue;
      for (int du = -options.half_window; du <= options.half_window; ++du) {
        const int col = u + du;
        if (col < 0 || col >= width) continue;
        const auto& point = cloud.points[static_cast<std::size_t>(row * width + col)];
        if (!std::isfinite(point.z)) continue;
        // Relative to the centre: the covariance then loses no precision to large coordinates.
        const Eigen::Vector3d d = point.getVector3fMap().cast<double>() - c;
        if (d.squaredNorm() > max_squared) continue;
        sum += d;
        outer += d * d.transpose();
        ++count;
      }
    }
    if (count < options.min_neighbours) continue;
    const Eigen::Vector3d mean = sum / count;
    const Eigen::Matrix3d covariance = outer / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);
    Eigen::Vector3d n = solver.eigenvectors().col(0);  // smallest eigenvalue: the normal
    const double length = n.norm();
    if (!(length > 0.0) || !n.allFinite()) continue;
    n /= length;
    if (n.dot(viewpoint - c) < 0.0) n = -n;  // thesis eq. 4.3
    normals[k] = n;
  }
  return normals;
}

}  // namespace primgrasp::perception
