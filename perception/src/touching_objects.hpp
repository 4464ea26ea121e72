#pragma once
/// Objects that touch or stand closer than the clustering distance share one Euclidean cluster;
/// this step cuts each cluster into its physical objects where their surfaces meet in a concave
/// edge (supervoxels + LCCP). A cluster that is one object stays whole (the thesis's path).
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/perception/perception_request.hpp>
#include <vector>

namespace primgrasp::perception {

/// The objects of `clusters` (cloud indices, each ascending): every cluster's LCCP pieces of at
/// least request.split_min_fraction of it and request.min_cluster_size points become objects,
/// the other pieces' points join the large piece with the nearest centroid; a cluster with one
/// large piece is kept as it is. Two pieces whose side points lie on one upright circle (a can
/// that sensor noise creased) or whose points lie on one sphere (a bowl) are one object again.
/// Then an object on top of another (its points above a horizontal face of the lower one, seen
/// from above) is cut from it at the face, unless the whole is one sphere (a ball's dome). Last,
/// objects of different clusters that stand in one place over one height range and are one such
/// round body (the inside and the outside of a pot) are joined. Objects ascending, largest first.
std::vector<std::vector<int>> split_touching_objects(const Cloud& cloud, const Table& table,
                                                     std::vector<std::vector<int>> clusters,
                                                     const PerceptionRequest& request);

/// The split by the primitives: an object holding two or more parallel cylinders side by side
/// (their axes further apart than 0.8 times the sum of their radii: two cans, not a can and its
/// rim) is one object per cylinder; each point goes to the cylinder whose surface is nearest,
/// each other primitive to the object holding most of its inliers. `objects` stays largest
/// first.
void split_side_by_side_cylinders(const Cloud& cloud, std::vector<DetectedObject>& objects);

}  // namespace primgrasp::perception
