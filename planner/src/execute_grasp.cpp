#include <algorithm>
#include <cctype>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <sstream>

#include "approach_to_contact.hpp"

namespace primgrasp {

namespace {

void check_positive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0))
    throw InputError(std::string("GraspRequest.") + field + ": must be finite and positive, got " +
                     format_number(value));
}

void validate(const GraspRequest& request, const HandModel& hand) {
  check_positive(request.contact_band, "contact_band");
  check_positive(request.max_travel, "max_travel");
  check_positive(request.backoff_step, "backoff_step");
  if (!(std::isfinite(request.merge_radius) && request.merge_radius >= 0.0))
    throw InputError("GraspRequest.merge_radius: must be finite and >= 0, got " +
                     format_number(request.merge_radius));
  if (request.max_backoffs < 0)
    throw InputError("GraspRequest.max_backoffs: must be >= 0, got " +
                     std::to_string(request.max_backoffs));
  if (request.cone_edges < 3)
    throw InputError("GraspRequest.cone_edges: must be >= 3, got " +
                     std::to_string(request.cone_edges));
  if (request.mu) check_positive(*request.mu, "mu");
  const Eigen::Matrix4d& m = request.start_pose.matrix();
  if (!m.allFinite()) throw InputError("GraspRequest.start_pose: must be finite");
  const Eigen::Matrix3d R = request.start_pose.linear();
  if (!(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0.0)
    throw InputError("GraspRequest.start_pose: rotation must be orthonormal and right-handed");
  if (request.pregrasp_dofs &&
      request.pregrasp_dofs->size() != static_cast<Eigen::Index>(hand.dofs().size()))
    throw InputError("GraspRequest.pregrasp_dofs: must have " + std::to_string(hand.dofs().size()) +
                     " values (the hand's DOFs), got " +
                     std::to_string(request.pregrasp_dofs->size()));
  if (request.pregrasp_dofs && !request.pregrasp_dofs->allFinite())
    throw InputError("GraspRequest.pregrasp_dofs: must be finite");
  if (request.table) {
    if (!request.table->normal.allFinite() || request.table->normal.norm() < 1e-9 ||
        !std::isfinite(request.table->offset))
      throw InputError("GraspRequest.table: normal must be finite and non-zero, offset finite");
  }
}

/// GraspIt!'s Barrett test in grasp_tester.cpp: the hand's name starts with "Barrett" (any
/// case here: the shipped description is "barrett_bh8_282").
bool is_barrett(const HandModel& hand) {
  const std::string prefix = "barrett";
  const std::string& name = hand.name();
  if (name.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(name[i])) != prefix[i]) return false;
  return true;
}

/// How many closing DOFs ended at their closed end (the upper limit for closing_sign +1, the
/// lower for -1): fingers that closed all the way without meeting anything.
int dofs_at_closed_limit(const HandModel& hand, const HandState& state) {
  const Eigen::VectorXd dofs = state.dofs();
  int closed = 0;
  for (std::size_t d = 0; d < hand.dofs().size(); ++d) {
    const HandDof& dof = hand.dofs()[d];
    if (!dof.closes()) continue;
    const double value = dofs[static_cast<Eigen::Index>(d)];
    const double end = dof.closing_sign > 0 ? dof.upper : dof.lower;
    if (std::abs(value - end) <= 1e-9) ++closed;
  }
  return closed;
}

}  // namespace

bool backoff_exhausted(const HandModel& hand, const CloseResult& closed) {
  if (!closed.contacts.empty()) return false;
  // The Barrett: only when at least 2 of its 3 fingers closed to their limit; a closing that
  // touches nothing with fingers stopped short (by the table or the observed points) may still
  // reach the object from further back.
  if (is_barrett(hand)) return dofs_at_closed_limit(hand, closed.state) >= 2;
  return true;
}

CloseRequest close_request_for(const GraspRequest& request) {
  CloseRequest close;
  close.contact_band = request.contact_band;
  close.merge_radius = request.merge_radius;
  close.mu = request.mu;
  return close;
}

WrenchSpaceRequest quality_request_for(const GraspObject& object, const GraspRequest& request) {
  WrenchSpaceRequest quality;
  quality.cone_edges = request.cone_edges;
  quality.compute_volume = request.compute_volume;
  quality.compute_epsilon = request.compute_epsilon;
  quality.center_of_mass = object.mass_properties().center_of_mass;
  quality.max_radius = object.mass_properties().max_radius;
  return quality;
}

GraspOutcome execute_grasp(const GraspObject& object, const HandCollisionModel& collision,
                           const GraspRequest& request) {
  return execute_grasp(object, collision, ClosingChains(collision), request);
}

GraspOutcome execute_grasp(const GraspObject& object, const HandCollisionModel& collision,
                           const ClosingChains& chains, const GraspRequest& request) {
  const HandModel& hand = collision.hand();
  validate(request, hand);
  GraspOutcome outcome;
  const Eigen::VectorXd open =
      request.pregrasp_dofs ? *request.pregrasp_dofs : hand.pregrasp(request.pregrasp).dofs;
  const HandState open_state = hand.state_at(open);
  outcome.final_state = open_state;
  outcome.palm_pose = request.start_pose;

  ContactWorld world(object, collision, request.table, request.obstacles.get());
  ApproachRequest approach_request;
  approach_request.contact_band = request.contact_band;
  approach_request.max_travel = request.max_travel;
  const ApproachResult approach =
      approach_to_contact(world, open_state, request.start_pose, approach_request);
  outcome.travel = approach.travel;
  outcome.palm_pose = approach.palm_pose;
  if (!approach.rejected.empty()) {
    outcome.rejected = approach.rejected;
  } else if (approach.made_contact) {
    outcome.made_contact = true;
    const CloseRequest close_request = close_request_for(request);
    WrenchSpaceRequest quality_request = quality_request_for(object, request);
    const Eigen::Vector3d z = approach.palm_pose.linear().col(2);

    for (int backoff = 0; backoff <= request.max_backoffs; ++backoff) {
      // Backing off stays on the approach path, which conservative advancement proved free.
      const double back = backoff * request.backoff_step;
      if (backoff > 0 && back > approach.travel + 1e-12) break;
      Eigen::Isometry3d pose = approach.palm_pose;
      pose.translation() -= back * z;
      world.set_palm_pose(pose);  // close_fingers poses the links at open_state
      const CloseResult closed = close_fingers(world, open_state, close_request, chains);
      // After the first closing only a force-closure grasp can be reported: skip the hull of
      // the others (the origin outside it is found without qhull).
      quality_request.skip_hull_without_force_closure = backoff > 0;
      const GraspQuality quality = grasp_quality(closed.contacts, quality_request);
      ++outcome.closings;
      if (backoff == 0 || quality.force_closure) {
        outcome.final_state = closed.state;
        outcome.palm_pose = pose;
        outcome.contacts = closed.contacts;
        outcome.contact_links = closed.contact_links;
        outcome.quality = quality;
        outcome.backoffs = backoff;
        outcome.touched_table = closed.touched_table;
        outcome.touched_obstacle = closed.touched_obstacle;
      }
      if (quality.force_closure) break;
      // GraspIt!'s stop rule (grasp_tester.cpp iteration()): further back the fingers only
      // close on air. Its other stop, the hand colliding after a back-off, cannot happen
      // here: every back-off pose lies on the approach path that conservative advancement
      // proved free for the same open hand.
      if (backoff > 0 && backoff_exhausted(hand, closed)) break;
    }
  }
  outcome.dofs = outcome.final_state.dofs();
  outcome.joints = outcome.final_state.joints();
  if (world.has_obstacles()) {
    world.set_configuration(outcome.palm_pose, outcome.final_state);
    outcome.clearance = world.obstacle_clearance();
  }
  return outcome;
}

GraspOutcome execute_grasp(const GraspObject& object, const HandModel& hand,
                           const GraspRequest& request) {
  return execute_grasp(object, HandCollisionModel(hand), request);
}

GraspOutcome execute_grasp(const Object& object, const HandModel& hand,
                           const GraspRequest& request) {
  return execute_grasp(GraspObject(object), HandCollisionModel(hand), request);
}

}  // namespace primgrasp
