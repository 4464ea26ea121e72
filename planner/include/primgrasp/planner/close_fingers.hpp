#pragma once
/// Closing the fingers on the object: every closing DOF from its current value towards its
/// closed end (HandDof::closing_sign: the upper limit for +1, the lower for -1), with the
/// hand's coupling and breakaway, stepped by motion bounds.
#include <optional>
#include <primgrasp/hands/hand_state.hpp>
#include <primgrasp/planner/contact.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <vector>

namespace primgrasp {

/// Options of close_fingers. Lengths in metres.
struct CloseRequest {
  double contact_band = 2e-4;    ///< a link is blocked (touches) when closer than this, > 0
  double merge_radius = 3e-3;    ///< contacts of one link closer than this are one contact
  std::optional<double> mu;      ///< friction of every contact; nullopt: the material table
  int max_steps_per_dof = 2000;  ///< safety cap on the steps of one DOF
  /// In [0, 1): the share of a link's distance beyond the band that the distance queries sizing
  /// the steps may leave unresolved (DistanceTolerance::relative, exact below the band): a
  /// step then uses a lower bound of the distance, a little shorter, from a query that prunes
  /// far more of the object's hierarchy. Blocking and contacts are decided on exact distances
  /// whatever its value; 0: every query exact.
  double distance_tolerance = 0.2;
  /// Ends the closing as soon as a link is stopped by the table (touched_table), with the
  /// DOFs after it left open and no contacts collected. Default false: every DOF closes. For
  /// a caller that counts a closing on the table as failed whatever it touches (robust
  /// scoring's perturbed samples): the rest of the closing could not change that.
  bool stop_at_table = false;
};

struct CloseResult {
  HandState state;                 ///< final DOFs, joints and latches
  std::vector<Contact> contacts;   ///< with the object, one per touching link (region)
  std::vector<int> contact_links;  ///< link index of each contact
  bool touched_table = false;      ///< some link was stopped by the table
  bool touched_obstacle = false;   ///< some link was stopped by the observed points
  int steps = 0;                   ///< closing steps taken (all DOFs)
  /// Link-object distance queries made (ContactWorld::distance_to_object, steps and contacts):
  /// what the closing costs, for benchmarks and tests of the step sizing.
  int distance_queries = 0;
};

/// What closing needs of a hand that does not depend on its configuration: per DOF the links
/// it moves, each with the DOF's joints between it and the root and their lever arms (m per
/// rad, a bound over every configuration). Immutable; build once per hand collision model and
/// pass it to every closing (execute_grasp builds one per call and reuses it over its
/// back-offs).
class ClosingChains {
 public:
  explicit ClosingChains(const HandCollisionModel& hand);

  /// One joint of a DOF in the chain of a link it moves.
  struct ChainJoint {
    int joint = -1;      ///< index into HandModel::joints()
    double lever = 0.0;  ///< m per rad (revolute) or 1 (prismatic): bound of its points' motion
  };
  /// A point of a link's geometry (link frame): the link lies in the convex hulls of its
  /// shapes' points, grown by their rounding (m).
  struct SupportPoint {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    double round = 0.0;
  };
  /// A link a DOF moves.
  struct MovedLink {
    int link = -1;  ///< index into HandModel::links()
    std::vector<ChainJoint>
        chain;  ///< the DOF's joints between the root and the link, distal first
    std::vector<SupportPoint> support;  ///< of its shapes (or its mesh's vertices)
  };
  /// The links DOF `dof` moves (links with collision geometry only).
  const std::vector<MovedLink>& moved_links(int dof) const {
    return per_dof_[static_cast<size_t>(dof)];
  }

 private:
  std::vector<std::vector<MovedLink>> per_dof_;
};

/// Closes the fingers of the hand posed in `world` (its palm pose stays), starting from
/// `start`. Every step is certified free of contact over its whole length (no point of a link
/// comes closer than half the band to the object or the table, so nothing thin is tunnelled
/// through) by the best of three bounds: the lever bound (a link moves at most its distance
/// per step, its points moving no farther per unit of DOF than the lever arms from the joint
/// axes bound); on an object that is one convex primitive, and on the table, the directional
/// bound (the link's support points against the obstacle's support plane, with a
/// second-order bound of their motion, and the same for a plane carried by the link against
/// the object's support points, turned about the link's joints); and a leap whose far end's
/// distances, with the lever bound from both ends, cover it (tried where a distance fell
/// slower than its bound allows). Steps therefore differ from GraspIt!'s fixed 0.01 rad ones, and a
/// link stops anywhere in the band, not at a fixed sampling point. An inner link that blocks
/// latches its breakaway joint and the outer keeps closing; a blocked non-breakaway link or the
/// DOF's limit stops the finger. Spread (a DOF that does not close) is held. `world` is left posed
/// at the result. Throws InputError when request.distance_tolerance is outside [0, 1).
CloseResult close_fingers(ContactWorld& world, const HandState& start,
                          const CloseRequest& request = {});
/// The same with the hand's chains built beforehand (`chains` of world.hand()): no
/// allocation per step, a few per call.
CloseResult close_fingers(ContactWorld& world, const HandState& start, const CloseRequest& request,
                          const ClosingChains& chains);

/// The contacts of the hand as posed in `world`: every link within `contact_band` of the
/// object, nearest points merged per link within `merge_radius`.
void collect_contacts(const ContactWorld& world, const CloseRequest& request,
                      std::vector<Contact>& contacts, std::vector<int>& contact_links);

}  // namespace primgrasp
