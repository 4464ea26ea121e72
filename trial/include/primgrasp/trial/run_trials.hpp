#pragma once
/// The thesis's robot experiment (its section 5.4, Table 5.2) in simulation: per object of a
/// true scene and per trial, a noisy cloud from a hand-mounted camera, perception, the
/// heuristic's and the planner's grasps with the robot's positioning error, each checked by
/// the lift-and-shake physics on the TRUE object.
///
/// Each object is tried alone on the table, as on the thesis's robot: the cloud is rendered of
/// a scene holding the table and that object only, and the physics world holds the same.
/// Frames: everything reported is in the truth scene's frame (the table frame of a scene file);
/// perception and planning run in the camera frame, and the camera pose (known to the robot
/// from its kinematics) takes their results to the truth frame.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <primgrasp/camera/camera_intrinsics.hpp>
#include <primgrasp/camera/depth_noise.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/perception_request.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/physics/positioning_error.hpp>
#include <primgrasp/physics/settle_scene.hpp>
#include <primgrasp/physics/verified_selection.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace primgrasp::trial {

/// Where the hand-mounted camera looks from: `height` above and `distance` in front of the
/// object (horizontally, on the side `azimuth` names), looking at it, jittered per trial by
/// uniform offsets within the +- bounds (seeded).
struct ViewpointRequest {
  double height = 0.6;    ///< m above the object's centre, > 0 (0.6 and 0.6: looking down 45 deg)
  double distance = 0.6;  ///< m in front of it, horizontally, > 0
  double azimuth = 0.0;   ///< rad about the table normal: 0 = on the +x side of the object
  double height_jitter = 0.05;                 ///< m, >= 0, uniform +-
  double distance_jitter = 0.05;               ///< m, >= 0, uniform +-
  double azimuth_jitter = 0.2617993877991494;  ///< rad (15 deg), >= 0, uniform +-
  double target_jitter = 0.02;                 ///< m, >= 0, uniform +- along the table's two axes
};

/// The robot's positioning error (physics/positioning_error.hpp): the trial adds it to each
/// method's grasp, seeded per trial and method.
using primgrasp::PositioningError;
using primgrasp::with_positioning_error;

/// Options of run_trials(). Lengths in metres, angles in radians.
struct TrialRequest {
  int trials = 3;          ///< trials per object, >= 1 (the thesis ran 3)
  std::uint64_t seed = 1;  ///< every trial's seeds (camera jitter, noise, perception,
                           ///< positioning error) derive from this, the object and the trial
  ViewpointRequest viewpoint;
  CameraIntrinsics intrinsics;  ///< default: a Kinect at VGA (640 x 480)
  DepthNoiseModel noise;        ///< default: the Kinect-like model of the camera module
  /// Perception's options; its seed and threads are set per trial.
  perception::PerceptionRequest perception;
  /// The planner's options; method (both), seed and threads are set per trial. top_k 1: only
  /// the best planner grasp is executed. table_clearance 5 mm: the planner's grasps keep that
  /// far from the table, so the positioning error rarely puts the hand on it. At 9 trials of
  /// the thesis objects (seeds 1 and 2) the hand is on the table in 3 and 2 of the planner's
  /// 81 trials against 17 and 15 with 0, held 32 and 31 against 31 and 31; 3 mm (seed 1): 13
  /// and 30; 10 mm: 0 and 29, the fingers then closing so high on the low objects that these
  /// slip or squeeze out. The heuristic plans against the table itself, as the thesis did.
  PlanRequest plan = [] {
    PlanRequest r;
    r.top_k = 1;
    r.table_clearance = 0.005;
    return r;
  }();
  /// The physics check's options; its object is set per trial, and its mu follows plan.mu
  /// when that is set.
  LiftRequest lift;
  /// Each trial's object first comes to rest on the table alone (settle_scene() with
  /// `settling`), and the camera and the physics see it in that pose: a true scene need not
  /// give an object in a pose it rests in. false: as given (the check still settles it, but
  /// after the camera saw it elsewhere).
  bool settle = true;
  SettleRequest settling;
  PositioningError positioning_error;
  /// Simulation-verified selection (a third method, "planner+verify"): the planner's top
  /// `candidates` grasps are checked in physics on the PERCEIVED scene (the target's
  /// primitives and the table) under `samples` sampled errors of `positioning_error`, and the
  /// one held most often is executed with the planner's positioning error of the trial (so it
  /// differs from the planner's column only when it picks another grasp). Its seed, lift
  /// (object, mu) and threads are set per trial; nullopt (default): not run.
  std::optional<VerifyRequest> verify;
  /// m, > 0: a perceived object is (a piece of) the true one when the horizontal distance
  /// between its points' centroid and the true body's centre is below this; the piece with
  /// the most points is planned.
  double match_distance = 0.1;
  /// The planner avoids the observed points the target's primitives do not explain and the
  /// other perceived pieces (PlanRequest::observed), as `primgrasp plan CLOUD` does; false: it
  /// plans on the target's primitives alone.
  bool observed_obstacles = true;
  int threads = 1;  ///< trials run in parallel on this many workers, >= 0 (0: all cores)
};

/// Throws InputError naming the field ("TrialRequest.trials: must be >= 1, got 0").
void validate(const TrialRequest& request);

/// One method's grasp in one trial.
struct TrialGrasp {
  /// The grasp as planned, in the truth frame; absent when the method found none.
  std::optional<PlannedGrasp> planned;
  /// The grasp executed: `planned` moved by the positioning error (pose and approach).
  std::optional<PlannedGrasp> executed;
  std::optional<LiftResult> lift;  ///< the physics outcome of `executed`
  std::string failure;             ///< why there is no grasp (empty when there is)

  bool held() const { return lift && lift->held; }
};

/// One trial of one object.
struct TrialRun {
  int trial = 0;                 ///< 0-based
  std::uint64_t cloud_seed = 0;  ///< the render's noise seed
  std::uint64_t perception_seed = 0;
  /// How far the true object moved (m) and turned (rad) coming to rest before the camera saw
  /// it (TrialRequest::settle; 0 without).
  double settle_moved = 0.0;
  double settle_turned = 0.0;
  Eigen::Isometry3d T_truth_camera = Eigen::Isometry3d::Identity();  ///< the camera pose
  std::size_t cloud_points = 0;  ///< finite points of the rendered cloud
  /// The perceived object's primitives (best first) in the truth frame, with their inliers.
  std::vector<Primitive> primitives;
  std::vector<int> inliers;
  std::string perception_failure;  ///< why no perceived object matched (empty when one did)
  /// Perceived objects within match_distance of the true one: 1 when perception saw it as one
  /// object; more when segmentation cut it into pieces (the largest is planned, the others are
  /// obstacles).
  int perceived_parts = 0;
  TrialGrasp heuristic;
  TrialGrasp planner;  ///< the planner's best grasp
  /// The grasp verified selection chose (TrialRequest::verify; empty when it is not set).
  TrialGrasp verified;
  /// Verified selection's candidates in the planner's rank order: the samples each held in
  /// the perceived scene; verified.planned is candidate verified_rank.
  std::vector<int> verified_held;
  std::size_t verified_rank = 0;
};

/// The trials of one object.
struct ObjectTrials {
  std::string name;
  std::size_t object = 0;  ///< index in the truth scene
  /// Primitive type names found over the trials, each once, in the order first seen
  /// ("cylinder", "sphere").
  std::vector<std::string> primitives_found;
  int held_heuristic = 0;
  int held_planner = 0;
  int held_verified = 0;       ///< planner+verify (0 when TrialRequest::verify is not set)
  std::vector<TrialRun> runs;  ///< in trial order
};

struct TrialResult {
  std::vector<ObjectTrials> objects;  ///< in the truth scene's order
  double wall_ms = 0.0;               ///< wall-clock time of the whole run (never asserted)
};

/// Runs request.trials trials of every object of `truth` (a scene with a table). The result is
/// the same at any thread count. Throws InputError for a bad request, a scene without a table
/// or objects, or an object without a body.
TrialResult run_trials(const Scene& truth, const HandModel& hand, const TrialRequest& request = {});

/// One trial of truth.objects[object] (what run_trials runs per object and trial).
TrialRun run_trial(const Scene& truth, std::size_t object, int trial, const HandModel& hand,
                   const TrialRequest& request = {});

/// The planned grasp moved by a rigid transform T_new_old (pose, approach, contacts).
PlannedGrasp transformed(const PlannedGrasp& grasp, const Eigen::Isometry3d& T_new_old);

}  // namespace primgrasp::trial
