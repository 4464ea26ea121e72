#pragma once
/// Closing the fingers on the object: every closing DOF from its current value towards its
/// upper limit, with the hand's coupling and breakaway, stepped by motion bounds.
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
};

struct CloseResult {
  HandState state;                 ///< final DOFs, joints and latches
  std::vector<Contact> contacts;   ///< with the object, one per touching link (region)
  std::vector<int> contact_links;  ///< link index of each contact
  bool touched_table = false;      ///< some link was stopped by the table
  int steps = 0;                   ///< closing steps taken (all DOFs)
};

/// Closes the fingers of the hand posed in `world` (its palm pose stays), starting from
/// `start`. A link moves at most its distance to the obstacles per step: its points move no
/// farther per unit of DOF than the lever arms from the joint axes bound. An inner link that
/// blocks latches its breakaway joint and the outer keeps closing; a blocked non-breakaway
/// link or the DOF's limit stops the finger. Spread (a DOF that does not close) is held.
/// `world` is left posed at the result.
CloseResult close_fingers(ContactWorld& world, const HandState& start,
                          const CloseRequest& request = {});

/// The contacts of the hand as posed in `world`: every link within `contact_band` of the
/// object, nearest points merged per link within `merge_radius`.
void collect_contacts(const ContactWorld& world, const CloseRequest& request,
                      std::vector<Contact>& contacts, std::vector<int>& contact_links);

}  // namespace primgrasp
