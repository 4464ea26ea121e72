#include "robust_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <primgrasp/objects/overloaded.hpp>
#include <primgrasp/objects/seed_mix.hpp>
#include <random>

#include "approach_to_contact.hpp"
#include "for_each_index.hpp"

namespace primgrasp::planner_detail {

namespace {

/// A standard normal variate by Box-Muller from the generator's raw bits: the standard
/// library's normal_distribution differs between implementations, and the perturbations must
/// be the same everywhere for the same seed.
double standard_normal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Eigen::Vector3d normal_vector(std::mt19937_64& rng, const Eigen::Vector3d& sigma) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = sigma[i] * standard_normal(rng);
  return v;
}

/// Whether two contact sets are the same bit for bit.
bool same_contacts(const std::vector<Contact>& a, const std::vector<Contact>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].link != b[i].link || a[i].position != b[i].position || a[i].normal != b[i].normal ||
        a[i].mu != b[i].mu || a[i].tangent != b[i].tangent)
      return false;
  return true;
}

/// How far past its planned pose (m) the hand may go on looking for the object: the object
/// may lie that much further than planned along the approach.
constexpr double kReachBeyond = 0.02;

/// The planned approach of a grasp: from its start (the way the hand came, approach_travel
/// back along its +z) to `reach` along +z, past the planned pose by its back-offs and
/// kReachBeyond.
struct ApproachPath {
  Eigen::Isometry3d start;
  Eigen::Isometry3d planned;
  double reach = 0.0;  ///< m along the palm's +z from `start`, > 0
};

ApproachPath planned_path(const PlannedGrasp& grasp, const GraspRequest& knobs) {
  ApproachPath path;
  const double travel = std::max(grasp.approach_travel, 0.0);
  path.planned = grasp.pose;
  path.start = grasp.pose;
  path.start.translation() -= travel * grasp.pose.linear().col(2);
  path.reach = travel + grasp.backoffs * knobs.backoff_step + kReachBeyond;
  return path;
}

/// The travel of the guarded move along `path` (displaced by `error` unless `identity`): to
/// the first contact with the object, `reach` without one; nullopt when the hand starts in
/// collision or meets the table. `world` is left posed at its end.
std::optional<double> guarded_travel(ContactWorld& world, const HandState& open,
                                     const ApproachPath& path, const Eigen::Isometry3d& error,
                                     bool identity, double contact_band) {
  ApproachRequest request;
  request.contact_band = contact_band;
  request.max_travel = path.reach;
  const Eigen::Isometry3d start = identity ? path.start : error * path.start;
  const ApproachResult approach = approach_to_contact(world, open, start, request);
  if (!approach.rejected.empty()) return std::nullopt;
  return approach.made_contact ? approach.travel : path.reach;
}

/// The table plane (n.x + offset = 0) moved by `error`: (R n).x + offset - (R n).t = 0.
std::optional<Table> displaced(const std::optional<Table>& table, const Eigen::Isometry3d& error) {
  if (!table) return table;
  Table moved = *table;
  moved.normal = error.linear() * table->normal;
  moved.offset = table->offset - moved.normal.dot(error.translation());
  return moved;
}

}  // namespace

double robust_table_margin(const RobustnessRequest& request, double table_clearance) {
  return std::max(0.0, request.table_margin - table_clearance);
}

std::vector<Eigen::Isometry3d> hand_errors(const RobustnessRequest& request,
                                           std::size_t object_index,
                                           const Eigen::Vector3d& centre) {
  std::vector<Eigen::Isometry3d> errors(static_cast<std::size_t>(std::max(request.samples, 0)),
                                        Eigen::Isometry3d::Identity());
  const Eigen::Vector3d angle_sigma = Eigen::Vector3d::Constant(request.angle_sigma);
  if (request.position_sigma.isZero(0.0) && request.angle_sigma == 0.0) return errors;
  for (std::size_t s = 0; s < errors.size(); ++s) {
    std::mt19937_64 rng(mix_seed(mix_seed(mix_seed(request.seed) ^ object_index) ^ s));
    const Eigen::Vector3d rotation = normal_vector(rng, angle_sigma);
    const Eigen::Vector3d shift = normal_vector(rng, request.position_sigma);
    const double angle = rotation.norm();
    const Eigen::Matrix3d R = angle > 0.0
                                  ? Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix()
                                  : Eigen::Matrix3d::Identity();
    // p -> centre + R (p - centre) + shift: the hand turned about the object's centre.
    errors[s].linear() = R;
    errors[s].translation() = centre - R * centre + shift;
  }
  return errors;
}

std::optional<RobustnessRequest> object_spread(const RobustnessRequest& request, const Object& body,
                                               std::size_t object_index,
                                               const ObservedPoints* observed, double noise_margin,
                                               double max_radius) {
  if (!request.spread_from_fit || !observed) return std::nullopt;
  double sum_squares = 0.0;
  std::size_t explained = 0;
  for (std::size_t i = 0; i < observed->points.size(); ++i) {
    if (observed->owner[i] != static_cast<int>(object_index)) continue;
    const double d = signed_distance(body, observed->points[i]);
    if (std::abs(d) > noise_margin) continue;  // an obstacle, not the fit's residual
    sum_squares += d * d;
    ++explained;
  }
  if (explained == 0) return std::nullopt;
  RobustnessRequest spread = request;
  const double rms = std::sqrt(sum_squares / static_cast<double>(explained));
  spread.position_sigma = Eigen::Vector3d::Constant(rms);
  spread.angle_sigma = max_radius > 0.0 ? rms / max_radius : 0.0;
  spread.size_sigma = rms;     // each fitted face lies as far off as its points scatter
  spread.object_error = true;  // the fit's error is the object's
  return spread;
}

namespace {

/// The smallest share of a dimension a resized primitive keeps (resized_objects()).
constexpr double kMinSizeShare = 0.25;

/// `size` with its two ends moved out by `near` and `far`: the new size, kept at least
/// kMinSizeShare of `size` about the moved ends' middle, and how far that middle moved
/// towards `far`.
std::pair<double, double> moved_ends(double size, double near, double far) {
  return {std::max(size + near + far, kMinSizeShare * size), 0.5 * (far - near)};
}

/// `primitive` with each face moved out along its normal by its own N(0, sigma) of `rng`.
Primitive resized(const Primitive& primitive, std::mt19937_64& rng, double sigma) {
  auto face = [&] { return sigma * standard_normal(rng); };
  auto radius = [&](double r) { return std::max(r + face(), kMinSizeShare * r); };
  return std::visit(Overloaded{[&](Sphere s) -> Primitive {
                                 s.radius = radius(s.radius);
                                 return s;
                               },
                               [&](Cylinder c) -> Primitive {
                                 c.radius = radius(c.radius);
                                 const double bottom = face(), top = face();
                                 const auto [height, shift] = moved_ends(c.height, bottom, top);
                                 c.height = height;
                                 c.center += shift * c.axis;
                                 return c;
                               },
                               [&](Cone c) -> Primitive {
                                 // The near cap moves towards the apex, at most to it; the far cap
                                 // away from it.
                                 const double near = std::min(face(), c.offset), far = face();
                                 const auto [height, shift] = moved_ends(c.height, near, far);
                                 c.offset = std::max(
                                     c.offset + 0.5 * c.height + shift - 0.5 * height, 0.0);
                                 c.height = height;
                                 return c;
                               },
                               [&](Box b) -> Primitive {
                                 const Eigen::Matrix3d axes = b.orientation.toRotationMatrix();
                                 for (int k = 0; k < 3; ++k) {
                                   const double low = face(), high = face();
                                   const auto [size, shift] = moved_ends(b.size[k], low, high);
                                   b.size[k] = size;
                                   b.center += shift * axes.col(k);
                                 }
                                 return b;
                               },
                               [&](const PlanePatch& p) -> Primitive { return p; }},
                    primitive);
}

}  // namespace

std::vector<GraspObject> resized_objects(const RobustnessRequest& request, const Object& body,
                                         std::size_t object_index) {
  std::vector<GraspObject> objects;
  const bool has_faces =
      std::any_of(body.primitives.begin(), body.primitives.end(),
                  [](const Primitive& p) { return !std::holds_alternative<PlanePatch>(p); });
  if (request.size_sigma == 0.0 || body.mesh || !has_faces) return objects;
  for (std::size_t s = 0; s < static_cast<std::size_t>(std::max(request.samples, 0)); ++s) {
    // Its own stream beside hand_errors()'s (seed, object, sample) one.
    std::mt19937_64 rng(
        mix_seed(mix_seed(mix_seed(mix_seed(request.seed) ^ object_index) ^ s) ^ 1));
    Object model = body;
    for (Primitive& primitive : model.primitives)
      primitive = resized(primitive, rng, request.size_sigma);
    objects.emplace_back(model);
  }
  return objects;
}

namespace {

/// `samples` of an object's particles, evenly spaced over them (repeated when there are
/// fewer), as the hand's displacements. An identity particle stays the identity exactly (the
/// nominal model), which inverse() would keep too, but the exactness is asserted by a test.
std::vector<Eigen::Isometry3d> particle_errors(const std::vector<Eigen::Isometry3d>& particles,
                                               int samples) {
  std::vector<Eigen::Isometry3d> errors;
  const std::size_t n = particles.size();
  for (std::size_t s = 0; s < static_cast<std::size_t>(std::max(samples, 0)); ++s) {
    const Eigen::Isometry3d& particle = particles[s * n / static_cast<std::size_t>(samples)];
    errors.push_back(particle.matrix() == Eigen::Matrix4d::Identity() ? particle
                                                                      : particle.inverse());
  }
  return errors;
}

}  // namespace

Perturbations object_perturbations(const RobustnessRequest& request, const Object& body,
                                   std::size_t object_index, const ObservedPoints* observed,
                                   double noise_margin, const MassProperties& mass) {
  Perturbations result;
  if (object_index < request.particles.size() && !request.particles[object_index].empty()) {
    result.request = request;
    result.request.object_error = true;
    result.errors = particle_errors(request.particles[object_index], request.samples);
    result.source = "particles";
    return result;
  }
  const std::optional<RobustnessRequest> fit =
      object_spread(request, body, object_index, observed, noise_margin, mass.max_radius);
  result.request = fit ? *fit : request;
  result.source = fit ? "fit" : "pose_sigma";
  result.errors = hand_errors(result.request, object_index, mass.center_of_mass);
  result.objects = resized_objects(result.request, body, object_index);
  return result;
}

std::optional<double> reference_travel(const RobustScene& scene, const PlannedGrasp& grasp) {
  const HandModel& hand = scene.collision.hand();
  const HandState open = hand.state_at(hand.pregrasp(grasp.pregrasp).dofs);
  ContactWorld world(scene.object, scene.collision, scene.grasp.table, scene.grasp.obstacles.get());
  return guarded_travel(world, open, planned_path(grasp, scene.grasp),
                        Eigen::Isometry3d::Identity(), true, scene.grasp.contact_band);
}

SampleScore execute_perturbed(const RobustScene& scene, const PlannedGrasp& grasp,
                              const Eigen::Isometry3d& error,
                              const std::optional<double>& reference, bool object_error,
                              bool need_epsilon) {
  const HandModel& hand = scene.collision.hand();
  const bool identity = error.matrix() == Eigen::Matrix4d::Identity();
  const ApproachPath path = planned_path(grasp, scene.grasp);
  const HandState open = hand.state_at(hand.pregrasp(grasp.pregrasp).dofs);
  const std::optional<Table> table =
      object_error && !identity ? displaced(scene.grasp.table, error) : scene.grasp.table;
  ContactWorld world(scene.object, scene.collision, table, scene.grasp.obstacles.get());
  const std::optional<double> travel =
      guarded_travel(world, open, path, error, identity, scene.grasp.contact_band);
  SampleScore score;
  if (!travel || !reference) {
    score.failed = true;
    return score;
  }
  // The planned pose, displaced, moved along the approach by how much sooner or later the
  // hand met the object than in the nominal model: it keeps its planned relation to the
  // object along the approach (a guarded move, or the closing fingers drawing the object to
  // the palm), while the error across it stays. With no error it is the planned pose, bit
  // for bit.
  Eigen::Isometry3d pose = identity ? path.planned : error * path.planned;
  pose.translation() += (*travel - *reference) * pose.linear().col(2);
  world.set_configuration(pose, open);
  CloseRequest close = close_request_for(scene.grasp);
  close.stop_at_table = true;  // a sample on the table fails whatever else the fingers touch
  const CloseResult closed = close_fingers(world, open, close, scene.chains);
  if (closed.touched_table || closed.contacts.empty()) {
    score.failed = true;
    return score;
  }
  if (same_contacts(closed.contacts, grasp.contacts)) {
    score.force_closure = grasp.quality.force_closure;
    score.epsilon = grasp.quality.force_closure ? grasp.quality.epsilon : 0.0;
    return score;
  }
  GraspRequest quality = scene.grasp;
  quality.compute_volume = false;  // epsilon alone: the volume is not a robust key
  // Without epsilon the expanding polytope stops once it proves force closure: the same
  // decision (WrenchSpaceRequest::compute_epsilon), a fraction of the cost.
  quality.compute_epsilon = need_epsilon;
  const GraspQuality q = grasp_quality(closed.contacts, quality_request_for(scene.object, quality));
  score.force_closure = q.force_closure;
  score.epsilon = q.force_closure ? q.epsilon : 0.0;
  return score;
}

GraspRobustness summarise(const std::vector<SampleScore>& scores, double quantile) {
  GraspRobustness robustness;
  robustness.samples = static_cast<int>(scores.size());
  if (scores.empty()) return robustness;
  std::vector<double> epsilons;
  int closures = 0;
  for (const SampleScore& s : scores) {
    robustness.failed += s.failed ? 1 : 0;
    closures += s.force_closure ? 1 : 0;
    epsilons.push_back(s.epsilon);
  }
  robustness.p_force_closure = static_cast<double>(closures) / static_cast<double>(scores.size());
  std::sort(epsilons.begin(), epsilons.end());
  const double h = quantile * static_cast<double>(epsilons.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, epsilons.size() - 1);
  robustness.epsilon_q25 =
      epsilons[lo] + (h - static_cast<double>(lo)) * (epsilons[hi] - epsilons[lo]);
  return robustness;
}

namespace {

/// The shortlist's bar in counts of `samples` (RobustnessRequest::min_p_force_closure and
/// max_failed): at least `closures` samples with force closure, at most `failures` failed.
struct Bar {
  int closures = 0;
  int failures = 0;
};

Bar bar_of(const RobustnessRequest& request, std::size_t samples) {
  const double n = static_cast<double>(samples);
  // The 1e-9 keeps a bar that is an exact share of n (0.75 of 16) from rounding past it.
  return {static_cast<int>(std::ceil(request.min_p_force_closure * n - 1e-9)),
          static_cast<int>(std::floor(request.max_failed * n + 1e-9))};
}

/// Wald's sequential probability ratio test of a grasp's failed share
/// (RobustnessRequest::stop_error): each sample adds its log likelihood ratio of a bad share
/// (1.6 max_failed) to a good one (max_failed / 2.5); the test stops good at `accept`, bad at
/// `reject`. Inexact by design: it trades the error rate for samples, as a robot's trials would.
struct WaldTest {
  double pass = 0.0;    ///< a sample that did not fail: log((1 - p1) / (1 - p0)) < 0
  double fail = 0.0;    ///< a failed sample: log(p1 / p0) > 0
  double accept = 0.0;  ///< log(error / (1 - error))
  double reject = 0.0;  ///< log((1 - error) / error)
};

std::optional<WaldTest> wald_test(const RobustnessRequest& request) {
  const double p0 = request.max_failed / 2.5, p1 = 1.6 * request.max_failed;
  const double error = request.stop_error;
  if (error <= 0.0 || p0 <= 0.0 || p1 >= 1.0) return std::nullopt;
  return WaldTest{std::log((1.0 - p1) / (1.0 - p0)), std::log(p1 / p0),
                  std::log(error / (1.0 - error)), std::log((1.0 - error) / error)};
}

/// The fewest samples with epsilon 0 that fix the `quantile` of `samples` epsilons at 0
/// (summarise()'s upper order statistic, plus one), and of any fewer samples too: the order
/// statistics of fewer samples are no higher.
int zeros_fixing_quantile(double quantile, std::size_t samples) {
  if (samples == 0) return 0;
  const double h = quantile * static_cast<double>(samples - 1);
  const std::size_t hi = std::min(static_cast<std::size_t>(std::floor(h)) + 1, samples - 1);
  return static_cast<int>(hi) + 1;
}

/// One grasp's sequential test: its samples executed in order until the rest can no longer
/// change whether it clears a Bar, or (with a WaldTest) until Wald's test decides it.
class SequentialTest {
 public:
  SequentialTest(const RobustScene& scene, const PlannedGrasp& grasp,
                 const std::vector<Eigen::Isometry3d>& errors,
                 const std::vector<GraspObject>& resized, const RobustnessRequest& request,
                 const std::optional<WaldTest>& wald)
      : scene_(scene),
        grasp_(grasp),
        errors_(errors),
        resized_(resized),
        object_error_(request.object_error),
        wald_(wald),
        zeros_fixing_quantile_(zeros_fixing_quantile(request.quantile, errors.size())) {}

  /// Executes samples until clears(bar) is certain (without a bar, all of them), or until
  /// more than `max_failures` of them failed.
  void run(const std::optional<Bar>& bar, int max_failures = std::numeric_limits<int>::max()) {
    if (scores_.empty() && !errors_.empty()) reference_ = reference_travel(scene_, grasp_);
    while (scores_.size() < errors_.size() && !(bar && decided(*bar)) &&
           failures_ <= max_failures) {
      // Once enough samples have epsilon 0 the quantile is 0 whatever the rest give: their
      // force closure alone still counts (p_force_closure), their epsilon is left 0.
      const bool need_epsilon = zeros_ < zeros_fixing_quantile_;
      const std::size_t i = scores_.size();
      const RobustScene sample = resized_.empty() ? scene_
                                                  : RobustScene{resized_[i], scene_.collision,
                                                                scene_.chains, scene_.grasp};
      const SampleScore s =
          execute_perturbed(sample, grasp_, errors_[i], reference_, object_error_, need_epsilon);
      closures_ += s.force_closure ? 1 : 0;
      failures_ += s.failed ? 1 : 0;
      zeros_ += s.epsilon == 0.0 ? 1 : 0;
      scores_.push_back(s);
    }
  }
  bool clears(const Bar& bar) const {
    if (verdict_) return *verdict_;
    return closures_ >= bar.closures && failures_ <= bar.failures;
  }
  int closures() const { return closures_; }
  int failures() const { return failures_; }
  const std::vector<SampleScore>& scores() const { return scores_; }

 private:
  /// Whether the remaining samples can no longer change clears(bar), or Wald's test has
  /// decided it (then its verdict is clears()); never before the first sample, so that every
  /// executed grasp reports a probability.
  bool decided(const Bar& bar) {
    if (scores_.empty()) return false;
    const int remaining = static_cast<int>(errors_.size() - scores_.size());
    const bool certain_in = closures_ >= bar.closures && failures_ + remaining <= bar.failures;
    const bool certain_out = closures_ + remaining < bar.closures || failures_ > bar.failures;
    if (certain_in || certain_out) return true;
    if (!wald_) return false;
    const int passed = static_cast<int>(scores_.size()) - failures_;
    const double ratio = failures_ * wald_->fail + passed * wald_->pass;
    if (ratio >= wald_->reject) verdict_ = false;
    // Good on the failed share: shortlisted once the closures' bar is met too.
    if (ratio <= wald_->accept && closures_ >= bar.closures) verdict_ = true;
    return verdict_.has_value();
  }

  const RobustScene& scene_;
  const PlannedGrasp& grasp_;
  const std::vector<Eigen::Isometry3d>& errors_;
  const std::vector<GraspObject>& resized_;  ///< empty, or the object's model per error
  bool object_error_;
  std::optional<WaldTest> wald_;
  int zeros_fixing_quantile_;    ///< zeros_fixing_quantile() of all the samples
  std::optional<bool> verdict_;  ///< Wald's test's decision, once it made one
  std::optional<double> reference_;
  std::vector<SampleScore> scores_;
  int closures_ = 0;
  int failures_ = 0;
  int zeros_ = 0;  ///< samples with epsilon 0: failed, or without force closure
};

/// How many tests the fallback completes first (complete_fallback()): a fixed count, so that
/// what the others execute does not depend on the thread count.
constexpr std::size_t kFallbackPilots = 2;

/// When no grasp clears the bar, the first `n` tests run on for best_of(): the kFallbackPilots
/// with the lowest failed share so far (ties: more samples, then the nominal order) complete
/// their samples first; every other test then stops once its failures exceed the fewest of a
/// pilot's, since it can no longer be among the best (exact: best_of() gives the same).
void complete_fallback(std::vector<SequentialTest>& tests, std::size_t n, int threads) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  auto promising = [&](std::size_t a, std::size_t b) {
    const SequentialTest& ta = tests[a];
    const SequentialTest& tb = tests[b];
    // Cross-multiplied shares: exact, and a test without samples counts as none failed.
    const std::size_t na = ta.scores().size(), nb = tb.scores().size();
    const std::size_t fa = static_cast<std::size_t>(ta.failures()) * nb;
    const std::size_t fb = static_cast<std::size_t>(tb.failures()) * na;
    if (fa != fb) return fa < fb;
    if (na != nb) return na > nb;
    return a < b;
  };
  const std::size_t pilots = std::min(kFallbackPilots, n);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(pilots), order.end(),
                    promising);
  for_each_index(pilots, threads, [&](std::size_t i) { tests[order[i]].run(std::nullopt); });
  int fewest = std::numeric_limits<int>::max();
  for (std::size_t i = 0; i < pilots; ++i) fewest = std::min(fewest, tests[order[i]].failures());
  for_each_index(n - pilots, threads,
                 [&](std::size_t i) { tests[order[pilots + i]].run(std::nullopt, fewest); });
}

/// When no grasp clears the bar: those of the first `n` tests (complete_fallback() run) with
/// the fewest failed samples, and of them the most closures, if any has a closure.
std::vector<bool> best_of(const std::vector<SequentialTest>& tests, std::size_t n) {
  auto better = [](const SequentialTest& a, const SequentialTest& b) {
    if (a.failures() != b.failures()) return a.failures() < b.failures();
    return a.closures() > b.closures();
  };
  std::vector<bool> best(n, false);
  if (n == 0) return best;
  const auto end = tests.begin() + static_cast<std::ptrdiff_t>(n);
  const SequentialTest& top = *std::min_element(tests.begin(), end, better);
  for (std::size_t i = 0; i < n; ++i) best[i] = top.closures() > 0 && !better(top, tests[i]);
  return best;
}

}  // namespace

void score_robustness(const std::vector<PlannedGrasp*>& grasps, PlannedGrasp* heuristic,
                      std::size_t top_k, const RobustScene& scene,
                      const std::vector<Eigen::Isometry3d>& errors,
                      const RobustnessRequest& request, int threads,
                      const std::vector<GraspObject>& resized) {
  std::vector<PlannedGrasp*> order = grasps;
  if (heuristic) order.insert(order.begin(), heuristic);  // always scored: in the first wave
  std::vector<SequentialTest> tests;
  tests.reserve(order.size());
  const std::optional<WaldTest> wald = wald_test(request);
  const RobustScene heuristic_scene{scene.object, scene.collision, scene.chains,
                                    scene.heuristic_grasp ? *scene.heuristic_grasp : scene.grasp};
  for (PlannedGrasp* g : order)
    tests.emplace_back(g == heuristic ? heuristic_scene : scene, *g, errors, resized, request,
                       wald);
  const Bar bar = bar_of(request, errors.size());

  // Waves in the nominal order, each as many grasps as the top k still lacks: a grasp after
  // the k-th shortlisted one cannot reach the top k. The waves depend on results alone, not
  // on the threads, and a test's samples run in order inside one task.
  std::size_t next = 0, listed = 0, planner_listed = 0;
  while (next < order.size() && planner_listed < top_k) {
    std::size_t wave = top_k - planner_listed + (next == 0 && heuristic ? 1 : 0);
    wave = std::min(wave, order.size() - next);
    for_each_index(wave, threads, [&](std::size_t i) { tests[next + i].run(bar); });
    for (std::size_t i = next; i < next + wave; ++i)
      if (tests[i].clears(bar)) {
        ++listed;
        if (order[i] != heuristic) ++planner_listed;
      }
    next += wave;
  }
  std::vector<bool> on_list(next, false);
  if (listed == 0) {
    complete_fallback(tests, next, threads);
    on_list = best_of(tests, next);
  } else {
    for (std::size_t i = 0; i < next; ++i) on_list[i] = tests[i].clears(bar);
  }
  for (std::size_t i = 0; i < next; ++i) {
    order[i]->robustness = summarise(tests[i].scores(), request.quantile);
    order[i]->robustness->shortlisted = on_list[i];
  }
}

}  // namespace primgrasp::planner_detail
