#include "robust_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "approach_to_contact.hpp"
#include "for_each_index.hpp"

namespace primgrasp::planner_detail {

namespace {

/// SplitMix64's finaliser: well-separated seeds for neighbouring (seed, object, sample).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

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

/// The palm pose the hand starts from and the one it closes at (`planned`), both displaced by
/// `error`: the planned approach, the way the hand came (from its candidate's start).
struct ApproachPath {
  Eigen::Isometry3d start;
  Eigen::Isometry3d planned;
  double travel = 0.0;  ///< m along the palm's +z, >= 0
};

ApproachPath displaced_path(const PlannedGrasp& grasp, const Eigen::Isometry3d& error,
                            bool identity) {
  ApproachPath path;
  path.travel = std::max(grasp.approach_travel, 0.0);
  path.planned = grasp.pose;
  path.start = grasp.pose;
  path.start.translation() -= path.travel * grasp.pose.linear().col(2);
  if (!identity) {  // skipped for the identity: the nominal pose's bits stay exact
    path.planned = error * path.planned;
    path.start = error * path.start;
  }
  return path;
}

}  // namespace

std::vector<Eigen::Isometry3d> hand_errors(const RobustnessRequest& request,
                                           std::size_t object_index,
                                           const Eigen::Vector3d& centre) {
  std::vector<Eigen::Isometry3d> errors(static_cast<std::size_t>(std::max(request.samples, 0)),
                                        Eigen::Isometry3d::Identity());
  const Eigen::Vector3d angle_sigma = Eigen::Vector3d::Constant(request.angle_sigma);
  if (request.position_sigma.isZero(0.0) && request.angle_sigma == 0.0) return errors;
  for (std::size_t s = 0; s < errors.size(); ++s) {
    std::mt19937_64 rng(mix(mix(mix(request.seed) ^ object_index) ^ s));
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

RobustnessRequest object_spread(const RobustnessRequest& request, const Object& body,
                                std::size_t object_index, const ObservedPoints* observed,
                                double noise_margin, double max_radius) {
  if (!request.spread_from_fit || !observed) return request;
  double sum_squares = 0.0;
  std::size_t explained = 0;
  for (std::size_t i = 0; i < observed->points.size(); ++i) {
    if (observed->owner[i] != static_cast<int>(object_index)) continue;
    const double d = signed_distance(body, observed->points[i]);
    if (std::abs(d) > noise_margin) continue;  // an obstacle, not the fit's residual
    sum_squares += d * d;
    ++explained;
  }
  if (explained == 0) return request;
  RobustnessRequest spread = request;
  const double rms = std::sqrt(sum_squares / static_cast<double>(explained));
  spread.position_sigma = Eigen::Vector3d::Constant(rms);
  spread.angle_sigma = max_radius > 0.0 ? rms / max_radius : 0.0;
  return spread;
}

SampleScore execute_perturbed(const RobustScene& scene, const PlannedGrasp& grasp,
                              const Eigen::Isometry3d& error) {
  const HandModel& hand = scene.collision.hand();
  const bool identity = error.matrix() == Eigen::Matrix4d::Identity();
  const ApproachPath path = displaced_path(grasp, error, identity);
  const HandState open = hand.state_at(hand.pregrasp(grasp.pregrasp).dofs);
  ContactWorld world(scene.object, scene.collision, scene.grasp.table, scene.grasp.obstacles.get());
  ApproachRequest approach_request;
  approach_request.contact_band = scene.grasp.contact_band;
  approach_request.max_travel = std::max(path.travel, 1e-6);
  const ApproachResult approach = approach_to_contact(world, open, path.start, approach_request);
  SampleScore score;
  if (!approach.rejected.empty()) {
    score.failed = true;
    return score;
  }
  // A guarded move: the hand stops where it meets the displaced object before the planned
  // pose (within the band it is at the planned pose).
  const bool stopped_early =
      approach.made_contact && approach.travel < path.travel - scene.grasp.contact_band;
  world.set_configuration(stopped_early ? approach.palm_pose : path.planned, open);
  const CloseResult closed =
      close_fingers(world, open, close_request_for(scene.grasp), scene.chains);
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
  quality.compute_epsilon = true;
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

void score_robustness(const std::vector<PlannedGrasp*>& grasps, const RobustScene& scene,
                      const std::vector<Eigen::Isometry3d>& errors, double quantile, int threads) {
  const std::size_t n = errors.size();
  std::vector<SampleScore> scores(grasps.size() * n);
  for_each_index(scores.size(), threads, [&](std::size_t i) {
    scores[i] = execute_perturbed(scene, *grasps[i / n], errors[i % n]);
  });
  for (std::size_t g = 0; g < grasps.size(); ++g)
    grasps[g]->robustness = summarise(
        std::vector<SampleScore>(scores.begin() + static_cast<std::ptrdiff_t>(g * n),
                                 scores.begin() + static_cast<std::ptrdiff_t>((g + 1) * n)),
        quantile);
}

}  // namespace primgrasp::planner_detail
