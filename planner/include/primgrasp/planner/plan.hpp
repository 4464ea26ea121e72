#pragma once
/// The planning API (docs/design.md section 6): per object of a scene, Miller candidates from all
/// its primitives, each executed in the contact simulator against the whole object and the table,
/// ranked by force-closure quality; the thesis heuristic beside it.
///
/// Frames: the simulator works in the scene's own frame (the frame of the input: the table
/// frame of a scene file, the camera frame of a cloud). Each object's body is taken as the
/// scene gives it (its primitives, or its mesh, already posed in that frame), so every pose,
/// approach, contact and normal of a PlanResult is in the input frame without a transform.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/pregrasp.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/candidates.hpp>
#include <primgrasp/planner/contact.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <primgrasp/planner/wrench_space.hpp>
#include <string>
#include <utility>
#include <vector>

namespace primgrasp {

/// Which grasps plan() makes.
enum class PlanMethod {
  Planner,    ///< Miller candidates executed and ranked
  Heuristic,  ///< the thesis heuristic's one grasp per object, executed and scored
  Both,       ///< both; the heuristic grasp is ranked among the planner's
};

/// "planner", "heuristic", "both"; parse_plan_method returns nullopt for another name.
std::string plan_method_name(PlanMethod method);
std::optional<PlanMethod> parse_plan_method(const std::string& name);

/// Robust ranking: each grasp that can reach the top k is executed again against N perturbed
/// models of the scene and scored by how often it still has force closure and by a low
/// quantile of its epsilon. A perturbed model is the object and the table displaced together
/// relative to the hand by a random rigid error (a robot's positioning error, or perception's
/// pose error of the object): position per axis of the input frame and a rotation about the
/// object's centre of mass, each component normal with the sigma below. The same grasp is
/// executed in every model, as a robot that does not know the error would: the hand moves
/// along its planned approach (displaced) until it touches the object, and closes once (no
/// back-off search: that was planning) where the planned pose lies relative to that contact
/// (its back-offs behind it): the error along the approach is taken up by the guarded move
/// (or by the closing fingers drawing the object to the palm), the error across it is not. A
/// sample fails (no force closure, epsilon 0) when the hand starts in collision, touches the
/// table on the approach or while closing, or closes on nothing.
struct RobustnessRequest {
  bool enabled = false;  ///< off (default): the nominal ranking alone, no robust fields
  int samples = 16;      ///< perturbed models per object, >= 1; every re-executed grasp meets
                         ///< the same N (common random numbers: their scores compare fairly)
  /// m, >= 0 and finite: standard deviation of the error along each axis of the input frame
  /// (a scene file's table frame: z up). Default 5 mm on every axis.
  Eigen::Vector3d position_sigma = Eigen::Vector3d::Constant(0.005);
  /// rad, >= 0 and finite: standard deviation of each component of the error's rotation
  /// vector (about the object's centre of mass). Default 2 deg.
  double angle_sigma = 2.0 * 3.14159265358979323846 / 180.0;
  /// m, >= 0 and finite: standard deviation of each face of the object's primitives moving
  /// along its normal, independently (a box's six faces, a cylinder's side and two caps, a
  /// sphere's surface, a cone's caps): a size error of perception's model, drawn per sample
  /// beside the pose error. Default 0: a robot's positioning error leaves the object's size.
  /// An object with a mesh (or made of plane patches alone) keeps its size.
  double size_sigma = 0.0;
  /// With observed points (PlanRequest::observed: a cloud), each object's spread comes from
  /// its fit instead (default true): position sigma per axis and size_sigma the RMS distance
  /// of the object's own explained points (within ObstacleRequest::noise_margin) to its body
  /// (how far off the fitted surface lies), angle sigma that over the object's max radius
  /// (the turn that moves its surface as far). An object without such points, false, or no
  /// observed points: position_sigma, angle_sigma and size_sigma.
  bool spread_from_fit = true;
  /// What the error displaces: false (default), the hand relative to the object and the table
  /// (a robot's positioning error); true, the object relative to the hand and the table (a
  /// pose error of perception's model: the table then moves with the hand relative to the
  /// object, so a hand that follows a lower object down meets the table). The fit's spread
  /// (spread_from_fit) is always of the object.
  bool object_error = false;
  double quantile = 0.25;  ///< in [0, 1]: the epsilon quantile reported and ranked by
  /// The nominal ranking's first max(pool, top_k) kept planner grasps are re-executed (and the
  /// heuristic grasp, when there is one); the others cannot reach the top k. >= 1.
  int pool = 20;
  /// The shortlist (ranks_robustly_before()): a re-executed grasp is shortlisted when at most
  /// max_failed of its samples failed (default 0.25, in [0, 1]) and at least
  /// min_p_force_closure of them have force closure (default 0, in [0, 1]); when no grasp of
  /// the object clears both, those with the fewest failed samples (then the most closures).
  /// The shortlist ranks first, in the nominal order: static force closure under the error
  /// proved a poor judge of what physics holds (a top grasp of a box keeps it in every model
  /// and drops it when lifted), a failed sample (the hand on the table) is a failure there too.
  double max_failed = 0.25;
  double min_p_force_closure = 0.0;
  /// The error rate of each grasp's sequential test of the failed share, in [0, 0.5). 0: its
  /// samples run until the rest cannot change whether it clears max_failed (exact: the
  /// shortlist all the samples give; a grasp without failures needs 3/4 of them). Above 0
  /// (default 0.1): Wald's sequential probability ratio test of a failed share of
  /// max_failed / 2.5 against 1.6 max_failed, both errors at this rate (a grasp without
  /// failures is shortlisted after 6 samples, one failing twice at once is not), ending at
  /// the exact rule when the samples run out; exact when max_failed is 0 or >= 0.625.
  double stop_error = 0.1;
  /// m, >= 0 and finite: in the perturbed models a hand link nearer the table than this
  /// counts as on it (default 10 mm): the table is raised by it. It stands for the reach at
  /// the fingertips of the error along the approach, which a perturbed model's guarded move
  /// takes up and a robot driving to its displaced pose does not (5 mm and 2 deg reach about
  /// 10 mm on the Barrett hand). The planner's grasps keep PlanRequest::table_clearance of it
  /// already, so theirs is raised by table_margin - table_clearance (at least 0); the
  /// heuristic grasp, planned against the table itself, by the whole margin.
  double table_margin = 0.01;
  /// Per object (in the scene's order), its perturbed models given as samples of the belief,
  /// used instead of the spreads above (default empty: none). Each is the rigid displacement
  /// of the object in the input frame (a model p -> T p), e.g. with `plan --views` each
  /// particle of the particle filter's estimate relative to the estimate; they are taken as
  /// equally weighted (the filter's particles after resampling). An object with a non-empty
  /// list meets `samples` of them evenly spaced over the list (repeated when it has fewer),
  /// displacing the object relative to the hand and the table (as object_error); an object
  /// without one, or beyond the list: the spread above. Each must be finite and rigid.
  std::vector<std::vector<Eigen::Isometry3d>> particles;
  /// Seeds the perturbations (the CLI's --seed): sample s of object o draws its error from
  /// its own generator seeded by (seed, o, s), so the result is the same at any thread count.
  std::uint64_t seed = 1;
};

/// The spread an object's perturbed models were drawn with (RobustnessRequest's sigmas, or
/// those of its fit).
struct RobustSpread {
  Eigen::Vector3d position_sigma = Eigen::Vector3d::Zero();  ///< m per input-frame axis
  double angle_sigma = 0.0;                                  ///< rad
  double size_sigma = 0.0;                                   ///< m per primitive face
};

/// How a grasp survived the perturbed models (RobustnessRequest).
struct GraspRobustness {
  int samples = 0;  ///< perturbed executions
  int failed = 0;   ///< of them, hand in collision at the start, on the table, or touching nothing
  double p_force_closure = 0.0;  ///< share of the samples with force closure, in [0, 1]
  /// The request's quantile (default 25th percentile) of the samples' epsilon (0 where a
  /// sample has no force closure), linear between order statistics (numpy's default).
  double epsilon_q25 = 0.0;
  /// Whether the grasp is on its object's shortlist (RobustnessRequest::min_p_force_closure).
  bool shortlisted = false;
};

/// Options of plan(). Lengths in metres, angles in radians, in the input (scene) frame.
struct PlanRequest {
  PlanMethod method = PlanMethod::Planner;  ///< which grasps to make
  int density = 2;                          ///< GraspIt!'s candidate density mode, 1..3
  int top_k = 10;                           ///< planner grasps kept per object, >= 1
  /// Friction of every contact, > 0; nullopt (default): the material table (hand link
  /// material against the object's material, docs/design.md section 5).
  std::optional<double> mu;
  /// Keep planner grasps without force closure (ranked after all force-closure ones, by
  /// volume then candidate index); default false: drop them.
  bool include_without_force_closure = false;
  int threads = 1;  ///< worker threads over candidates, >= 0; 0 = all cores
  /// The camera's viewing direction (input frame, any length > 0) for the heuristic; nullopt
  /// (default): from the input frame's origin to the object's centre of mass when the scene is
  /// in the camera frame ("camera"), else HeuristicRequest's default (-1, 0, -1) / sqrt 2: a
  /// camera on the +x side looking down at 45 deg.
  std::optional<Eigen::Vector3d> view_direction;
  double standoff = 0.08;  ///< m, >= 0: candidate start, from the primitive's surface
  /// m, > 0: the candidates' size gate, the widest object the open hand closes around.
  /// nullopt (default): the hand's own, the largest distance between two of its fingertips at
  /// any pre-grasp (the open Barrett hand: 0.31 m, fingertips to thumb tip). CandidateRequest's
  /// fixed 0.18 m (GraspIt!'s limit, now compared with diameters) would leave a soccer ball
  /// (r 0.11 m) without a candidate although the Barrett hand closes around it.
  std::optional<double> max_span;
  /// The points the camera saw (input frame, shared and immutable); null (default): none.
  /// Each object's plan then avoids the points its own primitives do not explain and every
  /// other observed point (unexplained_points()).
  std::shared_ptr<const ObservedPoints> observed;
  /// The other objects of the scene are obstacles of each object's plan (default true): by
  /// their observed points when they own some, else by their bodies' surfaces (sampled at
  /// half obstacle.resolution). A scene whose objects stand apart plans the same either way
  /// (nothing to avoid).
  bool neighbours_as_obstacles = true;
  /// m, >= 0 and finite: the clearance from the table every planner grasp keeps, approach and
  /// closing (its final hand pose too): the planner's candidates are sampled and executed
  /// against the table raised along its normal by this much, so a link nearer the real table
  /// touches the raised one (the grasp is dropped) and the raised top grasps of low objects
  /// close that much higher. For a robot whose positioning error would put the hand on the
  /// table: 5 mm and 2 deg reach about 10 mm at the fingertips of a Barrett hand. 0 (default):
  /// the table itself, as GraspIt! plans. The heuristic grasp always plans against the table
  /// itself (it is the thesis's rule).
  double table_clearance = 0.0;
  /// Resolution and noise margin of the obstacle (observed points or neighbours).
  ObstacleRequest obstacle;
  /// Knobs of every execution (contact band, travel, back-offs, merge radius, cone edges).
  /// Its pregrasp, pregrasp_dofs, start_pose, mu, table and obstacles are set by plan() per
  /// candidate;
  /// its compute_epsilon is ignored (plan() always reports epsilon, see plan()).
  GraspRequest grasp;
  /// Robust ranking (off by default): see RobustnessRequest.
  RobustnessRequest robustness;
};

/// Throws InputError naming the field ("PlanRequest.top_k: must be >= 1, got 0").
void validate(const PlanRequest& request);

/// Where a grasp came from.
enum class GraspMethod { Planner, Heuristic };
std::string grasp_method_name(GraspMethod method);  ///< "planner", "heuristic"

/// One executed grasp, everything in the input frame.
struct PlannedGrasp {
  GraspMethod method = GraspMethod::Planner;
  Pregrasp pregrasp = Pregrasp::Cylindrical;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< palm frame at the end
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();     ///< unit, the palm's +z
  /// m, from the candidate's start pose to `pose` along `approach`: the way the hand came,
  /// free of collision (negative when back-offs ended behind the start).
  double approach_travel = 0.0;
  std::vector<std::pair<std::string, double>> dofs;    ///< final DOF values, hand order
  std::vector<std::pair<std::string, double>> joints;  ///< final values by URDF joint name
  GraspQuality quality;                                ///< epsilon, volume, force closure
  std::vector<Contact> contacts;  ///< on the object surface, normals out of the object
  std::string label;              ///< the candidate's label ("cylinder side p1 s3 wrap")
  std::size_t candidate = 0;      ///< index in the object's candidate list (planner)
  int closings = 0;               ///< finger closings of this execution
  int backoffs = 0;               ///< back-off steps of the reported grasp
  /// m: how near the hand came to the obstacle (GraspOutcome::clearance); +inf without one.
  double clearance = std::numeric_limits<double>::infinity();
  /// With PlanRequest::robustness on, for the grasps re-executed on the perturbed models;
  /// nullopt otherwise.
  std::optional<GraspRobustness> robustness;
};

/// The order of ranking: force closure first, then epsilon, then volume (both larger first),
/// then the heuristic before the planner, then the lower candidate index. A total order, so
/// the ranking is the same at any thread count.
bool ranks_before(const PlannedGrasp& a, const PlannedGrasp& b);

/// The robust order: shortlisted grasps first (GraspRobustness::shortlisted), then the other
/// re-executed grasps, then those without a robustness score; within each, ranks_before().
/// Total, like ranks_before().
bool ranks_robustly_before(const PlannedGrasp& a, const PlannedGrasp& b);

/// The plan of one object.
struct ObjectPlan {
  std::string name;
  /// The kept grasps, best first: the planner's top_k, and the heuristic grasp (when asked for
  /// and the simulator executed it, with whatever quality it has) ranked among them.
  std::vector<PlannedGrasp> grasps;
  /// The heuristic's grasp when it was asked for and executed (also in `grasps`).
  std::optional<PlannedGrasp> heuristic;
  /// Why there is no heuristic grasp although it was asked for (empty otherwise).
  std::string heuristic_failure;
  /// Why the planner kept no grasp although it was asked for, in words (empty otherwise): no
  /// candidate fits the hand's span; every candidate collides at the start; the approaches
  /// miss the object or hit the table; no closing reached force closure (with the best
  /// epsilon of the closings that touched the table, when any did).
  std::string planner_failure;
  std::size_t candidates = 0;          ///< planner candidates sampled
  std::size_t start_in_collision = 0;  ///< of them, refused at the start pose
  std::size_t executed = 0;            ///< of them, executed to a closing (not refused at the start
                                       ///< or on the approach, and touching the object)
  std::size_t closings = 0;            ///< finger closings over all candidates (with back-offs)
  std::size_t force_closure = 0;  ///< executed grasps with force closure, not touching the table
  /// Planner grasps (all kept ones, before top_k) that rank before the heuristic grasp; 0
  /// without one.
  std::size_t beat_heuristic = 0;
  std::size_t planner_kept = 0;  ///< planner grasps kept before top_k
  /// With PlanRequest::robustness on, where the perturbed models came from: "particles"
  /// (RobustnessRequest::particles), "fit" (spread_from_fit: the fit's residuals) or
  /// "pose_sigma" (position_sigma and angle_sigma); empty when off.
  std::string robustness_source;
  /// With robustness_source "fit" or "pose_sigma": the spread drawn; unset otherwise.
  std::optional<RobustSpread> robustness_spread;
  double planning_ms = 0.0;  ///< wall-clock time of this object (never asserted)
};

struct PlanResult {
  std::vector<ObjectPlan> objects;  ///< in the scene's order
  double planning_ms = 0.0;         ///< wall-clock time of the whole plan
};

/// Plans every object of `scene` with `hand`. Each object's collision model is built once
/// (its mesh when it has one, else all its primitives as one body) and shared by the worker
/// threads; the table, when the scene has one, is an obstacle: grasps whose hand touches it
/// are dropped. Candidates come from all the object's primitives (an object with a mesh alone:
/// from the box of its mesh's principal axes, see below), with raised variants of the top
/// grasps whose open fingers would reach below the table (plan_candidates()). Pass 1 executes
/// every candidate with the force-closure decision alone (GraspRequest::compute_epsilon =
/// false: the same back-offs and reported closing), then computes epsilon and the nearest
/// facet (expanding polytope, as with compute_volume = false) of the kept grasps once per
/// congruence class of equal decisions, formed in candidate index order and scored from its
/// lowest-index member: congruent sets have equal epsilon up to roundoff, and every member
/// gets that member's bits (its facet normal carried over by congruence_map()), so the
/// epsilons are grasp_quality()'s of each grasp's contacts within roundoff and the same at any
/// thread count. Pass 2 computes the hull volume (the second ranking key)
/// from the stored contacts of the grasps returned and of those whose epsilon may tie with
/// the k-th's or the heuristic's, one hull per congruence class of them
/// (wrench_congruence_key(): grasps related by a rotation or reflection about the centre of
/// mass, such as a sphere's rings, share force closure, epsilon and volume; a class
/// congruent with the heuristic grasp takes the heuristic's quality). The result is the
/// same as executing all with the volume, except that congruent grasps tie exactly (then
/// the candidate index decides) where separate hulls would differ by roundoff.
/// Deterministic: the same result at any thread count. Throws InputError for a bad request or an
/// object without a body.
///
/// A mesh-only object is sampled as the box spanned by its vertices along their principal
/// axes (PCA of the vertices, the box centred on the extent midpoint), since the planner
/// samples primitives only.
///
/// Candidates and the heuristic name the Barrett's pre-grasps; a hand without a candidate's
/// pre-grasp executes it with its own first one, in the same palm pose (the parallel-jaw
/// gripper: pinch for every candidate), and the result reports the pre-grasp executed.
PlanResult plan(const Scene& scene, const HandModel& hand, const PlanRequest& request = {});

/// The planner's candidates of one object of `scene`, as plan() samples and indexes them
/// (PlannedGrasp::candidate): from all its primitives (a mesh-only object: its principal-axes
/// box) at request.density, the sampling frame's z along the table normal, the size gate
/// request.max_span (default: the open hand's span), box faces with the 180 deg flips of
/// their thumbs at every density (CandidateRequest::box_face_flips), and, with a table, the
/// raised variants
/// of top grasps whose open fingers would reach below it (CandidateRequest::table), each with
/// the pre-grasp `hand` executes it with (see plan()). Throws InputError for a bad request.
std::vector<GraspCandidate> plan_candidates(const Object& object, const Scene& scene,
                                            const HandModel& hand, const PlanRequest& request = {});

/// The execution request plan() gives a candidate: request.grasp with the candidate's
/// pre-grasp and start pose, request.mu, the scene's table, and compute_epsilon = true (the
/// full quality, as plan() reports it).
GraspRequest candidate_grasp_request(const GraspCandidate& candidate, const Scene& scene,
                                     const PlanRequest& request = {});

/// A candidate executed as plan() executes it: execute_grasp(), except that a candidate with
/// max_approach (a raised top grasp) travels at most that far and, without a contact on the
/// way, closes where its approach ends (the thesis's hand closes at the raised pose instead
/// of descending to the table). Pass 1 of plan() runs it with compute_volume = false and
/// compute_epsilon = false; the grasps it returns get their epsilon and volume from
/// grasp_quality() of the stored contacts (of a congruent grasp's), which equals this
/// function's quality with compute_volume = true within 1e-9 relative (the tests check it).
GraspOutcome execute_candidate(const GraspObject& object, const HandCollisionModel& hand,
                               const GraspCandidate& candidate, const GraspRequest& request);

/// The heuristic against the planner, per object.
struct ObjectComparison {
  std::string name;
  std::optional<PlannedGrasp> heuristic;          ///< the heuristic's grasp, when executed
  std::string heuristic_failure;                  ///< why there is none
  std::string planner_failure;                    ///< why planner_best is empty (ObjectPlan's)
  std::optional<PlannedGrasp> planner_best;       ///< the planner's best grasp, when any
  std::size_t planner_grasps = 0;                 ///< planner grasps kept (before top_k)
  std::size_t beat_heuristic = 0;                 ///< of them, ranking before the heuristic's
  std::string robustness_source;                  ///< ObjectPlan's: empty without robust ranking
  std::optional<RobustSpread> robustness_spread;  ///< ObjectPlan's
};

struct Comparison {
  std::vector<ObjectComparison> objects;
  double planning_ms = 0.0;
};

/// Plans with method Both (the request's other options as given) and sets heuristic and
/// planner side by side.
Comparison compare(const Scene& scene, const HandModel& hand, const PlanRequest& request = {});

}  // namespace primgrasp
