#pragma once
/// A box from two or three mutually perpendicular plane patches of one object (docs/design.md 3.8,
/// the thesis's future work): a carton is a box, not a set of loose faces.
#include <optional>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <vector>

namespace primgrasp::perception {

/// A box whose faces contain `faces` (at least two perpendicular within `angle_tolerance` rad),
/// its extent that of `points` (the faces' inliers) along the face normals; a box standing on
/// `table` reaches down to it when its lower face is within `max_table_gap` m. nullopt when
/// no two faces are perpendicular.
std::optional<Box> box_from_planes(const std::vector<PlanePatch>& faces,
                                   const std::vector<Eigen::Vector3d>& points,
                                   double angle_tolerance, const std::optional<Table>& table,
                                   double max_table_gap);

}  // namespace primgrasp::perception
