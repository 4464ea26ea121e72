#pragma once
// How high a posed hand stays above the table, for the tests that check a grasp keeps clear
// of it.
#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <vector>

#include "support/grasp_fixtures.hpp"

namespace primgrasp::testing {

/// Lowest signed height (m) of the hand's link geometry above the table plane (unit normal):
/// every mesh vertex and the shapes' surface points 2 mm apart.
inline double lowest_above_table(const Table& table, const HandModel& hand,
                                 const Eigen::Isometry3d& T_object_palm,
                                 const Eigen::VectorXd& joints) {
  const std::vector<Eigen::Isometry3d> T_palm_link = hand.link_poses(joints);
  double lowest = std::numeric_limits<double>::infinity();
  for (size_t l = 0; l < hand.links().size(); ++l) {
    const Eigen::Isometry3d T = T_object_palm * T_palm_link[l];
    for (const Eigen::Vector3d& v : hand.links()[l].mesh.vertices)
      lowest = std::min(lowest, table.normal.dot(T * v) + table.offset);
    for (const LinkShape& s : hand.links()[l].shapes)
      for (const Eigen::Vector3d& p : shape_surface_points(s, 2e-3))
        lowest = std::min(lowest, table.normal.dot(T * p) + table.offset);
  }
  return lowest;
}

}  // namespace primgrasp::testing
