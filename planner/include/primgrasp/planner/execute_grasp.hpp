#pragma once
/// One grasp executed in the contact simulator, as GraspIt! does it: approach to contact,
/// close the fingers with their coupling and breakaway, score the contacts; without force
/// closure back off and close again.
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/hand_state.hpp>
#include <primgrasp/hands/pregrasp.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/contact.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <primgrasp/planner/wrench_space.hpp>
#include <string>
#include <vector>

namespace primgrasp {

/// Options of one grasp execution. Lengths in metres, angles in radians; everything in the
/// object frame.
struct GraspRequest {
  Pregrasp pregrasp = Pregrasp::Cylindrical;  ///< the hand's posture before closing
  /// DOF values of the open hand instead of the pre-grasp's (size = the hand's DOFs).
  std::optional<Eigen::VectorXd> pregrasp_dofs;
  Eigen::Isometry3d start_pose = Eigen::Isometry3d::Identity();  ///< palm frame in the object frame
  double contact_band = 2e-4;  ///< a link touches when closer than this (m), > 0
  double max_travel = 0.2;     ///< farthest approach along the palm's +z (m), > 0
  int max_backoffs = 20;       ///< re-closings after backing off without force closure (GraspIt!)
  double backoff_step = 4e-3;  ///< back-off distance along -approach per re-closing (m), > 0
  double merge_radius = 3e-3;  ///< contacts of one link closer than this merge (m), >= 0
  std::optional<double> mu;    ///< friction of every contact, > 0; nullopt: material table
  std::optional<Table> table;  ///< the table plane in the object frame; nullopt: none
  /// Observed points the hand must not enter (object frame); null (default): none. The
  /// approach refuses a candidate whose hand meets them, as it does at the table; a closing
  /// finger that meets them stops there (a breakaway joint latches). They are not the object:
  /// no contact with them enters the wrench space.
  std::shared_ptr<const ObstacleCloud> obstacles;
  int cone_edges = 8;  ///< edges of each linearised friction cone, >= 3
  /// Also the hull volume (WrenchSpaceRequest::volume_method: the whole hull from the
  /// expanding polytope, qhull as its fallback); false: epsilon alone, by the faster search,
  /// volume 0 (WrenchSpaceRequest::compute_volume).
  bool compute_volume = true;
  /// Also epsilon and the nearest facet; false: the force-closure decision alone
  /// (WrenchSpaceRequest::compute_epsilon: the same decision, hence the same back-offs and the
  /// same reported closing, found sooner), reported with epsilon, volume and nearest facet 0
  /// (compute_volume is then ignored). For callers that score the reported contacts later,
  /// such as plan()'s pass 1, which computes epsilon once per congruence class.
  bool compute_epsilon = true;
};

struct GraspOutcome {
  bool made_contact = false;  ///< the approach reached the object within max_travel
  /// Empty when the grasp was executed; else why it was refused ("start pose in collision:
  /// link 'palm' intersects the object", "hand touches the table: ...").
  std::string rejected;
  HandState final_state;   ///< DOFs, joints and latches at the end
  Eigen::VectorXd dofs;    ///< final actuated values (as final_state.dofs())
  Eigen::VectorXd joints;  ///< final joint values (as final_state.joints())
  Eigen::Isometry3d palm_pose = Eigen::Isometry3d::Identity();  ///< final, object frame
  std::vector<Contact> contacts;                                ///< with the object, at the end
  std::vector<int> contact_links;                               ///< hand link index of each contact
  GraspQuality quality;                                         ///< of `contacts`
  int closings = 0;               ///< finger closings carried out (1 + back-offs tried)
  int backoffs = 0;               ///< back-off steps of the reported grasp
  double travel = 0.0;            ///< approach distance (m) from start_pose to contact
  bool touched_table = false;     ///< a link was stopped by the table while closing
  bool touched_obstacle = false;  ///< a link was stopped by the observed points while closing
  /// m: the least distance of the hand's links, at the end, to the observed points' voxels
  /// (GraspRequest::obstacles); +inf without them.
  double clearance = std::numeric_limits<double>::infinity();
};

/// GraspIt!'s rule for giving up backing off (grasp_tester.cpp iteration()), after a back-off
/// closing without force closure: the closing touched nothing, and on the Barrett (a hand
/// whose name starts with "barrett", any case) at least 2 of its closing DOFs reached their
/// closed limit; any other hand gives up as soon as a closing touches nothing.
bool backoff_exhausted(const HandModel& hand, const CloseResult& closed);

/// The closing's options of a grasp request: its contact band, merge radius and mu.
CloseRequest close_request_for(const GraspRequest& request);

/// The quality options of a grasp request on `object`: its cone edges, compute_volume and
/// compute_epsilon, torques about the object's centre of mass scaled by its max radius
/// (docs/design.md section 5).
WrenchSpaceRequest quality_request_for(const GraspObject& object, const GraspRequest& request);

/// Back-offs are GraspIt!'s: at most max_backoffs, stopping early when backoff_exhausted(),
/// and every one re-opens the hand and closes it again from the open
/// posture, and is counted in `closings`; no closing is skipped or copied from an earlier one
/// (a back-off pose whose previous closing touched nothing need not touch nothing again: the
/// fingers sweep a different region of the object). What is reused is configuration-free:
/// the hand's kinematic chains (ClosingChains), built once per call.
/// Executes a grasp on a prebuilt object model. Reads only const, shared models: safe to call
/// from many threads on one GraspObject and one HandModel. Deterministic. Without force
/// closure after every back-off, reports the first closing (the hand at contact). Throws
/// InputError naming the request field on a bad request.
GraspOutcome execute_grasp(const GraspObject& object, const HandModel& hand,
                           const GraspRequest& request);
/// The same with a prebuilt hand collision model (saves building the link geometry).
GraspOutcome execute_grasp(const GraspObject& object, const HandCollisionModel& hand,
                           const GraspRequest& request);
/// The same with the hand's closing chains built beforehand (`chains` of `hand`, immutable):
/// for callers that execute many grasps with one hand, such as plan(), which builds them once
/// per plan instead of once per grasp.
GraspOutcome execute_grasp(const GraspObject& object, const HandCollisionModel& hand,
                           const ClosingChains& chains, const GraspRequest& request);
/// Convenience: builds the object model on every call.
GraspOutcome execute_grasp(const Object& object, const HandModel& hand,
                           const GraspRequest& request);

}  // namespace primgrasp
