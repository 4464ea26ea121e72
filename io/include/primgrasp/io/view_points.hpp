#pragma once
/// The observed points of a sequence of views (`plan --views`), as the planner's obstacle takes
/// them: the views' clouds registered into the world frame by their camera poses, as the
/// particle filter weighs them, each owned by the tracked object whose body explains it.
#include <memory>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/view_manifest.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <vector>

namespace primgrasp {

/// Every view's finite points moved into the world frame (T_world_camera), thinned to one per
/// cell of half request.resolution (pcl::VoxelGrid: the octree keeps no more), without the
/// table's points (within request.noise_margin of scene.table, or below it: the table is an
/// obstacle of its own). A point within request.noise_margin of a scene object's body
/// (signed_distance; the nearest when several) is owned by it, else by none (-1), so each
/// object's plan avoids the other objects' points and whatever no primitive explains.
/// `scene`: the tracked objects in the world frame (perception::to_scene). Throws InputError as
/// validate(request) does.
std::shared_ptr<const ObservedPoints> observed_points_of_views(
    const std::vector<perception::View>& views, const Scene& scene,
    const ObstacleRequest& request = {});

}  // namespace primgrasp
