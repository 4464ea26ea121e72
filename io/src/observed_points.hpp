#pragma once
/// The observed points of a perceived cloud, as the planner's obstacle takes them: every
/// object cluster's points, each owned by the scene object perception made of its cluster.
/// Here, in primgrasp::io, because it joins perception and planner, which neither library may.
#include <memory>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <string>
#include <vector>

namespace primgrasp {

/// `result` of `cloud`, with `perceived` = perception::to_scene(result): the clusters' points,
/// owned by their scene object (-1: a cluster perception gave no primitive).
inline std::shared_ptr<const ObservedPoints> observed_points(
    const perception::Cloud& cloud, const perception::PerceptionResult& result,
    const perception::PerceivedScene& perceived) {
  std::vector<int> owner_of_cluster(result.objects.size(), -1);
  for (std::size_t o = 0; o < perceived.detected_object.size(); ++o)
    owner_of_cluster.at(perceived.detected_object[o]) = static_cast<int>(o);
  auto observed = std::make_shared<ObservedPoints>();
  for (std::size_t c = 0; c < result.objects.size(); ++c)
    for (int i : result.objects[c].indices) {
      const auto& p = cloud.points[static_cast<std::size_t>(i)];
      observed->points.emplace_back(p.x, p.y, p.z);
      observed->owner.push_back(owner_of_cluster[c]);
    }
  return observed;
}

}  // namespace primgrasp
