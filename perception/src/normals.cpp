#include "normals.hpp"

#include <pcl/features/normal_3d_omp.h>

#include "nanoflann_search.hpp"

namespace primgrasp::perception {

pcl::PointCloud<pcl::Normal> estimate_normals(const Cloud& points, int neighbours,
                                              const Eigen::Vector3d& viewpoint, int threads) {
  pcl::PointCloud<pcl::Normal> normals;
  if (points.empty()) return normals;
  auto input = std::make_shared<Cloud>(points);
  input->is_dense = true;  // callers pass finite points only: no per-point NaN checks
  auto tree = std::make_shared<NanoflannSearch>();
  pcl::NormalEstimationOMP<CloudPoint, pcl::Normal> estimation(static_cast<unsigned>(threads));
  estimation.setInputCloud(input);
  estimation.setSearchMethod(tree);
  estimation.setKSearch(std::min<int>(neighbours, static_cast<int>(points.size())));
  // thesis eq. 4.3: flip each normal to the viewpoint
  estimation.setViewPoint(static_cast<float>(viewpoint.x()), static_cast<float>(viewpoint.y()),
                          static_cast<float>(viewpoint.z()));
  estimation.compute(normals);
  return normals;
}

}  // namespace primgrasp::perception
