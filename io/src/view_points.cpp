#include <pcl/filters/voxel_grid.h>

#include <limits>
#include <primgrasp/io/view_points.hpp>

namespace primgrasp {

namespace {

/// The views' finite points above the table's noise band, in the world frame.
perception::Cloud registered_points(const std::vector<perception::View>& views,
                                    const std::optional<Table>& table, double noise_margin) {
  perception::Cloud world;
  for (const perception::View& view : views) {
    const Eigen::Isometry3f T = view.T_world_camera.cast<float>();
    for (const perception::CloudPoint& p : view.cloud.points) {
      const Eigen::Vector3f x = T * p.getVector3fMap();
      if (!x.allFinite()) continue;
      if (table && table->normal.dot(x.cast<double>()) + table->offset <= noise_margin) continue;
      world.points.emplace_back(x.x(), x.y(), x.z());
    }
  }
  world.width = static_cast<std::uint32_t>(world.points.size());
  world.height = 1;
  world.is_dense = true;
  return world;
}

/// The index of the scene object whose body is nearest `p` within `margin`, else -1.
int explaining_object(const Scene& scene, const Eigen::Vector3d& p, double margin) {
  int owner = -1;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const double d = signed_distance(scene.objects[o], p);
    if (d <= margin && d < nearest) nearest = d, owner = static_cast<int>(o);
  }
  return owner;
}

}  // namespace

std::shared_ptr<const ObservedPoints> observed_points_of_views(
    const std::vector<perception::View>& views, const Scene& scene,
    const ObstacleRequest& request) {
  validate(request);
  const perception::Cloud world = registered_points(views, scene.table, request.noise_margin);
  // Overlapping views see the same surface many times over; the octree holds one voxel per
  // resolution, so points closer than half of it add nothing but signed_distance calls.
  perception::Cloud thinned;
  if (!world.empty()) {
    pcl::VoxelGrid<perception::CloudPoint> grid;
    const float leaf = static_cast<float>(0.5 * request.resolution);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(world.makeShared());
    grid.filter(thinned);
  }
  auto observed = std::make_shared<ObservedPoints>();
  for (const perception::CloudPoint& p : thinned.points) {
    const Eigen::Vector3d x(p.x, p.y, p.z);
    observed->points.push_back(x);
    observed->owner.push_back(explaining_object(scene, x, request.noise_margin));
  }
  return observed;
}

}  // namespace primgrasp
