#pragma once
/// Grasp wrench space (L1, design.md section 5): friction cones as edges, wrenches about the
/// centre of mass scaled by 1/max radius, the 6-D convex hull through re-entrant qhull.
#include <Eigen/Core>
#include <primgrasp/planner/contact.hpp>
#include <vector>

namespace primgrasp {

/// Options of the quality computation.
struct WrenchSpaceRequest {
  int cone_edges = 8;  ///< edges of each linearised friction cone (>= 3)
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< object frame
  double max_radius = 1.0;  ///< torque scale rho (m), > 0: torque = (p - c) x f / rho
};

struct GraspQuality {
  bool force_closure = false;  ///< origin strictly inside the hull
  double epsilon = 0.0;        ///< distance from the origin to the nearest facet; 0 without FC
  double volume = 0.0;         ///< hull volume; 0 when there is no full-dimensional hull
  /// Unit outward normal of the nearest facet (for checks); zero when there is no hull.
  Eigen::Matrix<double, 6, 1> nearest_facet_normal = Eigen::Matrix<double, 6, 1>::Zero();
};

/// The 6-D wrenches of the cone edges of all contacts (unit normal force), in columns.
Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const std::vector<Contact>& contacts,
                                                          const WrenchSpaceRequest& request);

/// Quality of a grasp. Degenerate input (no contacts, fewer than 7 wrenches, a flat set)
/// gives force_closure = false, epsilon = 0 and no output from qhull. Thread-safe.
GraspQuality grasp_quality(const std::vector<Contact>& contacts,
                           const WrenchSpaceRequest& request = {});

}  // namespace primgrasp
