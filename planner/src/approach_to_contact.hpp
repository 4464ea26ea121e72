#pragma once
/// The approach of a grasp: the hand, fingers in their pre-grasp, moves along the palm's +z
/// by conservative advancement until it is within the contact band of the object.
#include <Eigen/Geometry>
#include <primgrasp/hands/hand_state.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <string>

namespace primgrasp {

/// Options of approach_to_contact. Lengths in metres.
struct ApproachRequest {
  double contact_band = 2e-4;  ///< contact when the hand is closer to the object than this, > 0
  double max_travel = 0.2;     ///< give up after moving this far along +z, > 0
  int max_steps = 1000;        ///< safety cap on advancement steps (never reached in practice)
  /// In [0, 1): the share of a link's distance beyond the band its queries may leave
  /// unresolved (DistanceTolerance::relative, exact below the band): steps use the lower
  /// bound. Contact is decided on exact distances whatever its value; 0: every query exact,
  /// the default: a face met head-on is then reached in one step (lower bounds take several).
  double distance_tolerance = 0.0;
};

struct ApproachResult {
  bool made_contact = false;  ///< the hand stopped in the contact band within max_travel
  /// Empty when the approach was carried out; else why it was refused: "start pose in
  /// collision: link 'palm' intersects the object", "hand touches the table: link ...".
  std::string rejected;
  Eigen::Isometry3d palm_pose = Eigen::Isometry3d::Identity();  ///< final, object frame
  double travel = 0.0;                                          ///< m moved along +z
  /// m, final distance of the hand to the object: exact in contact, else a lower bound
  /// (within ApproachRequest::distance_tolerance)
  double distance = 0.0;
  int touching_link = -1;    ///< the link nearest to the object at the end
  int steps = 0;             ///< advancement steps taken
  int distance_queries = 0;  ///< link-object distance queries made (distance_to_object)
};

/// Moves the hand from `T_object_palm_start` along its +z. Every step is the hand's current
/// distance to the nearest obstacle (object or table) minus half the band, so the hand can
/// never pass through anything and ends with 0 < d < contact_band. `world` is left posed at
/// the result. Throws InputError when request.distance_tolerance is outside [0, 1).
ApproachResult approach_to_contact(ContactWorld& world, const HandState& state,
                                   const Eigen::Isometry3d& T_object_palm_start,
                                   const ApproachRequest& request = {});

}  // namespace primgrasp
