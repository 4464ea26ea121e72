#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/limits.hpp>
#include <primgrasp/planner/candidates.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <primgrasp/planner/plan.hpp>

#include "antipodal_candidates.hpp"
#include "for_each_index.hpp"
#include "heuristic.hpp"
#include "planner_failure.hpp"
#include "robust_scoring.hpp"
#include "scene_limits.hpp"

namespace primgrasp {

std::string plan_method_name(PlanMethod method) {
  switch (method) {
    case PlanMethod::Planner:
      return "planner";
    case PlanMethod::Heuristic:
      return "heuristic";
    case PlanMethod::Both:
      return "both";
  }
  return "planner";
}

std::optional<PlanMethod> parse_plan_method(const std::string& name) {
  for (PlanMethod m : {PlanMethod::Planner, PlanMethod::Heuristic, PlanMethod::Both})
    if (plan_method_name(m) == name) return m;
  return std::nullopt;
}

std::string grasp_method_name(GraspMethod method) {
  return method == GraspMethod::Heuristic ? "heuristic" : "planner";
}

namespace {

using Clock = std::chrono::steady_clock;
using planner_detail::for_each_index;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// The candidates' sampling frame: z along the table normal (so sphere poles and the first
/// end grasps come from the top), x the input frame's x projected on the table (y when x is
/// nearly vertical). Identity for a z-up table frame and without a table.
Eigen::Matrix3d sampling_frame_for(const std::optional<Table>& table) {
  if (!table) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d z = table->normal.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 0.3) x = Eigen::Vector3d::UnitY() - z.y() * z;
  x.normalize();
  Eigen::Matrix3d frame;
  frame.col(0) = x;
  frame.col(1) = z.cross(x);
  frame.col(2) = z;
  return frame;
}

/// The table the planner plans against: the scene's raised along its normal by
/// request.table_clearance, so every candidate, approach and closing keeps that clearance
/// from the real one (a link nearer than it touches the raised table); nullopt without one.
std::optional<Table> planner_table(const std::optional<Table>& table, const PlanRequest& request) {
  if (!table || request.table_clearance == 0.0) return table;
  Table raised = *table;
  // n . x + d = 0 with n of any length: the signed distance is (n . x + d) / |n|.
  raised.offset -= request.table_clearance * raised.normal.norm();
  return raised;
}

/// The box of a mesh along the principal axes of its vertices: the primitive a mesh-only
/// object is sampled as.
Box principal_axes_box(const TriangleMesh& mesh) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) mean += v;
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& v : mesh.vertices) covariance += (v - mean) * (v - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Matrix3d axes = solver.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(0) = -axes.col(0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d local = axes.transpose() * (v - mean);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  Box box;
  box.center = mean + axes * (0.5 * (lo + hi));
  box.size = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-4));
  box.orientation = Eigen::Quaterniond(axes).normalized();
  return box;
}

/// The object the planner samples and executes: as given, or with the box of its mesh as its
/// one primitive when it has a mesh alone.
Object planning_object(const Object& object) {
  Object out = object;
  if (out.primitives.empty() && out.mesh && !out.mesh->mesh.vertices.empty())
    out.primitives.push_back(principal_axes_box(out.mesh->mesh));
  return out;
}

PlannedGrasp planned_grasp(const GraspOutcome& outcome, const GraspCandidate& candidate,
                           const HandModel& hand, GraspMethod method, std::size_t index) {
  PlannedGrasp grasp;
  grasp.method = method;
  grasp.pregrasp = candidate.pregrasp;
  grasp.pose = outcome.palm_pose;
  grasp.approach = outcome.palm_pose.linear().col(2).normalized();
  grasp.approach_travel =
      (outcome.palm_pose.translation() - candidate.start_pose.translation()).dot(grasp.approach);
  for (std::size_t d = 0; d < hand.dofs().size(); ++d)
    grasp.dofs.emplace_back(hand.dofs()[d].name, outcome.dofs[static_cast<Eigen::Index>(d)]);
  for (std::size_t j = 0; j < hand.joints().size(); ++j) {
    if (hand.joints()[j].type == JointType::Fixed) continue;
    grasp.joints.emplace_back(hand.joints()[j].name, outcome.joints[static_cast<Eigen::Index>(j)]);
  }
  grasp.quality = outcome.quality;
  grasp.contacts = outcome.contacts;
  grasp.label = candidate.label;
  grasp.candidate = index;
  grasp.closings = outcome.closings;
  grasp.backoffs = outcome.backoffs;
  grasp.clearance = outcome.clearance;
  return grasp;
}

/// Executed to a closing on the object, without the hand touching the table.
bool executed(const GraspOutcome& outcome) {
  return outcome.rejected.empty() && outcome.made_contact;
}

/// The request's execution knobs as plan() scores with them: always with epsilon (plan()
/// ignores request.grasp.compute_epsilon; pass 1 turns it off itself).
GraspRequest scoring_request(const PlanRequest& request) {
  GraspRequest grasp = request.grasp;
  grasp.compute_epsilon = true;
  return grasp;
}

GraspRequest execution_request(const PlanRequest& request, const GraspCandidate& candidate,
                               const std::optional<Table>& table,
                               const std::shared_ptr<const ObstacleCloud>& obstacles = nullptr) {
  GraspRequest grasp = scoring_request(request);
  grasp.pregrasp = candidate.pregrasp;
  grasp.pregrasp_dofs.reset();
  grasp.start_pose = candidate.start_pose;
  grasp.mu = request.mu;
  grasp.table = table;
  grasp.obstacles = obstacles;
  return grasp;
}

/// The obstacle of object `index` of the scene (`body`: as planned): the observed points its
/// primitives do not explain and every other observed point; with
/// request.neighbours_as_obstacles also the surface of each other object that owns no observed
/// point (a scene file's objects; a cloud's objects are their points). Null when there is
/// nothing to avoid.
///
/// The unexplained points of the object's own cluster are obstacles, not contacts: they lie
/// beyond the noise margin of every primitive, so the model has no surface there (no normal
/// a friction cone could stand on, no share in the mass properties), and a finger on a handle
/// the model does not know would score a wrench the real object may not give.
std::shared_ptr<const ObstacleCloud> object_obstacles(const Scene& scene, std::size_t index,
                                                      const Object& body,
                                                      const PlanRequest& request) {
  std::vector<Eigen::Vector3d> points;
  std::vector<char> owns_points(scene.objects.size(), 0);
  if (request.observed) {
    points = unexplained_points(*request.observed, static_cast<int>(index), body, request.obstacle);
    for (int owner : request.observed->owner)
      if (owner >= 0 && static_cast<std::size_t>(owner) < owns_points.size())
        owns_points[owner] = 1;
  }
  if (request.neighbours_as_obstacles) {
    // Half a voxel apart: every voxel the surface crosses holds a sample.
    const double spacing = 0.5 * request.obstacle.resolution;
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      if (o == index || owns_points[o]) continue;
      const std::vector<Eigen::Vector3d> surface =
          surface_points(planning_object(scene.objects[o]), spacing);
      points.insert(points.end(), surface.begin(), surface.end());
    }
  }
  if (points.empty()) return nullptr;
  return std::make_shared<const ObstacleCloud>(points, request.obstacle.resolution);
}

/// A candidate executed: approach to contact and close (execute_grasp). A raised top grasp
/// (max_approach set: the heuristic's, and the planner's raised variants) closes where its
/// approach ends even without touching the object first: the thesis's hand closes at the
/// raised pose, it does not descend to the table.
/// `chains`: the closing chains of `collision`, built once for every candidate.
GraspOutcome execute_raised(const GraspObject& object, const HandCollisionModel& collision,
                            const ClosingChains& chains, const GraspCandidate& candidate,
                            const GraspRequest& base) {
  GraspRequest request = base;
  if (candidate.max_approach) request.max_travel = std::max(*candidate.max_approach, 1e-6);
  GraspOutcome outcome = execute_grasp(object, collision, chains, request);
  if (!candidate.max_approach || !outcome.rejected.empty() || outcome.made_contact) return outcome;
  // No contact within max_approach: close at the end of the approach.
  const HandModel& hand = collision.hand();
  const HandState open = hand.state_at(hand.pregrasp(request.pregrasp).dofs);
  ContactWorld world(object, collision, request.table, request.obstacles.get());
  Eigen::Isometry3d pose = request.start_pose;
  pose.translation() += *candidate.max_approach * pose.linear().col(2);
  world.set_configuration(pose, open);
  const CloseResult closed = close_fingers(world, open, close_request_for(request), chains);
  outcome.made_contact = !closed.contacts.empty();
  outcome.final_state = closed.state;
  outcome.dofs = closed.state.dofs();
  outcome.joints = closed.state.joints();
  outcome.palm_pose = pose;
  outcome.contacts = closed.contacts;
  outcome.contact_links = closed.contact_links;
  outcome.quality = grasp_quality(closed.contacts, quality_request_for(object, request));
  outcome.closings = 1;
  outcome.backoffs = 0;
  outcome.travel = *candidate.max_approach;
  outcome.touched_table = closed.touched_table;
  outcome.touched_obstacle = closed.touched_obstacle;
  outcome.clearance =
      world.has_obstacles() ? world.obstacle_clearance() : std::numeric_limits<double>::infinity();
  return outcome;
}

/// The widest object the open hand closes around: the largest distance between two of its
/// fingertips at any of its pre-grasps (the open Barrett hand: about 0.31 m from the finger
/// tips to the thumb tip). CandidateRequest's default when the hand names fewer than two.
double open_hand_span(const HandModel& hand) {
  double span = 0.0;
  for (const PregraspPosture& posture : hand.pregrasps()) {
    const std::vector<Eigen::Isometry3d> poses = hand.link_poses(hand.joint_values(posture.dofs));
    std::vector<Eigen::Vector3d> tips;
    for (std::size_t t = 0; t < hand.fingertips().size(); ++t)
      tips.push_back(hand.fingertip_position(poses, static_cast<int>(t)));
    for (std::size_t a = 0; a < tips.size(); ++a)
      for (std::size_t b = a + 1; b < tips.size(); ++b)
        span = std::max(span, (tips[a] - tips[b]).norm());
  }
  return span > 0.0 ? span : CandidateRequest{}.max_span;
}

/// The hand's pre-grasp for a candidate of pre-grasp `kind`: `kind` when the hand has it, else
/// the hand's first (the parallel-jaw gripper has pinch alone). Candidates name the Barrett's
/// four (docs/design.md section 6) with a palm pose each (palm y = -thumb direction, across the
/// object); another hand closes its own way in the same palm frame. A hand without any keeps
/// `kind` (its execution then fails, naming the pre-grasp).
Pregrasp pregrasp_of(const HandModel& hand, Pregrasp kind) {
  const std::vector<PregraspPosture>& own = hand.pregrasps();
  for (const PregraspPosture& posture : own)
    if (posture.kind == kind) return kind;
  return own.empty() ? kind : own.front().kind;
}

/// The antipodal sampling of a two-jaw hand: the hand's widths, grip point and reach; the
/// plan's density, standoff and table; mu the plan's, else the first fingertip link's
/// material against the object's.
AntipodalRequest two_jaw_request(const Object& object, const std::optional<Table>& table,
                                 const HandModel& hand, const PlanRequest& request) {
  AntipodalRequest base;
  base.density = request.density;
  base.standoff = request.standoff;
  base.sampling_frame = sampling_frame_for(table);
  base.table = table;
  const Material pad =
      hand.links()[static_cast<std::size_t>(hand.fingertips().front().link)].material;
  base.mu = request.mu ? *request.mu : friction_coefficient(pad, object.material);
  return antipodal_request_for(hand, base);
}

/// The planner's candidates of a planning object (see plan_candidates()): Miller's, and for a
/// two-jaw hand the antipodal ones after them. `table`: the planner's (planner_table()).
std::vector<GraspCandidate> object_candidates(const Object& object,
                                              const std::optional<Table>& table,
                                              const HandModel& hand, const PlanRequest& request) {
  CandidateRequest candidate_request;
  candidate_request.density = request.density;
  candidate_request.standoff = request.standoff;
  candidate_request.sampling_frame = sampling_frame_for(table);
  candidate_request.max_span = request.max_span ? *request.max_span : open_hand_span(hand);
  candidate_request.table = table;          // raised variants of top grasps on low objects
  candidate_request.box_face_flips = true;  // the hand's roll matters on flat faces
  candidate_request.small_sphere_wrap_radius = HeuristicRequest{}.small_sphere_radius;
  std::vector<GraspCandidate> candidates = sample_candidates(object, candidate_request);
  if (is_two_jaw(hand)) {
    const std::vector<GraspCandidate> antipodal =
        antipodal_candidates(object, two_jaw_request(object, table, hand, request));
    candidates.insert(candidates.end(), antipodal.begin(), antipodal.end());
  }
  for (GraspCandidate& candidate : candidates)
    candidate.pregrasp = pregrasp_of(hand, candidate.pregrasp);
  return candidates;
}

/// The first two ranking keys of a grasp (ranks_before): force closure, then epsilon.
struct RankKey {
  bool force_closure = false;
  double epsilon = 0.0;
};

RankKey rank_key(const GraspOutcome& outcome) {
  return {outcome.quality.force_closure, outcome.quality.epsilon};
}

/// Whether two keys may swap order once epsilon is recomputed by qhull (pass 1's expanding
/// polytope agrees with it within 1e-9 relative; the band is 1000 times wider). All grasps
/// without force closure tie (epsilon 0): their order is the volume's.
bool may_tie(const RankKey& a, const RankKey& b) {
  if (a.force_closure != b.force_closure) return false;
  return std::abs(a.epsilon - b.epsilon) <= 1e-6 * std::max(a.epsilon, b.epsilon) + 1e-12;
}

/// The kept grasps (indices into outcomes) whose volume the result needs: the top k by
/// (force closure, epsilon, candidate index), every grasp that may tie with the k-th (the
/// volume decides which of them is returned), and every grasp that may tie with the heuristic
/// grasp (the volume decides which ranks first). In the order of `keep`.
std::vector<std::size_t> needing_volume(const std::vector<std::size_t>& keep,
                                        const std::vector<GraspOutcome>& outcomes,
                                        std::size_t top_k,
                                        const std::optional<RankKey>& heuristic) {
  std::vector<std::size_t> order(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) order[k] = k;
  auto before = [&](std::size_t a, std::size_t b) {
    const RankKey x = rank_key(outcomes[keep[a]]);
    const RankKey y = rank_key(outcomes[keep[b]]);
    if (x.force_closure != y.force_closure) return x.force_closure;
    if (x.epsilon != y.epsilon) return x.epsilon > y.epsilon;
    return keep[a] < keep[b];
  };
  std::sort(order.begin(), order.end(), before);
  std::vector<bool> needed(keep.size(), false);
  for (std::size_t r = 0; r < order.size() && r < top_k; ++r) needed[order[r]] = true;
  std::optional<RankKey> boundary;
  if (order.size() > top_k) boundary = rank_key(outcomes[keep[order[top_k - 1]]]);
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const RankKey key = rank_key(outcomes[keep[k]]);
    if ((boundary && may_tie(key, *boundary)) || (heuristic && may_tie(key, *heuristic)))
      needed[k] = true;
  }
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < keep.size(); ++k)
    if (needed[k]) out.push_back(keep[k]);
  return out;
}

/// How many of the nominal ranking's first grasps must be in their right order: the top k,
/// or with robust ranking the pool it re-executes (RobustnessRequest::pool).
std::size_t ranked_count(const PlanRequest& request) {
  const int pool = request.robustness.enabled ? request.robustness.pool : 0;
  return static_cast<std::size_t>(std::max(request.top_k, pool));
}

/// Grasps (indices into outcomes) whose wrench sets are congruent (see wrench_congruence_key())
/// and that are scored alike (see congruence_classes()); maps[m] takes the first member's
/// wrenches to member m's.
struct CongruenceClass {
  std::vector<std::size_t> members;
  std::vector<Eigen::Matrix<double, 6, 6>> maps;
  WrenchCongruenceKey key;  ///< of the first member
};

/// Whether two grasps, by their back-off counts, were scored the same way: a back-off closing
/// skips the hull without force closure (execute_grasp), the first closing does not.
bool scored_alike(int backoffs_a, int backoffs_b) { return (backoffs_a > 0) == (backoffs_b > 0); }

/// The congruence classes of `indices`, each member in the first class whose first member it is
/// congruent with and `alike(first member, member)` holds for (outcome indices: whether the
/// two get the same kind of score), classes and members in the order of `indices`. keys[i]:
/// wrench_congruence_key() of outcome i's contacts (computed once, in pass 1).
template <typename Alike>
std::vector<CongruenceClass> congruence_classes(const std::vector<std::size_t>& indices,
                                                const std::vector<WrenchCongruenceKey>& keys,
                                                const Alike& alike) {
  std::vector<CongruenceClass> classes;
  for (std::size_t i : indices) {
    const WrenchCongruenceKey& key = keys[i];
    bool placed = false;
    for (std::size_t c = 0; c < classes.size() && !placed; ++c) {
      if (alike(classes[c].members.front(), i) && congruent(classes[c].key, key)) {
        classes[c].members.push_back(i);
        classes[c].maps.push_back(congruence_map(classes[c].key, key));
        placed = true;
      }
    }
    if (!placed) classes.push_back({{i}, {Eigen::Matrix<double, 6, 6>::Identity()}, key});
  }
  return classes;
}

/// Gives every member of `group` the quality `shared` of its first member's wrench set (or of
/// a set congruent with it, when group.maps include the map from that set), the nearest facet
/// normal carried over by each member's map. From member `from` on.
void share_quality(const CongruenceClass& group, const GraspQuality& shared, std::size_t from,
                   std::vector<GraspOutcome>& outcomes) {
  for (std::size_t m = from; m < group.members.size(); ++m) {
    GraspQuality quality = shared;
    quality.nearest_facet_normal = group.maps[m] * shared.nearest_facet_normal;  // zero stays 0
    outcomes[group.members[m]].quality = quality;
  }
}

/// Pass 1's epsilon, after every candidate ran with the force-closure decision alone
/// (GraspRequest::compute_epsilon = false): the epsilon and nearest facet of the grasps in
/// `keep` (ascending candidate index), by the expanding polytope (compute_volume = false, as
/// execute_grasp() scores with it), computed once per congruence class of equal force-closure
/// decisions from its first member, the lowest index. Congruent wrench sets have equal epsilon
/// up to roundoff; every member gets the first member's bits, so the result is the same at
/// any thread count and ties within a class are exact.
void score_epsilon_per_class(const std::vector<std::size_t>& keep,
                             const std::vector<WrenchCongruenceKey>& keys,
                             std::vector<GraspOutcome>& outcomes, const GraspObject& object,
                             const PlanRequest& request) {
  GraspRequest grasp = scoring_request(request);
  grasp.compute_volume = false;
  const WrenchSpaceRequest quality_request = quality_request_for(object, grasp);
  const std::vector<CongruenceClass> classes =
      congruence_classes(keep, keys, [&](std::size_t a, std::size_t b) {
        return outcomes[a].quality.force_closure == outcomes[b].quality.force_closure;
      });
  std::vector<GraspQuality> shared(classes.size());
  for_each_index(classes.size(), request.threads, [&](std::size_t c) {
    const GraspOutcome& first = outcomes[classes[c].members.front()];
    WrenchSpaceRequest r = quality_request;
    // Pass 1 decided with this request (compute_epsilon off): the same wrenches.
    r.force_closure_known = first.quality.force_closure;
    shared[c] = grasp_quality(first.contacts, r);
  });
  for (std::size_t c = 0; c < classes.size(); ++c)
    share_quality(classes[c], shared[c], 0, outcomes);
}

/// What plan_object() knows of one object: its planning object and collision
/// body, the hand, the scene and the request.
struct ObjectPlanning {
  const Object& object;  ///< planning_object(): with a box when it has a mesh alone
  const GraspObject& grasp_object;
  const Scene& scene;
  const HandCollisionModel& collision;
  const ClosingChains& chains;
  const PlanRequest& request;
  std::shared_ptr<const ObstacleCloud> obstacles;  ///< object_obstacles(); null: none
  /// The table the planner's candidates are sampled and executed against: the scene's,
  /// raised by PlanRequest::table_clearance (planner_table()). The heuristic keeps the
  /// scene's: it is the thesis's rule.
  std::optional<Table> planner_table;
};

/// The heuristic grasp of the object, executed: into result.heuristic, or why
/// not into result.heuristic_failure.
void execute_heuristic(const ObjectPlanning& p, ObjectPlan& result) {
  const HandModel& hand = p.collision.hand();
  HeuristicRequest heuristic_request;
  heuristic_request.table = p.scene.table;
  heuristic_request.standoff = p.request.standoff;
  if (p.request.view_direction) {
    heuristic_request.view_direction = *p.request.view_direction;
  } else if (p.scene.frame == "camera") {
    const Eigen::Vector3d to_object = p.grasp_object.mass_properties().center_of_mass;
    if (to_object.norm() > 1e-9) heuristic_request.view_direction = to_object;
  }
  GraspCandidate candidate = heuristic_grasp(p.object, heuristic_request);
  candidate.pregrasp = pregrasp_of(hand, candidate.pregrasp);
  const GraspOutcome outcome =
      execute_raised(p.grasp_object, p.collision, p.chains, candidate,
                     execution_request(p.request, candidate, p.scene.table, p.obstacles));
  if (!outcome.rejected.empty()) {
    result.heuristic_failure = outcome.rejected;
  } else if (outcome.touched_table) {
    result.heuristic_failure = "the hand touches the table while closing";
  } else if (!outcome.made_contact) {
    result.heuristic_failure = "the hand does not reach the object";
  } else {
    result.heuristic = planned_grasp(outcome, candidate, hand, GraspMethod::Heuristic, 0);
  }
}

/// Whether plan() keeps an executed outcome: not touching the table, with force
/// closure or asked for without.
bool keeps(const GraspOutcome& outcome, const PlanRequest& request) {
  return executed(outcome) && !outcome.touched_table &&
         (outcome.quality.force_closure || request.include_without_force_closure);
}

/// Pass 1's executions: every candidate, with the force-closure decision alone
/// at every closing (the hull volume costs most of a closing's time, epsilon
/// most of the rest), and the congruence keys of the grasps that may be kept,
/// for both passes' classes (the key depends on the cone edges, centre of mass
/// and max radius only, the same in both).
struct ExecutedCandidates {
  std::vector<GraspOutcome> outcomes;     ///< per candidate
  std::vector<WrenchCongruenceKey> keys;  ///< per candidate; set where keeps() holds
};

ExecutedCandidates execute_with_decision_alone(const ObjectPlanning& p,
                                               const std::vector<GraspCandidate>& candidates,
                                               const WrenchSpaceRequest& key_request) {
  ExecutedCandidates executed_candidates;
  std::vector<GraspOutcome>& outcomes = executed_candidates.outcomes;
  std::vector<WrenchCongruenceKey>& keys = executed_candidates.keys;
  outcomes.resize(candidates.size());
  keys.resize(candidates.size());
  for_each_index(candidates.size(), p.request.threads, [&](std::size_t i) {
    GraspRequest r = execution_request(p.request, candidates[i], p.planner_table, p.obstacles);
    r.compute_volume = false;
    r.compute_epsilon = false;  // the decision alone; epsilon per class below
    outcomes[i] = execute_raised(p.grasp_object, p.collision, p.chains, candidates[i], r);
    if (keeps(outcomes[i], p.request))
      keys[i] = wrench_congruence_key(outcomes[i].contacts, key_request);
  });
  return executed_candidates;
}

/// Counts the closings, start-pose refusals, executions and force closures into `result`
/// (and the force closures touching the table into `table_force_closure`); returns the kept
/// candidates' indices, ascending.
std::vector<std::size_t> count_and_keep(const std::vector<GraspOutcome>& outcomes,
                                        const PlanRequest& request, ObjectPlan& result,
                                        std::size_t& table_force_closure) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const GraspOutcome& outcome = outcomes[i];
    result.closings += static_cast<std::size_t>(outcome.closings);
    // approach_to_contact() words every start-pose refusal so.
    if (outcome.rejected.rfind("start pose in collision", 0) == 0) ++result.start_in_collision;
    if (!executed(outcome)) continue;
    ++result.executed;
    if (outcome.touched_table) {  // the table is an obstacle: rejected
      if (outcome.quality.force_closure) ++table_force_closure;
      continue;
    }
    if (outcome.quality.force_closure) ++result.force_closure;
    if (outcome.quality.force_closure || request.include_without_force_closure) keep.push_back(i);
  }
  return keep;
}

/// Marks the classes congruent with the heuristic grasp (same scoring: both or
/// neither after a back-off) and composes their maps with the map from the
/// heuristic's wrench set: such a class takes the heuristic's quality, scored
/// by the same qhull call on the same kind of contacts, so the two tie exactly
/// and the heuristic ranks first among equals (ranks_before()) instead of by
/// roundoff.
std::vector<bool> congruent_with_heuristic(std::vector<CongruenceClass>& classes,
                                           const std::vector<GraspOutcome>& outcomes,
                                           const PlannedGrasp& heuristic,
                                           const WrenchSpaceRequest& quality_request) {
  std::vector<bool> from_heuristic(classes.size(), false);
  const WrenchCongruenceKey heuristic_congruence =
      wrench_congruence_key(heuristic.contacts, quality_request);
  for (std::size_t c = 0; c < classes.size(); ++c) {
    if (!scored_alike(outcomes[classes[c].members.front()].backoffs, heuristic.backoffs) ||
        !congruent(heuristic_congruence, classes[c].key))
      continue;
    from_heuristic[c] = true;
    const Eigen::Matrix<double, 6, 6> to_first =
        congruence_map(heuristic_congruence, classes[c].key);
    for (Eigen::Matrix<double, 6, 6>& map : classes[c].maps) map = map * to_first;
  }
  return from_heuristic;
}

/// Pass 2: the volume (the second ranking key, and reported) of the grasps that
/// are returned or may tie with them, from the contacts pass 1 stored: the same
/// contacts a re-execution with the volume would find, so the same quality, for
/// one hull each. One hull per congruence class: grasps whose wrench sets are
/// congruent under an orthogonal map of R^6 (wrench_congruence_key(): a
/// rotation or reflection of the grasp about the centre of mass, e.g. the rings
/// of a sphere) have the same force closure, epsilon and volume, so each member
/// gets its class's first grasp's quality (its facet normal carried over by the
/// map). Ties within a class are then exact and fall to the candidate index.
/// Classes are formed in the order of the grasps to rescore: the same at any
/// thread count.
void score_volume_per_class(const std::vector<std::size_t>& keep, const ExecutedCandidates& pass_1,
                            std::vector<GraspOutcome>& outcomes,
                            const std::optional<PlannedGrasp>& heuristic,
                            const WrenchSpaceRequest& quality_request, const PlanRequest& request) {
  std::optional<RankKey> heuristic_key;
  if (heuristic)
    heuristic_key = RankKey{heuristic->quality.force_closure, heuristic->quality.epsilon};
  const std::vector<std::size_t> rescore =
      needing_volume(keep, outcomes, ranked_count(request), heuristic_key);
  std::vector<CongruenceClass> classes =
      congruence_classes(rescore, pass_1.keys, [&](std::size_t a, std::size_t b) {
        return scored_alike(outcomes[a].backoffs, outcomes[b].backoffs);
      });
  const std::vector<bool> from_heuristic =
      heuristic ? congruent_with_heuristic(classes, outcomes, *heuristic, quality_request)
                : std::vector<bool>(classes.size(), false);
  for_each_index(classes.size(), request.threads, [&](std::size_t c) {
    if (from_heuristic[c]) return;
    GraspOutcome& outcome = outcomes[classes[c].members.front()];
    WrenchSpaceRequest r = quality_request;
    // As execute_grasp scores a back-off closing (only force closure can be
    // reported).
    r.skip_hull_without_force_closure = outcome.backoffs > 0;
    outcome.quality = grasp_quality(outcome.contacts, r);
  });
  for (std::size_t c = 0; c < classes.size(); ++c) {
    const CongruenceClass& group = classes[c];
    // Copied: the first member's quality is overwritten in the loop.
    const GraspQuality shared =
        from_heuristic[c] ? heuristic->quality : outcomes[group.members.front()].quality;
    share_quality(group, shared, from_heuristic[c] ? 0 : 1, outcomes);
  }
}

/// The planner's kept grasps, ranked (ranks_before()); counts in
/// result.beat_heuristic those that rank before the heuristic grasp.
std::vector<PlannedGrasp> ranked_planner_grasps(const ObjectPlanning& p, ObjectPlan& result) {
  const HandModel& hand = p.collision.hand();
  const std::vector<GraspCandidate> candidates =
      object_candidates(p.object, p.planner_table, hand, p.request);
  result.candidates = candidates.size();
  const WrenchSpaceRequest key_request =
      quality_request_for(p.grasp_object, scoring_request(p.request));
  ExecutedCandidates pass_1 = execute_with_decision_alone(p, candidates, key_request);
  std::vector<GraspOutcome>& outcomes = pass_1.outcomes;
  std::size_t table_force_closure = 0;
  const std::vector<std::size_t> keep =
      count_and_keep(outcomes, p.request, result, table_force_closure);
  // Epsilon once per congruence class of the kept grasps (the soccer ball's 112
  // force-closure grasps fall in a few classes).
  score_epsilon_per_class(keep, pass_1.keys, outcomes, p.grasp_object, p.request);
  if (p.request.grasp.compute_volume)
    score_volume_per_class(keep, pass_1, outcomes, result.heuristic, key_request, p.request);
  std::vector<PlannedGrasp> kept;
  for (std::size_t i : keep) {
    const GraspOutcome& outcome = outcomes[i];
    if (outcome.quality.force_closure || p.request.include_without_force_closure)
      kept.push_back(planned_grasp(outcome, candidates[i], hand, GraspMethod::Planner, i));
  }
  std::sort(kept.begin(), kept.end(), ranks_before);
  if (kept.empty())
    result.planner_failure =
        planner_failure({result.candidates, result.start_in_collision, result.executed,
                         result.closings, result.force_closure, table_force_closure,
                         p.request.max_span ? *p.request.max_span : open_hand_span(hand)});
  if (result.heuristic)
    for (const PlannedGrasp& g : kept)
      if (ranks_before(g, *result.heuristic)) ++result.beat_heuristic;
  return kept;
}

/// Robust ranking (PlanRequest::robustness): of the nominal ranking's first max(pool, top_k)
/// kept grasps and the heuristic grasp, those that can reach the top k executed on the
/// object's perturbed models (score_robustness()), `kept` re-sorted by ranks_robustly_before()
/// and result.beat_heuristic counted again in that order.
void rank_robustly(std::vector<PlannedGrasp>& kept, const ObjectPlanning& p, std::size_t index,
                   ObjectPlan& result) {
  const RobustnessRequest& robust = p.request.robustness;
  const std::size_t pool = std::min(kept.size(), ranked_count(p.request));
  std::vector<PlannedGrasp*> rescored;
  for (std::size_t i = 0; i < pool; ++i) rescored.push_back(&kept[i]);
  PlannedGrasp* heuristic = result.heuristic ? &*result.heuristic : nullptr;
  GraspRequest grasp = scoring_request(p.request);  // as the candidates were executed
  grasp.mu = p.request.mu;
  grasp.table = p.scene.table;
  grasp.obstacles = p.obstacles;
  GraspRequest heuristic_grasp = grasp;
  // Raised by the margin: a hand link nearer the table than that touches it. The heuristic
  // plans against the table itself, so it meets the whole margin; the planner's grasps keep
  // PlanRequest::table_clearance at zero error, which is that much of the margin already
  // (robust_table_margin()).
  if (grasp.table)
    grasp.table->offset -= planner_detail::robust_table_margin(robust, p.request.table_clearance);
  if (heuristic_grasp.table) heuristic_grasp.table->offset -= robust.table_margin;
  const planner_detail::RobustScene scene{p.grasp_object, p.collision, p.chains, grasp,
                                          &heuristic_grasp};
  const MassProperties& mass = p.grasp_object.mass_properties();
  const planner_detail::Perturbations models = planner_detail::object_perturbations(
      robust, p.object, index, p.request.observed.get(), p.request.obstacle.noise_margin, mass);
  result.robustness_source = models.source;
  if (models.source != "particles")
    result.robustness_spread = RobustSpread{models.request.position_sigma,
                                            models.request.angle_sigma, models.request.size_sigma};
  planner_detail::score_robustness(rescored, heuristic, static_cast<std::size_t>(p.request.top_k),
                                   scene, models.errors, models.request, p.request.threads,
                                   models.objects);
  std::stable_sort(kept.begin(), kept.end(), ranks_robustly_before);
  if (!result.heuristic) return;
  result.beat_heuristic = 0;
  for (const PlannedGrasp& g : kept)
    if (ranks_robustly_before(g, *result.heuristic)) ++result.beat_heuristic;
}

/// The planner's top_k and the heuristic grasp ranked among them, into
/// result.grasps (by the robust order when PlanRequest::robustness is on).
void rank_top_k_with_heuristic(std::vector<PlannedGrasp> kept, const ObjectPlanning& p,
                               std::size_t index, ObjectPlan& result) {
  const PlanRequest& request = p.request;
  result.planner_kept = kept.size();
  if (request.robustness.enabled) rank_robustly(kept, p, index, result);
  if (kept.size() > static_cast<std::size_t>(request.top_k))
    kept.resize(static_cast<std::size_t>(request.top_k));
  result.grasps = std::move(kept);
  if (result.heuristic) {
    result.grasps.push_back(*result.heuristic);
    std::stable_sort(result.grasps.begin(), result.grasps.end(),
                     request.robustness.enabled ? ranks_robustly_before : ranks_before);
  }
}

/// One object planned: the heuristic first (its epsilon decides which planner
/// grasps need their volume), the planner's two passes, then the ranking.
ObjectPlan plan_object(std::size_t index, const Scene& scene, const HandCollisionModel& collision,
                       const ClosingChains& chains, const PlanRequest& request) {
  const Clock::time_point start = Clock::now();
  const Object& input_object = scene.objects[index];
  ObjectPlan result;
  result.name = input_object.name;
  const Object object = planning_object(input_object);
  const GraspObject grasp_object(object);
  const ObjectPlanning planning{object,
                                grasp_object,
                                scene,
                                collision,
                                chains,
                                request,
                                object_obstacles(scene, index, object, request),
                                planner_table(scene.table, request)};
  if (request.method != PlanMethod::Planner) execute_heuristic(planning, result);
  std::vector<PlannedGrasp> kept;
  if (request.method != PlanMethod::Heuristic) kept = ranked_planner_grasps(planning, result);
  rank_top_k_with_heuristic(std::move(kept), planning, index, result);
  result.planning_ms = ms_since(start);
  return result;
}

/// More perturbed models than a plan can afford (each is one execution per re-scored grasp).
constexpr int kMaxRobustSamples = 4096;

/// Whether `T` is finite with a rotation part orthonormal and proper within 1e-6 (and an
/// affine last row): a displacement of a rigid body.
bool is_rigid(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         R.determinant() > 0.0 && T.matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1);
}

void validate_robustness(const RobustnessRequest& robust) {
  if (robust.samples < 1 || robust.samples > kMaxRobustSamples)
    throw InputError("PlanRequest.robustness.samples: must be within [1, " +
                     std::to_string(kMaxRobustSamples) + "], got " +
                     std::to_string(robust.samples));
  if (!(robust.position_sigma.allFinite() && robust.position_sigma.minCoeff() >= 0.0))
    throw InputError("PlanRequest.robustness.position_sigma: must be finite and >= 0, got " +
                     format_number(robust.position_sigma.minCoeff()));
  if (!(std::isfinite(robust.angle_sigma) && robust.angle_sigma >= 0.0))
    throw InputError("PlanRequest.robustness.angle_sigma: must be finite and >= 0, got " +
                     format_number(robust.angle_sigma));
  if (!(robust.quantile >= 0.0 && robust.quantile <= 1.0))
    throw InputError("PlanRequest.robustness.quantile: must be within [0, 1], got " +
                     format_number(robust.quantile));
  if (robust.pool < 1)
    throw InputError("PlanRequest.robustness.pool: must be >= 1, got " +
                     std::to_string(robust.pool));
  if (!(robust.max_failed >= 0.0 && robust.max_failed <= 1.0))
    throw InputError("PlanRequest.robustness.max_failed: must be within [0, 1], got " +
                     format_number(robust.max_failed));
  if (!(std::isfinite(robust.size_sigma) && robust.size_sigma >= 0.0))
    throw InputError("PlanRequest.robustness.size_sigma: must be finite and >= 0, got " +
                     format_number(robust.size_sigma));
  if (!(std::isfinite(robust.table_margin) && robust.table_margin >= 0.0))
    throw InputError("PlanRequest.robustness.table_margin: must be finite and >= 0, got " +
                     format_number(robust.table_margin));
  if (!(robust.stop_error >= 0.0 && robust.stop_error < 0.5))
    throw InputError("PlanRequest.robustness.stop_error: must be within [0, 0.5), got " +
                     format_number(robust.stop_error));
  for (std::size_t o = 0; o < robust.particles.size(); ++o)
    for (std::size_t k = 0; k < robust.particles[o].size(); ++k)
      if (!is_rigid(robust.particles[o][k]))
        throw InputError("PlanRequest.robustness.particles[" + std::to_string(o) + "][" +
                         std::to_string(k) + "]: must be a finite rigid transform");
  if (!(robust.min_p_force_closure >= 0.0 && robust.min_p_force_closure <= 1.0))
    throw InputError("PlanRequest.robustness.min_p_force_closure: must be within [0, 1], got " +
                     format_number(robust.min_p_force_closure));
}

}  // namespace

void validate(const PlanRequest& request) {
  if (request.density < 1 || request.density > 3)
    throw InputError("PlanRequest.density: must be 1, 2 or 3, got " +
                     std::to_string(request.density));
  if (request.top_k < 1)
    throw InputError("PlanRequest.top_k: must be >= 1, got " + std::to_string(request.top_k));
  if (request.mu && !(std::isfinite(*request.mu) && *request.mu > 0.0))
    throw InputError("PlanRequest.mu: must be finite and positive, got " +
                     format_number(*request.mu));
  if (request.threads < 0 || request.threads > kMaxThreads)
    throw InputError("PlanRequest.threads: must be within [0, 256] (0 = all cores), got " +
                     std::to_string(request.threads));
  if (request.grasp.max_backoffs < 0)
    throw InputError("PlanRequest.grasp.max_backoffs: must be >= 0, got " +
                     std::to_string(request.grasp.max_backoffs));
  if (!(std::isfinite(request.standoff) && request.standoff >= 0.0))
    throw InputError("PlanRequest.standoff: must be finite and >= 0, got " +
                     format_number(request.standoff));
  if (request.max_span && !(std::isfinite(*request.max_span) && *request.max_span > 0.0))
    throw InputError("PlanRequest.max_span: must be finite and positive, got " +
                     format_number(*request.max_span));
  if (request.view_direction &&
      !(request.view_direction->allFinite() && request.view_direction->norm() > 1e-12))
    throw InputError("PlanRequest.view_direction: must be finite and non-zero");
  if (!(std::isfinite(request.table_clearance) && request.table_clearance >= 0.0))
    throw InputError("PlanRequest.table_clearance: must be finite and >= 0, got " +
                     format_number(request.table_clearance));
  validate(request.obstacle);
  validate_robustness(request.robustness);
  if (request.observed && request.observed->owner.size() != request.observed->points.size())
    throw InputError("PlanRequest.observed: owner must have one entry per point (" +
                     std::to_string(request.observed->points.size()) + "), got " +
                     std::to_string(request.observed->owner.size()));
}

std::vector<GraspCandidate> plan_candidates(const Object& object, const Scene& scene,
                                            const HandModel& hand, const PlanRequest& request) {
  validate(request);
  return object_candidates(planning_object(object), planner_table(scene.table, request), hand,
                           request);
}

GraspRequest candidate_grasp_request(const GraspCandidate& candidate, const Scene& scene,
                                     const PlanRequest& request) {
  return execution_request(request, candidate, planner_table(scene.table, request));
}

GraspOutcome execute_candidate(const GraspObject& object, const HandCollisionModel& hand,
                               const GraspCandidate& candidate, const GraspRequest& request) {
  return execute_raised(object, hand, ClosingChains(hand), candidate, request);
}

bool ranks_robustly_before(const PlannedGrasp& a, const PlannedGrasp& b) {
  if (a.robustness.has_value() != b.robustness.has_value()) return a.robustness.has_value();
  if (a.robustness) {
    const GraspRobustness& ra = *a.robustness;
    const GraspRobustness& rb = *b.robustness;
    if (ra.shortlisted != rb.shortlisted) return ra.shortlisted;
  }
  return ranks_before(a, b);
}

bool ranks_before(const PlannedGrasp& a, const PlannedGrasp& b) {
  if (a.quality.force_closure != b.quality.force_closure) return a.quality.force_closure;
  if (a.quality.epsilon != b.quality.epsilon) return a.quality.epsilon > b.quality.epsilon;
  if (a.quality.volume != b.quality.volume) return a.quality.volume > b.quality.volume;
  if (a.method != b.method) return a.method == GraspMethod::Heuristic;
  return a.candidate < b.candidate;
}

PlanResult plan(const Scene& scene, const HandModel& hand, const PlanRequest& request) {
  validate(request);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    planner_detail::check_object_limits(scene.objects[i], i);
  if (request.robustness.particles.size() > scene.objects.size())
    throw InputError(
        "PlanRequest.robustness.particles: " + std::to_string(request.robustness.particles.size()) +
        " lists for a scene of " + std::to_string(scene.objects.size()) + " object(s)");
  const Clock::time_point start = Clock::now();
  const HandCollisionModel collision(hand);
  const ClosingChains chains(collision);  // configuration-free: once for every closing
  PlanResult result;
  result.objects.reserve(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    result.objects.push_back(plan_object(o, scene, collision, chains, request));
  result.planning_ms = ms_since(start);
  return result;
}

Comparison compare(const Scene& scene, const HandModel& hand, const PlanRequest& request) {
  PlanRequest both = request;
  both.method = PlanMethod::Both;
  const PlanResult planned = plan(scene, hand, both);
  Comparison comparison;
  comparison.planning_ms = planned.planning_ms;
  for (const ObjectPlan& object : planned.objects) {
    ObjectComparison row;
    row.name = object.name;
    row.heuristic = object.heuristic;
    row.heuristic_failure = object.heuristic_failure;
    row.planner_failure = object.planner_failure;
    for (const PlannedGrasp& g : object.grasps)
      if (g.method == GraspMethod::Planner) {
        row.planner_best = g;
        break;
      }
    row.planner_grasps = object.planner_kept;
    row.beat_heuristic = object.beat_heuristic;
    row.robustness_source = object.robustness_source;
    row.robustness_spread = object.robustness_spread;
    comparison.objects.push_back(std::move(row));
  }
  return comparison;
}

}  // namespace primgrasp
