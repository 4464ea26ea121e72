#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/limits.hpp>
#include <primgrasp/planner/candidates.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <primgrasp/planner/heuristic.hpp>
#include <primgrasp/planner/plan.hpp>
#include <sstream>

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

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string number(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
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
                               const std::optional<Table>& table) {
  GraspRequest grasp = scoring_request(request);
  grasp.pregrasp = candidate.pregrasp;
  grasp.pregrasp_dofs.reset();
  grasp.start_pose = candidate.start_pose;
  grasp.mu = request.mu;
  grasp.table = table;
  return grasp;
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
  ContactWorld world(object, collision, request.table);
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

/// Calls body(i) for i in [0, n) on `threads` workers (0: all cores). Each i writes only its
/// own slot, so the result does not depend on the thread count.
template <typename Body>
void for_each_index(std::size_t n, int threads, const Body& body) {
  if (threads == 1 || n < 2) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                      });
  });
}

/// The hand's pre-grasp for a candidate of pre-grasp `kind`: `kind` when the hand has it, else
/// the hand's first (the parallel-jaw gripper has pinch alone). Candidates name the Barrett's
/// four (design.md section 6) with a palm pose each (palm y = -thumb direction, across the
/// object); another hand closes its own way in the same palm frame. A hand without any keeps
/// `kind` (its execution then fails, naming the pre-grasp).
Pregrasp pregrasp_of(const HandModel& hand, Pregrasp kind) {
  const std::vector<PregraspPosture>& own = hand.pregrasps();
  for (const PregraspPosture& posture : own)
    if (posture.kind == kind) return kind;
  return own.empty() ? kind : own.front().kind;
}

/// The planner's candidates of a planning object (see plan_candidates()).
std::vector<GraspCandidate> object_candidates(const Object& object, const Scene& scene,
                                              const HandModel& hand, const PlanRequest& request) {
  CandidateRequest candidate_request;
  candidate_request.density = request.density;
  candidate_request.standoff = request.standoff;
  candidate_request.sampling_frame = sampling_frame_for(scene.table);
  candidate_request.max_span = request.max_span ? *request.max_span : open_hand_span(hand);
  candidate_request.table = scene.table;    // raised variants of top grasps on low objects
  candidate_request.box_face_flips = true;  // the hand's roll matters on flat faces
  std::vector<GraspCandidate> candidates = sample_candidates(object, candidate_request);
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

ObjectPlan plan_object(const Object& input_object, const Scene& scene,
                       const HandCollisionModel& collision, const ClosingChains& chains,
                       const PlanRequest& request) {
  const Clock::time_point start = Clock::now();
  const HandModel& hand = collision.hand();
  ObjectPlan result;
  result.name = input_object.name;
  const Object object = planning_object(input_object);
  const GraspObject grasp_object(object);

  // The heuristic first: its epsilon decides which planner grasps need their volume.
  if (request.method != PlanMethod::Planner) {
    HeuristicRequest heuristic_request;
    heuristic_request.table = scene.table;
    heuristic_request.standoff = request.standoff;
    if (request.view_direction) {
      heuristic_request.viewing_direction = *request.view_direction;
    } else if (scene.frame == "camera") {
      const Eigen::Vector3d to_object = grasp_object.mass_properties().center_of_mass;
      if (to_object.norm() > 1e-9) heuristic_request.viewing_direction = to_object;
    }
    GraspCandidate candidate = heuristic_grasp(object, heuristic_request);
    candidate.pregrasp = pregrasp_of(hand, candidate.pregrasp);
    const GraspOutcome outcome = execute_raised(grasp_object, collision, chains, candidate,
                                                execution_request(request, candidate, scene.table));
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

  std::vector<PlannedGrasp> kept;
  if (request.method != PlanMethod::Heuristic) {
    const std::vector<GraspCandidate> candidates = object_candidates(object, scene, hand, request);
    result.candidates = candidates.size();
    // Pass 1: every candidate, with the force-closure decision alone at every closing (the hull
    // volume costs most of a closing's time, epsilon most of the rest); then epsilon once per
    // congruence class of the kept grasps (the soccer ball's 112 force-closure grasps fall in a
    // few classes).
    // The congruence keys of the grasps that may be kept, for both passes' classes (the key
    // depends on the cone edges, centre of mass and max radius only, the same in both).
    const WrenchSpaceRequest key_request =
        quality_request_for(grasp_object, scoring_request(request));
    std::vector<GraspOutcome> outcomes(candidates.size());
    std::vector<WrenchCongruenceKey> keys(candidates.size());
    for_each_index(candidates.size(), request.threads, [&](std::size_t i) {
      GraspRequest r = execution_request(request, candidates[i], scene.table);
      r.compute_volume = false;
      r.compute_epsilon = false;  // the decision alone; epsilon per class below
      outcomes[i] = execute_raised(grasp_object, collision, chains, candidates[i], r);
      const GraspOutcome& outcome = outcomes[i];
      if (executed(outcome) && !outcome.touched_table &&
          (outcome.quality.force_closure || request.include_without_force_closure))
        keys[i] = wrench_congruence_key(outcome.contacts, key_request);
    });
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const GraspOutcome& outcome = outcomes[i];
      result.closings += static_cast<std::size_t>(outcome.closings);
      if (!executed(outcome)) continue;
      ++result.executed;
      if (outcome.touched_table) continue;  // the table is an obstacle: rejected
      if (outcome.quality.force_closure) ++result.force_closure;
      if (outcome.quality.force_closure || request.include_without_force_closure) keep.push_back(i);
    }
    score_epsilon_per_class(keep, keys, outcomes, grasp_object, request);
    // Pass 2: the volume (the second ranking key, and reported) of the grasps that are
    // returned or may tie with them, from the contacts pass 1 stored: the same contacts a
    // re-execution with the volume would find, so the same quality, for one hull each.
    if (request.grasp.compute_volume) {
      std::optional<RankKey> heuristic_key;
      if (result.heuristic)
        heuristic_key =
            RankKey{result.heuristic->quality.force_closure, result.heuristic->quality.epsilon};
      const std::vector<std::size_t> rescore =
          needing_volume(keep, outcomes, static_cast<std::size_t>(request.top_k), heuristic_key);
      const WrenchSpaceRequest& quality_request = key_request;
      // One hull per congruence class: grasps whose wrench sets are congruent under an
      // orthogonal map of R^6 (wrench_congruence_key(): a rotation or reflection of the grasp
      // about the centre of mass, e.g. the rings of a sphere) have the same force closure,
      // epsilon and volume, so each member gets its class's first grasp's quality (its facet
      // normal carried over by the map). Ties within a class are then exact and fall to the
      // candidate index. Classes are formed in the order of `rescore`: the same at any
      // thread count.
      // A class congruent with the heuristic grasp (same scoring: both or neither after a
      // back-off) takes the heuristic's quality, scored by the same qhull call on the same
      // kind of contacts: the two then tie exactly, and the heuristic ranks first among
      // equals (ranks_before()) instead of by roundoff.
      std::vector<CongruenceClass> classes =
          congruence_classes(rescore, keys, [&](std::size_t a, std::size_t b) {
            return scored_alike(outcomes[a].backoffs, outcomes[b].backoffs);
          });
      std::vector<bool> from_heuristic(classes.size(), false);
      if (result.heuristic) {
        const WrenchCongruenceKey heuristic_congruence =
            wrench_congruence_key(result.heuristic->contacts, quality_request);
        for (std::size_t c = 0; c < classes.size(); ++c) {
          if (!scored_alike(outcomes[classes[c].members.front()].backoffs,
                            result.heuristic->backoffs) ||
              !congruent(heuristic_congruence, classes[c].key))
            continue;
          from_heuristic[c] = true;
          const Eigen::Matrix<double, 6, 6> to_first =
              congruence_map(heuristic_congruence, classes[c].key);
          for (Eigen::Matrix<double, 6, 6>& map : classes[c].maps) map = map * to_first;
        }
      }
      for_each_index(classes.size(), request.threads, [&](std::size_t c) {
        if (from_heuristic[c]) return;
        GraspOutcome& outcome = outcomes[classes[c].members.front()];
        WrenchSpaceRequest r = quality_request;
        // As execute_grasp scores a back-off closing (only force closure can be reported).
        r.skip_hull_without_force_closure = outcome.backoffs > 0;
        outcome.quality = grasp_quality(outcome.contacts, r);
      });
      for (std::size_t c = 0; c < classes.size(); ++c) {
        const CongruenceClass& group = classes[c];
        // Copied: the first member's quality is overwritten in the loop.
        const GraspQuality shared =
            from_heuristic[c] ? result.heuristic->quality : outcomes[group.members.front()].quality;
        share_quality(group, shared, from_heuristic[c] ? 0 : 1, outcomes);
      }
    }
    for (std::size_t i : keep) {
      const GraspOutcome& outcome = outcomes[i];
      if (outcome.quality.force_closure || request.include_without_force_closure)
        kept.push_back(planned_grasp(outcome, candidates[i], hand, GraspMethod::Planner, i));
    }
    std::sort(kept.begin(), kept.end(), ranks_before);
    if (result.heuristic)
      for (const PlannedGrasp& g : kept)
        if (ranks_before(g, *result.heuristic)) ++result.beat_heuristic;
  }

  result.planner_kept = kept.size();
  if (kept.size() > static_cast<std::size_t>(request.top_k))
    kept.resize(static_cast<std::size_t>(request.top_k));
  result.grasps = std::move(kept);
  if (result.heuristic) {
    result.grasps.push_back(*result.heuristic);
    std::stable_sort(result.grasps.begin(), result.grasps.end(), ranks_before);
  }
  result.planning_ms = ms_since(start);
  return result;
}

}  // namespace

void validate(const PlanRequest& request) {
  if (request.density < 1 || request.density > 3)
    throw InputError("PlanRequest.density: must be 1, 2 or 3, got " +
                     std::to_string(request.density));
  if (request.top_k < 1)
    throw InputError("PlanRequest.top_k: must be >= 1, got " + std::to_string(request.top_k));
  if (request.mu && !(std::isfinite(*request.mu) && *request.mu > 0.0))
    throw InputError("PlanRequest.mu: must be finite and positive, got " + number(*request.mu));
  if (request.threads < 0 || request.threads > kMaxThreads)
    throw InputError("PlanRequest.threads: must be within [0, 256] (0 = all cores), got " +
                     std::to_string(request.threads));
  if (!(std::isfinite(request.standoff) && request.standoff >= 0.0))
    throw InputError("PlanRequest.standoff: must be finite and >= 0, got " +
                     number(request.standoff));
  if (request.max_span && !(std::isfinite(*request.max_span) && *request.max_span > 0.0))
    throw InputError("PlanRequest.max_span: must be finite and positive, got " +
                     number(*request.max_span));
  if (request.view_direction &&
      !(request.view_direction->allFinite() && request.view_direction->norm() > 1e-12))
    throw InputError("PlanRequest.view_direction: must be finite and non-zero");
}

std::vector<GraspCandidate> plan_candidates(const Object& object, const Scene& scene,
                                            const HandModel& hand, const PlanRequest& request) {
  validate(request);
  return object_candidates(planning_object(object), scene, hand, request);
}

GraspRequest candidate_grasp_request(const GraspCandidate& candidate, const Scene& scene,
                                     const PlanRequest& request) {
  return execution_request(request, candidate, scene.table);
}

GraspOutcome execute_candidate(const GraspObject& object, const HandCollisionModel& hand,
                               const GraspCandidate& candidate, const GraspRequest& request) {
  return execute_raised(object, hand, ClosingChains(hand), candidate, request);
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
  const Clock::time_point start = Clock::now();
  const HandCollisionModel collision(hand);
  const ClosingChains chains(collision);  // configuration-free: once for every closing
  PlanResult result;
  result.objects.reserve(scene.objects.size());
  for (const Object& object : scene.objects)
    result.objects.push_back(plan_object(object, scene, collision, chains, request));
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
    for (const PlannedGrasp& g : object.grasps)
      if (g.method == GraspMethod::Planner) {
        row.planner_best = g;
        break;
      }
    row.planner_grasps = object.planner_kept;
    row.beat_heuristic = object.beat_heuristic;
    comparison.objects.push_back(std::move(row));
  }
  return comparison;
}

}  // namespace primgrasp
