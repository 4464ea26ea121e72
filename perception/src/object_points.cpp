#include "object_points.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/surface/convex_hull.h>

namespace primgrasp::perception {

std::vector<int> points_above_table(const Cloud& cloud, const std::vector<int>& valid,
                                    const TableDetection& table, double min_height,
                                    double max_height) {
  std::vector<int> above;
  if (!table.found || table.hull_samples.size() < 3) return above;
  const Eigen::Vector3d n = table.plane.normal;
  const double d = table.plane.offset;
  // The table samples projected on the plane, then their 2-D convex hull (qhull via PCL).
  auto projected = std::make_shared<Cloud>();
  projected->reserve(table.hull_samples.size());
  for (int index : table.hull_samples) {
    const Eigen::Vector3d p =
        cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>();
    const Eigen::Vector3d q = p - (n.dot(p) + d) * n;
    projected->push_back(CloudPoint(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                    static_cast<float>(q.z())));
  }
  auto hull = std::make_shared<Cloud>();
  pcl::ConvexHull<CloudPoint> convex_hull;
  convex_hull.setInputCloud(projected);
  convex_hull.setDimension(2);
  convex_hull.reconstruct(*hull);
  if (hull->size() < 3) return above;

  // Only points in the height band go to the prism test (cheap pre-filter on the plane
  // distance, so the polygon test runs on few points).
  auto candidates = std::make_shared<pcl::Indices>();
  for (int index : valid) {
    const double height =
        n.dot(cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>()) + d;
    if (height >= min_height && height <= max_height) candidates->push_back(index);
  }
  if (candidates->empty()) return above;
  auto input = std::shared_ptr<const Cloud>(&cloud, [](const Cloud*) {});  // not owned
  pcl::ExtractPolygonalPrismData<CloudPoint> prism;
  prism.setInputCloud(input);
  prism.setIndices(candidates);
  prism.setInputPlanarHull(hull);
  // PCL orients the hull's plane by the viewpoint; heights are then signed towards the camera
  // side. Put the viewpoint far along +n so the sign agrees with ours.
  const Eigen::Vector3d far_side = table.T_camera_table.translation() + 1e3 * n;
  prism.setViewPoint(static_cast<float>(far_side.x()), static_cast<float>(far_side.y()),
                     static_cast<float>(far_side.z()));
  prism.setHeightLimits(min_height, max_height);
  pcl::PointIndices inside;
  prism.segment(inside);
  above.assign(inside.indices.begin(), inside.indices.end());
  std::sort(above.begin(), above.end());
  return above;
}

}  // namespace primgrasp::perception
