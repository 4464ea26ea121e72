#pragma once
/// Robust scoring (PlanRequest::robustness): a planned grasp executed again against perturbed
/// models of its scene, scored by its probability of force closure and a low quantile of
/// epsilon.
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace primgrasp::planner_detail {

/// What re-executing a grasp of one object needs, as plan() executed it: the object's model,
/// the hand, and the execution knobs with the scene's table, the obstacles and mu.
struct RobustScene {
  const GraspObject& object;
  const HandCollisionModel& collision;
  const ClosingChains& chains;
  const GraspRequest& grasp;  ///< contact band, merge radius, mu, cone edges, table, obstacles
  /// The heuristic grasp's knobs when they differ from `grasp` (its table: the heuristic keeps
  /// none of the planner's table clearance, so none of it comes off its margin); null: `grasp`.
  const GraspRequest* heuristic_grasp = nullptr;
};

/// How far (m) a planner grasp's perturbed models raise the table: request.table_margin less
/// the planner's `table_clearance` (PlanRequest::table_clearance), at least 0.
/// The margin stands for the part of the positioning error's reach at the fingertips that a
/// perturbed model hides: its guarded move takes up the error along the approach, the robot
/// does not (it drives to the displaced pose). A planner grasp keeps `table_clearance` from
/// the table at zero error already, so that much of the reach is covered; asking the whole
/// margin on top refused the grasps at the clearance in nearly every sample (the trial's low
/// objects: all of the sponge's top grasps, which Bullet holds). 0 clearance: the margin.
double robust_table_margin(const RobustnessRequest& request, double table_clearance);

/// The hand's displacement relative to the object and table in each of request.samples
/// perturbed models of object `object_index` (see RobustnessRequest): the error's rotation is
/// about `centre` (the object's centre of mass). Exactly the identity when every sigma is 0.
std::vector<Eigen::Isometry3d> hand_errors(const RobustnessRequest& request,
                                           std::size_t object_index, const Eigen::Vector3d& centre);

/// The spread of object `object_index`'s perturbations (RobustnessRequest::spread_from_fit):
/// `request` with its sigmas (position, angle and size) from the residuals of the object's own
/// points of `observed` within `noise_margin` of `body`, when the request asks for it and there are
/// such points; else nullopt. `max_radius`: the object's (GraspObject's mass properties), > 0.
std::optional<RobustnessRequest> object_spread(const RobustnessRequest& request, const Object& body,
                                               std::size_t object_index,
                                               const ObservedPoints* observed, double noise_margin,
                                               double max_radius);

/// Per sample, object `object_index`'s model with the faces of `body`'s primitives moved by
/// request.size_sigma (RobustnessRequest::size_sigma), seeded by (request.seed, object_index,
/// sample); empty when size_sigma is 0 or `body` has a mesh or no face to move (the nominal
/// model in every sample). A dimension keeps at least a quarter of its size.
std::vector<GraspObject> resized_objects(const RobustnessRequest& request, const Object& body,
                                         std::size_t object_index);

/// The perturbed models of one object (RobustnessRequest) as the hand's displacements, with
/// the request they are executed under and where they came from.
struct Perturbations {
  std::vector<Eigen::Isometry3d> errors;  ///< request.samples of them
  std::vector<GraspObject> objects;       ///< resized_objects(): empty, or one per error
  RobustnessRequest request;  ///< with the object's spread (object_spread()) and object_error
  std::string source;         ///< ObjectPlan::robustness_source: particles, fit or pose_sigma
};

/// Object `object_index`'s perturbations: its particles when the request has some for it
/// (each object displacement T turned into the hand's, T^-1, with object_error set: moving the
/// object relative to hand and table is moving both by the inverse), else the spread of
/// object_spread() drawn by hand_errors() about `mass`'s centre and by resized_objects().
/// Arguments as object_spread().
Perturbations object_perturbations(const RobustnessRequest& request, const Object& body,
                                   std::size_t object_index, const ObservedPoints* observed,
                                   double noise_margin, const MassProperties& mass);

/// The outcome of one perturbed execution.
struct SampleScore {
  bool failed = false;         ///< start in collision, on the table, or touching nothing
  bool force_closure = false;  ///< of the closing's contacts
  double epsilon = 0.0;        ///< 0 without force closure
};

/// The travel of `grasp`'s guarded move in the nominal model: from the start of its planned
/// approach to its first contact with the object (at most 2 cm past its planned pose and its
/// back-offs); nullopt when the hand starts in collision or meets the table.
std::optional<double> reference_travel(const RobustScene& scene, const PlannedGrasp& grasp);

/// `grasp` executed once with the hand displaced by `error` (RobustnessRequest's model of an
/// execution): the guarded move along its displaced approach, the planned pose shifted along
/// the approach by the difference of its travel to `reference` (reference_travel()), one
/// closing there; with `object_error` the table is displaced with the hand (the object moved
/// relative to both). Contacts bit for bit equal to the grasp's own take its reported quality
/// (the same contacts have the same score; it keeps a zero spread exactly nominal). Without
/// `need_epsilon` other contacts get the force-closure decision alone (the same one) and
/// epsilon 0.
SampleScore execute_perturbed(const RobustScene& scene, const PlannedGrasp& grasp,
                              const Eigen::Isometry3d& error,
                              const std::optional<double>& reference, bool object_error,
                              bool need_epsilon = true);

/// The robustness of scores of one grasp: the share with force closure and the `quantile` of
/// their epsilons (linear between order statistics, numpy's default).
GraspRobustness summarise(const std::vector<SampleScore>& scores, double quantile);

/// Sets the robustness of the grasps that can reach the top k (RobustnessRequest): `grasps`
/// (the planner's pool, in the nominal order) and `heuristic` (null: none) are executed under
/// `errors` (displacing the table too with request.object_error) and shortlisted at
/// request.min_p_force_closure.
///
/// Only what the ranking needs is executed:
/// - the pool in waves in the nominal order, each as many grasps as the top k still lacks
///   shortlisted ones (the heuristic in the first): a grasp after the k-th shortlisted one
///   cannot reach the top k, so it is not executed (no robustness);
/// - each grasp's samples in order until the rest cannot change whether it reaches the bar
///   (a sequential test that is exact: the shortlist is the one all the samples give);
///   its p_force_closure and quantile are of the samples executed (GraspRobustness::samples);
///   once enough of them have epsilon 0 to fix the quantile at 0, the rest decide force
///   closure without computing epsilon;
/// - when no grasp reaches the bar, those with the fewest failed samples, then the most
///   closures (at least one) are shortlisted: every executed grasp completes its samples,
///   except that one whose failures exceed those of a completed one stops there (it cannot be
///   among the best; two completed first, the most promising so far).
/// On `threads` workers (0: all cores); the same at any thread count (the waves depend on the
/// results alone, a grasp's samples run in order in one task).
/// `resized`: empty, or per error the object's model in that sample (resized_objects()).
void score_robustness(const std::vector<PlannedGrasp*>& grasps, PlannedGrasp* heuristic,
                      std::size_t top_k, const RobustScene& scene,
                      const std::vector<Eigen::Isometry3d>& errors,
                      const RobustnessRequest& request, int threads,
                      const std::vector<GraspObject>& resized = {});

}  // namespace primgrasp::planner_detail
