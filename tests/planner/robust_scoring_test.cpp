// Robust ranking (PlanRequest::robustness, issue 18): grasps executed again on perturbed
// models, scored by their probability of force closure and the 25th percentile of epsilon.
#include "robust_scoring.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <primgrasp/planner/plan.hpp>
#include <random>

#include "support/example_scenes.hpp"
#include "support/grasp_fixtures.hpp"

namespace primgrasp {
namespace {

using testing::barrett;
using testing::example_scene;
using ::testing::HasSubstr;

PlanRequest robust_request(double position_sigma, double angle_sigma, int samples = 16) {
  PlanRequest request;
  request.top_k = 5;
  request.robustness.enabled = true;
  request.robustness.samples = samples;
  request.robustness.position_sigma = Eigen::Vector3d::Constant(position_sigma);
  request.robustness.angle_sigma = angle_sigma;
  return request;
}

TEST(RobustScoring, SamplesOfZeroSpreadEqualTheNominalScoreExactly) {
  // With no error every perturbed model is the nominal one: every re-executed grasp keeps its
  // force closure in every sample and its 25th percentile is its own epsilon, bit for bit, so
  // the robust ranking is the nominal one.
  for (const char* file : {"bottle.json", "box.json", "spectacle_case.json"}) {
    const Scene scene = example_scene(file);
    PlanRequest nominal_request;
    nominal_request.top_k = 5;
    const ObjectPlan nominal = plan(scene, barrett(), nominal_request).objects.front();
    PlanRequest request = robust_request(0.0, 0.0, 4);
    request.robustness.table_margin = 0.0;  // the nominal model's own table
    const ObjectPlan robust = plan(scene, barrett(), request).objects.front();
    ASSERT_FALSE(nominal.grasps.empty()) << file;
    ASSERT_EQ(robust.grasps.size(), nominal.grasps.size()) << file;
    for (std::size_t g = 0; g < robust.grasps.size(); ++g) {
      const PlannedGrasp& r = robust.grasps[g];
      ASSERT_TRUE(r.robustness) << file << g;
      // The sequential test stops once the bar is certain: 3 samples of 4 without a failure
      // keep the failed share within 0.25.
      EXPECT_EQ(r.robustness->samples, 3);
      EXPECT_TRUE(r.robustness->shortlisted) << file << g;
      EXPECT_EQ(r.robustness->failed, 0) << file << g;
      EXPECT_EQ(r.robustness->p_force_closure, 1.0) << file << g;
      EXPECT_EQ(r.robustness->epsilon_q25, r.quality.epsilon) << file << g;
      EXPECT_EQ(r.candidate, nominal.grasps[g].candidate) << file << g;
      EXPECT_EQ(r.quality.epsilon, nominal.grasps[g].quality.epsilon) << file << g;
      EXPECT_FALSE(nominal.grasps[g].robustness) << file << g;
    }
  }
}

/// A side grasp of the upright cylinder (r 35 mm, 150 mm tall) with the palm `below_top`
/// under its top rim, as plan() reports one: executed, force closure.
PlannedGrasp side_grasp(const GraspObject& model, const HandCollisionModel& hand,
                        double below_top) {
  GraspRequest request = testing::cylinder_side_request();
  request.start_pose.translation().z() = 0.15 - below_top;
  request.max_backoffs = 0;
  const GraspOutcome outcome = execute_grasp(model, hand, request);
  PlannedGrasp grasp;
  grasp.pregrasp = request.pregrasp;
  grasp.pose = outcome.palm_pose;
  grasp.approach = outcome.palm_pose.linear().col(2);
  grasp.approach_travel = outcome.travel;
  grasp.contacts = outcome.contacts;
  grasp.quality = outcome.quality;
  return grasp;
}

/// The upright cylinder (r 35 mm, 150 mm tall) alone, no table, as a RobustScene.
struct CylinderScene {
  Object cylinder = testing::upright_cylinder();
  GraspObject model{cylinder};
  HandCollisionModel hand{barrett()};
  ClosingChains chains{hand};
  GraspRequest knobs;
  planner_detail::RobustScene scene{model, hand, chains, knobs};
};

/// Every one of `errors` executed on `grasp` (no sequential test).
std::vector<planner_detail::SampleScore> all_samples(const planner_detail::RobustScene& scene,
                                                     const PlannedGrasp& grasp,
                                                     const std::vector<Eigen::Isometry3d>& errors) {
  const std::optional<double> reference = planner_detail::reference_travel(scene, grasp);
  std::vector<planner_detail::SampleScore> scores;
  for (const Eigen::Isometry3d& error : errors)
    scores.push_back(planner_detail::execute_perturbed(scene, grasp, error, reference, false));
  return scores;
}

/// `samples` errors of a position spread `sigma` per axis (no rotation).
std::vector<Eigen::Isometry3d> position_errors(const planner_detail::RobustScene& scene,
                                               double sigma, int samples) {
  RobustnessRequest request;
  request.samples = samples;
  request.position_sigma = Eigen::Vector3d::Constant(sigma);
  request.angle_sigma = 0.0;
  return planner_detail::hand_errors(request, 0, scene.object.mass_properties().center_of_mass);
}

/// p_force_closure of `grasp` on 32 models of a position spread `sigma` per axis.
double p_force_closure(const planner_detail::RobustScene& scene, const PlannedGrasp& grasp,
                       double sigma) {
  return planner_detail::summarise(all_samples(scene, grasp, position_errors(scene, sigma, 32)),
                                   0.25)
      .p_force_closure;
}

TEST(RobustScoring, ForceClosureProbabilityFallsAsTheSpreadGrowsNearAnEdge) {
  // The palm 20 mm under the rim: the fingers wrap the cylinder just below its top edge. The
  // larger the positioning error, the more often the grasp fails (measured: 1, 0.94, 0.69,
  // 0.47 at 0, 5, 10, 20 mm), and at 10 mm more often than the same grasp at mid-height,
  // where the fingers have the whole side to meet (1 at 10 mm).
  const CylinderScene cylinder;
  const GraspObject& model = cylinder.model;
  const HandCollisionModel& hand = cylinder.hand;
  const planner_detail::RobustScene& scene = cylinder.scene;
  const PlannedGrasp edge = side_grasp(model, hand, 0.02);
  const PlannedGrasp middle = side_grasp(model, hand, 0.075);
  ASSERT_TRUE(edge.quality.force_closure);
  ASSERT_TRUE(middle.quality.force_closure);
  double previous = p_force_closure(scene, edge, 0.0);
  EXPECT_EQ(previous, 1.0);
  for (double sigma : {0.005, 0.01, 0.02}) {
    const double p = p_force_closure(scene, edge, sigma);
    EXPECT_LT(p, previous) << sigma;
    previous = p;
  }
  EXPECT_LT(p_force_closure(scene, edge, 0.01), p_force_closure(scene, middle, 0.01));
}

/// The lowest height (table frame, z up) any fingertip of `grasp` reaches.
double lowest_fingertip(const PlannedGrasp& grasp, const HandModel& hand) {
  Eigen::VectorXd joints(static_cast<Eigen::Index>(hand.joints().size()));
  joints.setZero();
  for (const auto& [name, value] : grasp.joints) joints[*hand.joint_index(name)] = value;
  const std::vector<Eigen::Isometry3d> poses = hand.link_poses(joints);
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < hand.fingertips().size(); ++t)
    lowest =
        std::min(lowest, (grasp.pose * hand.fingertip_position(poses, static_cast<int>(t))).z());
  return lowest;
}

TEST(RobustScoring, LyingSpectacleCaseWithVerticalSpreadIsNotGraspedBelowItsLowestQuarter) {
  // The thesis's failure: a grasp whose fingers reach under the lying case goes into the
  // table when the case is a little lower than its model. With a 5 mm vertical spread the
  // robust best keeps its fingertips above the case's lowest quarter (z 0 .. 0.05 m).
  const Scene scene = example_scene("spectacle_case.json");
  PlanRequest request = robust_request(0.0, 0.0);
  request.robustness.position_sigma = Eigen::Vector3d(0.0, 0.0, 0.005);
  request.robustness.object_error = true;  // perception's error: the case lower or higher
  const ObjectPlan robust = plan(scene, barrett(), request).objects.front();
  ASSERT_FALSE(robust.grasps.empty());
  const PlannedGrasp& best = robust.grasps.front();
  ASSERT_TRUE(best.robustness);
  EXPECT_GE(lowest_fingertip(best, barrett()), 0.25 * 0.05);
  // Those that reach that low lose force closure (or meet the table) in more models.
  int low = 0;
  for (const PlannedGrasp& g : robust.grasps) {
    if (!g.robustness || lowest_fingertip(g, barrett()) >= 0.25 * 0.05) continue;
    ++low;
    EXPECT_LT(g.robustness->p_force_closure, best.robustness->p_force_closure);
  }
  EXPECT_GE(low, 1);  // the case has such grasps: the ranking had them to avoid
  EXPECT_GT(best.robustness->p_force_closure, 0.5);
}

TEST(RobustScoring, AHandWithinTheTableMarginFailsAndWiderMarginsFailMoreGrasps) {
  // At zero spread every sample is the nominal model: a grasp fails in all or none. Raising
  // the margin (the table raised by it) can only add failures, and on the lying spectacle
  // case (a cylinder of r 25 mm lying) a margin up to 40 mm fails some grasp that 0 mm does not.
  const Scene scene = example_scene("spectacle_case.json");
  std::map<std::size_t, bool> failed_before;
  int newly_failed = 0;
  for (double margin : {0.0, 0.01, 0.02, 0.03, 0.04}) {
    PlanRequest request = robust_request(0.0, 0.0, 4);
    request.robustness.table_margin = margin;
    request.robustness.max_failed = 0.0;  // a failed sample decides: all in the first wave
    const ObjectPlan robust = plan(scene, barrett(), request).objects.front();
    for (const PlannedGrasp& g : robust.grasps) {
      ASSERT_TRUE(g.robustness) << margin;
      const bool failed = g.robustness->failed > 0;
      EXPECT_TRUE(!failed || g.robustness->failed == g.robustness->samples) << margin;
      const auto before = failed_before.find(g.candidate);
      if (before != failed_before.end()) {
        EXPECT_TRUE(!before->second || failed) << margin << " " << g.candidate;
        newly_failed += failed && !before->second ? 1 : 0;
      }
      failed_before[g.candidate] = failed;
    }
  }
  EXPECT_GT(newly_failed, 0);
}

TEST(RobustScoring, ThePlannersTableClearanceIsPartOfTheMarginAndTheRestIsStillAsked) {
  EXPECT_EQ(planner_detail::robust_table_margin(RobustnessRequest{}, 0.0), 0.01);
  EXPECT_NEAR(planner_detail::robust_table_margin(RobustnessRequest{}, 0.004), 0.006, 1e-15);
  EXPECT_EQ(planner_detail::robust_table_margin(RobustnessRequest{}, 0.02), 0.0);
  // At zero spread every sample is the nominal model. The low objects' planner grasps keep
  // the 5 mm clearance, which is half of the default 10 mm margin: none of them fails. A
  // 30 mm margin still asks 25 mm of them, so some fail (the margin is not dropped), and the
  // heuristic, planned against the table itself, meets the whole margin at any clearance.
  int failed_at_wider_margin = 0, heuristic_failures = 0;
  for (const char* file : {"sponge.json", "spectacle_case.json", "creme_tube.json"}) {
    const Scene scene = example_scene(file);
    for (double margin : {0.01, 0.03}) {
      PlanRequest request = robust_request(0.0, 0.0, 4);
      request.robustness.table_margin = margin;
      request.robustness.max_failed = 0.0;  // a failed sample decides: all in the first wave
      request.table_clearance = 0.005;
      request.method = PlanMethod::Both;
      const ObjectPlan robust = plan(scene, barrett(), request).objects.front();
      PlanRequest without = request;
      without.table_clearance = 0.0;
      const ObjectPlan plain = plan(scene, barrett(), without).objects.front();
      ASSERT_FALSE(robust.grasps.empty()) << file;
      for (const PlannedGrasp& g : robust.grasps) {
        ASSERT_TRUE(g.robustness) << file;
        if (g.method == GraspMethod::Heuristic) {
          const auto same = std::find_if(plain.grasps.begin(), plain.grasps.end(), [](auto& h) {
            return h.method == GraspMethod::Heuristic;
          });
          ASSERT_NE(same, plain.grasps.end()) << file;
          // At zero spread a grasp fails every sample or none (how many ran depends on the
          // others: the fallback runs them all).
          EXPECT_EQ(g.robustness->failed > 0, same->robustness->failed > 0)
              << file << " " << margin;
          heuristic_failures += g.robustness->failed > 0 ? 1 : 0;
        } else if (margin == 0.01) {
          EXPECT_EQ(g.robustness->failed, 0) << file << " candidate " << g.candidate;
        } else {
          failed_at_wider_margin += g.robustness->failed > 0 ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(failed_at_wider_margin, 0);
  EXPECT_GT(heuristic_failures, 0);  // the heuristic's check is not vacuous
}

TEST(RobustScoring, ResultIsTheSameAtAnyThreadCount) {
  const Scene scene = example_scene("bottle.json");
  PlanRequest request = robust_request(0.005, 0.035, 8);
  request.threads = 1;
  const ObjectPlan one = plan(scene, barrett(), request).objects.front();
  request.threads = 2;
  const ObjectPlan two = plan(scene, barrett(), request).objects.front();
  ASSERT_EQ(one.grasps.size(), two.grasps.size());
  for (std::size_t g = 0; g < one.grasps.size(); ++g) {
    EXPECT_EQ(one.grasps[g].candidate, two.grasps[g].candidate);
    ASSERT_TRUE(one.grasps[g].robustness && two.grasps[g].robustness);
    EXPECT_EQ(one.grasps[g].robustness->p_force_closure, two.grasps[g].robustness->p_force_closure);
    EXPECT_EQ(one.grasps[g].robustness->epsilon_q25, two.grasps[g].robustness->epsilon_q25);
  }
}

TEST(RobustScoring, RobustRankingPutsTheShortlistFirstThenEachPartInTheNominalOrder) {
  for (const char* file : {"box.json", "spectacle_case.json", "bottle.json"}) {
    const Scene scene = example_scene(file);
    const ObjectPlan robust =
        plan(scene, barrett(), robust_request(0.005, 0.035, 16)).objects.front();
    ASSERT_GE(robust.grasps.size(), 2u) << file;
    ASSERT_TRUE(robust.grasps.front().robustness) << file;
    EXPECT_TRUE(robust.grasps.front().robustness->shortlisted) << file;
    for (std::size_t g = 1; g < robust.grasps.size(); ++g) {
      const PlannedGrasp& a = robust.grasps[g - 1];
      const PlannedGrasp& b = robust.grasps[g];
      const bool a_listed = a.robustness && a.robustness->shortlisted;
      const bool b_listed = b.robustness && b.robustness->shortlisted;
      EXPECT_TRUE(a_listed || !b_listed) << file << g;
      if (a_listed == b_listed && a.robustness.has_value() == b.robustness.has_value()) {
        EXPECT_TRUE(ranks_before(a, b)) << file << g;
      }
    }
  }
}

/// Side grasps of the upright cylinder from its rim (often lost under a 5 mm error) down to
/// its middle (never), in that order: a pool whose early grasps miss the bar.
std::vector<PlannedGrasp> rim_to_middle_grasps(const CylinderScene& cylinder) {
  std::vector<PlannedGrasp> grasps;
  for (double below_top : {0.004, 0.008, 0.012, 0.02, 0.05, 0.075})
    grasps.push_back(side_grasp(cylinder.model, cylinder.hand, below_top));
  return grasps;
}

TEST(RobustScoring, ExactSequentialTestShortlistsExactlyTheGraspsAllSamplesWould) {
  // With stop_error 0 the sequential test stops a grasp's samples once the rest cannot change
  // whether it clears the bar: its shortlist is the one of all 16 samples, at every bar.
  const CylinderScene cylinder;
  const planner_detail::RobustScene& scene = cylinder.scene;
  const std::vector<Eigen::Isometry3d> errors = position_errors(scene, 0.008, 16);
  std::vector<PlannedGrasp> grasps = rim_to_middle_grasps(cylinder);
  std::vector<int> closures, failures;
  for (const PlannedGrasp& g : grasps) {
    const std::vector<planner_detail::SampleScore> all = all_samples(scene, g, errors);
    closures.push_back(static_cast<int>(
        std::count_if(all.begin(), all.end(), [](const auto& s) { return s.force_closure; })));
    failures.push_back(static_cast<int>(
        std::count_if(all.begin(), all.end(), [](const auto& s) { return s.failed; })));
  }
  ASSERT_LT(*std::min_element(closures.begin(), closures.end()), 12);  // some miss 0.75
  ASSERT_EQ(*std::max_element(closures.begin(), closures.end()), 16);
  int early_stops = 0;
  for (double min_p : {0.0, 0.5, 0.75, 1.0})
    for (double max_failed : {0.0, 0.25, 1.0}) {
      RobustnessRequest request;
      request.min_p_force_closure = min_p;
      request.max_failed = max_failed;
      request.stop_error = 0.0;
      std::vector<PlannedGrasp*> pool;
      for (PlannedGrasp& g : grasps) {
        g.robustness.reset();
        pool.push_back(&g);
      }
      planner_detail::score_robustness(pool, nullptr, pool.size(), scene, errors, request, 2);
      bool any = false;
      for (std::size_t g = 0; g < grasps.size(); ++g)
        any = any || (closures[g] >= std::ceil(min_p * 16 - 1e-9) &&
                      failures[g] <= std::floor(max_failed * 16 + 1e-9));
      if (!any) continue;  // the fallback runs every sample: not the sequential test
      for (std::size_t g = 0; g < grasps.size(); ++g) {
        ASSERT_TRUE(grasps[g].robustness) << min_p << " " << max_failed << " " << g;
        const bool clears = closures[g] >= std::ceil(min_p * 16 - 1e-9) &&
                            failures[g] <= std::floor(max_failed * 16 + 1e-9);
        EXPECT_EQ(grasps[g].robustness->shortlisted, clears)
            << min_p << " " << max_failed << " " << g;
        EXPECT_LE(grasps[g].robustness->samples, 16);
        early_stops += grasps[g].robustness->samples < 16 ? 1 : 0;
      }
    }
  EXPECT_GT(early_stops, 0);  // the test saves samples
}

TEST(RobustScoring, WaldsStopShortlistsACleanGraspAfterSixSamplesAndRefusesTwoFailures) {
  // The default stop (Wald's test at 0.1 between failed shares of 0.1 and 0.4): a grasp with
  // no failure is shortlisted after 6 samples of 16, where the exact test needs 12. With the
  // first two samples 5 cm higher, the grasp under the rim closes above the cylinder in both:
  // refused after those two, where the exact test, seeing 14 passes after them, shortlists
  // it; the grasp at mid-height holds in all 16.
  const CylinderScene cylinder;
  const planner_detail::RobustScene& scene = cylinder.scene;
  const PlannedGrasp rim = side_grasp(cylinder.model, cylinder.hand, 0.004);
  const PlannedGrasp middle = side_grasp(cylinder.model, cylinder.hand, 0.075);
  std::vector<Eigen::Isometry3d> clean(16, Eigen::Isometry3d::Identity());
  std::vector<Eigen::Isometry3d> two_high = clean;
  two_high[0].translation().z() = two_high[1].translation().z() = 0.05;
  auto scored = [&](const std::vector<Eigen::Isometry3d>& errors, double stop_error) {
    std::vector<PlannedGrasp> grasps = {rim, middle};
    RobustnessRequest request;
    request.stop_error = stop_error;
    planner_detail::score_robustness({&grasps[0], &grasps[1]}, nullptr, 2, scene, errors, request,
                                     1);
    return std::vector<GraspRobustness>{*grasps[0].robustness, *grasps[1].robustness};
  };
  EXPECT_EQ(scored(clean, 0.1)[1].samples, 6);
  EXPECT_TRUE(scored(clean, 0.1)[1].shortlisted);
  EXPECT_EQ(scored(clean, 0.0)[1].samples, 12);
  const std::vector<GraspRobustness> wald = scored(two_high, 0.1);
  EXPECT_EQ(wald[0].samples, 2);
  EXPECT_EQ(wald[0].failed, 2);
  EXPECT_FALSE(wald[0].shortlisted);
  EXPECT_TRUE(wald[1].shortlisted);
  EXPECT_EQ(wald[1].failed, 0);
  EXPECT_TRUE(scored(two_high, 0.0)[0].shortlisted);
}

TEST(RobustScoring, GraspsAfterTheTopKShortlistedOnesAreNotExecuted) {
  // Top 1 of a pool: the waves stop at the first grasp that reaches the bar; those after it
  // cannot reach the top 1 and keep no robustness.
  const CylinderScene cylinder;
  const planner_detail::RobustScene& scene = cylinder.scene;
  const std::vector<Eigen::Isometry3d> errors = position_errors(scene, 0.008, 16);
  std::vector<PlannedGrasp> grasps = rim_to_middle_grasps(cylinder);
  std::vector<PlannedGrasp*> pool;
  for (PlannedGrasp& g : grasps) pool.push_back(&g);
  RobustnessRequest request;
  request.min_p_force_closure = 0.75;  // the rim grasps lose force closure, never the middle's
  request.max_failed = 1.0;
  planner_detail::score_robustness(pool, nullptr, 1, scene, errors, request, 1);
  std::size_t first = grasps.size();
  for (std::size_t g = 0; g < grasps.size(); ++g)
    if (grasps[g].robustness && grasps[g].robustness->shortlisted) {
      first = g;
      break;
    }
  ASSERT_LT(first, grasps.size());
  ASSERT_GT(first, 0u);  // the rim grasps before it were executed and missed the bar
  for (std::size_t g = 0; g < first; ++g) EXPECT_TRUE(grasps[g].robustness) << g;
  for (std::size_t g = first + 1; g < grasps.size(); ++g) EXPECT_FALSE(grasps[g].robustness) << g;
}

TEST(RobustScoring, QuantileIsLinearBetweenOrderStatistics) {
  std::vector<planner_detail::SampleScore> scores;
  for (double e : {0.4, 0.1, 0.0, 0.3, 0.2}) scores.push_back({e == 0.0, e > 0.0, e});
  const GraspRobustness r = planner_detail::summarise(scores, 0.25);
  EXPECT_EQ(r.samples, 5);
  EXPECT_EQ(r.failed, 1);
  EXPECT_DOUBLE_EQ(r.p_force_closure, 0.8);
  EXPECT_DOUBLE_EQ(r.epsilon_q25, 0.1);  // numpy.quantile([0, .1, .2, .3, .4], .25)
  EXPECT_DOUBLE_EQ(planner_detail::summarise(scores, 0.3).epsilon_q25, 0.12);
}

/// The object displaced 0.5 m up: a hand that follows its plan closes on nothing.
Eigen::Isometry3d far_above() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = 0.5;
  return T;
}

TEST(RobustScoring, ParticlesEqualToTheNominalModelGiveExactlyTheNominalScore) {
  // The particles replace the spread (here 5 mm, 2 deg, which alone would move some scores):
  // particles that are all the estimate itself give the nominal score bit for bit. Samples
  // are evenly spaced over the list: of 32 particles with every odd one far off, 16 samples
  // meet only the even ones.
  const Scene scene = example_scene("bottle.json");
  PlanRequest request = robust_request(0.005, 0.035, 16);
  request.robustness.table_margin = 0.0;
  std::vector<Eigen::Isometry3d> particles;
  for (int i = 0; i < 32; ++i)
    particles.push_back(i % 2 == 0 ? Eigen::Isometry3d::Identity() : far_above());
  request.robustness.particles = {particles};
  const ObjectPlan robust = plan(scene, barrett(), request).objects.front();
  EXPECT_EQ(robust.robustness_source, "particles");
  ASSERT_FALSE(robust.grasps.empty());
  for (const PlannedGrasp& g : robust.grasps) {
    ASSERT_TRUE(g.robustness);
    EXPECT_EQ(g.robustness->failed, 0);
    EXPECT_EQ(g.robustness->p_force_closure, 1.0);
    EXPECT_EQ(g.robustness->epsilon_q25, g.quality.epsilon);
  }
}

TEST(RobustScoring, ParticlesFarFromThePlannedObjectFailEverySample) {
  // The same grasps against particles that put the bottle 0.5 m higher: each closes on
  // nothing, so every sample of every re-executed grasp fails; the source is reported.
  const Scene scene = example_scene("bottle.json");
  PlanRequest request = robust_request(0.005, 0.035, 8);
  request.robustness.particles = {std::vector<Eigen::Isometry3d>(3, far_above())};
  const ObjectPlan robust = plan(scene, barrett(), request).objects.front();
  EXPECT_EQ(robust.robustness_source, "particles");
  ASSERT_FALSE(robust.grasps.empty());
  for (const PlannedGrasp& g : robust.grasps) {
    ASSERT_TRUE(g.robustness);
    EXPECT_EQ(g.robustness->samples, 8);
    EXPECT_EQ(g.robustness->failed, 8);
    EXPECT_EQ(g.robustness->p_force_closure, 0.0);
  }
  // Without particles a scene file's models come from the pose sigma.
  request.robustness.particles.clear();
  EXPECT_EQ(plan(scene, barrett(), request).objects.front().robustness_source, "pose_sigma");
}

/// `count` points on the upright cylinder's side, each moved along its normal by a normal
/// variate of `sigma`, owned by object 0.
ObservedPoints noisy_side_points(double sigma, int count, unsigned seed) {
  const Object cylinder = testing::upright_cylinder();
  const Cylinder& c = std::get<Cylinder>(cylinder.primitives.front());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> turn(0.0, 2.0 * M_PI), along(-0.5, 0.5);
  std::normal_distribution<double> noise(0.0, sigma);
  ObservedPoints observed;
  for (int i = 0; i < count; ++i) {
    const double a = turn(rng);
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    observed.points.push_back(c.center + along(rng) * c.height * c.axis +
                              (c.radius + noise(rng)) * radial);
    observed.owner.push_back(0);
  }
  return observed;
}

TEST(RobustScoring, TheFitsSpreadGrowsWithTheNoiseOfTheObjectsPoints) {
  // From one cloud the spread is the RMS residual of the object's own points: a noisier cloud
  // gives a larger position, angle and size sigma, each near the noise it was made with (400
  // points), and the error is the object's. A hand-set spread (spread_from_fit false) is kept.
  const Object cylinder = testing::upright_cylinder();
  RobustnessRequest request;
  request.enabled = true;
  double previous = 0.0;
  for (double sigma : {0.0005, 0.001, 0.002, 0.004}) {
    const ObservedPoints observed = noisy_side_points(sigma, 400, 3);
    const std::optional<RobustnessRequest> fit =
        planner_detail::object_spread(request, cylinder, 0, &observed, 0.02, 0.08);
    ASSERT_TRUE(fit) << sigma;
    EXPECT_GT(fit->position_sigma.x(), previous) << sigma;
    EXPECT_NEAR(fit->position_sigma.x(), sigma, 0.15 * sigma) << sigma;
    EXPECT_DOUBLE_EQ(fit->angle_sigma, fit->position_sigma.x() / 0.08);
    // The size spread too: each fitted face lies as far off as its points scatter.
    EXPECT_EQ(fit->size_sigma, fit->position_sigma.x()) << sigma;
    EXPECT_TRUE(fit->object_error);
    previous = fit->position_sigma.x();
  }
  const ObservedPoints observed = noisy_side_points(0.002, 400, 3);
  request.spread_from_fit = false;
  EXPECT_FALSE(planner_detail::object_spread(request, cylinder, 0, &observed, 0.02, 0.08));
  // Points of another object are not this one's residuals.
  request.spread_from_fit = true;
  EXPECT_FALSE(planner_detail::object_spread(request, cylinder, 1, &observed, 0.02, 0.08));
}

/// The standard deviation of `values`.
double spread_of(const std::vector<double>& values) {
  double mean = 0.0, squares = 0.0;
  for (double v : values) mean += v / static_cast<double>(values.size());
  for (double v : values) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / static_cast<double>(values.size() - 1));
}

TEST(RobustScoring, ResizedModelsMoveEveryFaceOfABoxAndACylinderBySizeSigma) {
  // Each face moves along its normal by its own N(0, sigma): over 2000 samples a box edge and
  // a cylinder's height spread by sqrt(2) sigma (two faces), their middle by sigma / sqrt(2),
  // a radius by sigma; the axes stay. Seeded: the same seed gives the same models.
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    Box box;
    box.size = Eigen::Vector3d(0.05 + 0.1 * std::abs(unit(rng)), 0.06, 0.04);
    // Apart from the cylinder: primitives that overlap integrate their overlap's volume.
    box.center =
        Eigen::Vector3d(0.4, 0.0, 0.0) + Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 0.1;
    box.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(
        unit(rng) * M_PI, Eigen::Vector3d(unit(rng), 1.0, unit(rng)).normalized()));
    Cylinder cylinder;
    cylinder.radius = 0.03;
    cylinder.height = 0.1;
    cylinder.axis = Eigen::Vector3d(unit(rng), unit(rng), 1.0).normalized();
    Object body;
    body.name = "resized";
    body.primitives = {box, cylinder};
    RobustnessRequest request;
    request.samples = 2000;
    request.size_sigma = 0.002;
    request.seed = static_cast<std::uint64_t>(trial);
    const std::vector<GraspObject> models = planner_detail::resized_objects(request, body, 0);
    ASSERT_EQ(models.size(), 2000u);
    std::vector<double> edge, edge_middle, radius, height, height_middle;
    const Eigen::Vector3d box_x = box.orientation * Eigen::Vector3d::UnitX();
    for (const GraspObject& model : models) {
      const Box& b = std::get<Box>(model.object().primitives[0]);
      const Cylinder& c = std::get<Cylinder>(model.object().primitives[1]);
      ASSERT_EQ(b.orientation.coeffs(), box.orientation.coeffs());
      ASSERT_EQ(c.axis, cylinder.axis);
      edge.push_back(b.size.x());
      edge_middle.push_back((b.center - box.center).dot(box_x));
      radius.push_back(c.radius);
      height.push_back(c.height);
      height_middle.push_back((c.center - cylinder.center).dot(cylinder.axis));
    }
    const double sigma = request.size_sigma;
    EXPECT_NEAR(spread_of(edge), std::sqrt(2.0) * sigma, 0.1 * sigma) << trial;
    EXPECT_NEAR(spread_of(edge_middle), sigma / std::sqrt(2.0), 0.05 * sigma) << trial;
    EXPECT_NEAR(spread_of(radius), sigma, 0.07 * sigma) << trial;
    EXPECT_NEAR(spread_of(height), std::sqrt(2.0) * sigma, 0.1 * sigma) << trial;
    EXPECT_NEAR(spread_of(height_middle), sigma / std::sqrt(2.0), 0.05 * sigma) << trial;
    const std::vector<GraspObject> again = planner_detail::resized_objects(request, body, 0);
    EXPECT_EQ(std::get<Box>(again[7].object().primitives[0]).size,
              std::get<Box>(models[7].object().primitives[0]).size);
  }
}

TEST(RobustScoring, NoSizeSpreadOrAMeshKeepsTheNominalModelInEverySample) {
  Object body = testing::upright_cylinder();
  RobustnessRequest request;
  request.size_sigma = 0.0;
  EXPECT_TRUE(planner_detail::resized_objects(request, body, 0).empty());
  request.size_sigma = 0.002;
  EXPECT_EQ(planner_detail::resized_objects(request, body, 0).size(), 16u);
  body.mesh = MeshBody{};
  body.mesh->mesh = tessellate(body.primitives.front());
  EXPECT_TRUE(planner_detail::resized_objects(request, body, 0).empty());
}

TEST(RobustScoring, ALargeSizeSpreadFailsMoreSamplesOfASideGraspThanNone) {
  // The side grasp 8 mm under the cylinder's rim: with the faces moved by 6 mm the rim drops
  // below the fingers in some models, so more samples lose force closure than without.
  const CylinderScene cylinder;
  const PlannedGrasp grasp = side_grasp(cylinder.model, cylinder.hand, 0.008);
  RobustnessRequest request;
  request.samples = 32;
  request.size_sigma = 0.006;
  const std::vector<GraspObject> models =
      planner_detail::resized_objects(request, cylinder.cylinder, 0);
  const std::optional<double> reference = planner_detail::reference_travel(cylinder.scene, grasp);
  int resized_closures = 0;
  for (const GraspObject& model : models) {
    const planner_detail::RobustScene scene{model, cylinder.hand, cylinder.chains, cylinder.knobs};
    resized_closures += planner_detail::execute_perturbed(
                            scene, grasp, Eigen::Isometry3d::Identity(), reference, false)
                                .force_closure
                            ? 1
                            : 0;
  }
  EXPECT_LT(resized_closures, 32);
  EXPECT_GT(resized_closures, 0);
}

TEST(RobustScoring, BadRobustnessRequestIsRefusedNamingTheField) {
  const Scene scene = example_scene("bottle.json");
  auto message = [&](const PlanRequest& request) {
    try {
      plan(scene, barrett(), request);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  PlanRequest request = robust_request(0.005, 0.035);
  request.robustness.samples = 0;
  EXPECT_EQ(message(request), "PlanRequest.robustness.samples: must be within [1, 4096], got 0");
  request = robust_request(-0.001, 0.035);
  EXPECT_THAT(message(request), HasSubstr("PlanRequest.robustness.position_sigma: must be finite "
                                          "and >= 0, got -0.001"));
  request = robust_request(0.005, 0.035);
  request.robustness.quantile = 1.5;
  EXPECT_EQ(message(request), "PlanRequest.robustness.quantile: must be within [0, 1], got 1.5");
  request = robust_request(0.005, 0.035);
  request.robustness.max_failed = 2.0;
  EXPECT_EQ(message(request), "PlanRequest.robustness.max_failed: must be within [0, 1], got 2");
  request = robust_request(0.005, 0.035);
  request.robustness.size_sigma = -0.002;
  EXPECT_EQ(message(request),
            "PlanRequest.robustness.size_sigma: must be finite and >= 0, got -0.002");
  request = robust_request(0.005, 0.035);
  request.robustness.table_margin = -0.01;
  EXPECT_EQ(message(request),
            "PlanRequest.robustness.table_margin: must be finite and >= 0, got -0.01");
  request = robust_request(0.005, 0.035);
  request.robustness.stop_error = 0.5;
  EXPECT_EQ(message(request),
            "PlanRequest.robustness.stop_error: must be within [0, 0.5), got 0.5");
  request = robust_request(0.005, 0.035);
  Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.5;
  request.robustness.particles = {{Eigen::Isometry3d::Identity(), sheared}};
  EXPECT_EQ(message(request),
            "PlanRequest.robustness.particles[0][1]: must be a finite rigid transform");
  request.robustness.particles = {{}, {}};
  EXPECT_EQ(message(request),
            "PlanRequest.robustness.particles: 2 lists for a scene of 1 object(s)");
  request = robust_request(0.005, 0.035);
  request.robustness.min_p_force_closure = -0.5;
  EXPECT_EQ(message(request),
            "PlanRequest.robustness.min_p_force_closure: must be within [0, 1], got -0.5");
}

/// The robustness of `grasp`'s first `samples` of `errors`, each executed with its epsilon.
GraspRobustness of_first_samples(const planner_detail::RobustScene& scene,
                                 const PlannedGrasp& grasp,
                                 const std::vector<Eigen::Isometry3d>& errors, int samples) {
  const std::vector<Eigen::Isometry3d> first(errors.begin(), errors.begin() + samples);
  return planner_detail::summarise(all_samples(scene, grasp, first), 0.25);
}

TEST(RobustScoring, FallbackStopsAGraspOnceItCannotBeAmongTheFewestFailuresAndKeepsTheShortlist) {
  // No grasp clears a bar of no failure under a 4 cm spread (fewest failures: 1 of 16): the
  // fallback shortlists those of the fewest failed samples of all 16 (then the most closures). A
  // grasp whose failures pass a completed grasp's stops early, and every grasp's figures are those
  // of the samples it ran, each scored with its epsilon (the run skips epsilons that cannot move
  // the quantile).
  const CylinderScene cylinder;
  const planner_detail::RobustScene& scene = cylinder.scene;
  const std::vector<Eigen::Isometry3d> errors = position_errors(scene, 0.04, 16);
  const std::vector<PlannedGrasp> planned = rim_to_middle_grasps(cylinder);
  std::vector<std::pair<int, int>> all;  // (failures, -closures) of all 16 samples
  for (const PlannedGrasp& g : planned) {
    const GraspRobustness r = of_first_samples(scene, g, errors, 16);
    all.emplace_back(r.failed, -static_cast<int>(std::lround(r.p_force_closure * 16)));
  }
  const std::pair<int, int> best = *std::min_element(all.begin(), all.end());
  ASSERT_GT(best.first, 0);   // the fallback, not the shortlist of the bar
  ASSERT_LT(best.second, 0);  // with a closure
  for (int threads : {1, 2}) {
    std::vector<PlannedGrasp> grasps = planned;
    std::vector<PlannedGrasp*> pool;
    for (PlannedGrasp& g : grasps) pool.push_back(&g);
    RobustnessRequest request;
    request.max_failed = 0.0;
    planner_detail::score_robustness(pool, nullptr, pool.size(), scene, errors, request, threads);
    int stopped = 0;
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      ASSERT_TRUE(grasps[g].robustness) << g;
      const GraspRobustness& r = *grasps[g].robustness;
      EXPECT_EQ(r.shortlisted, all[g] == best) << g << " threads " << threads;
      const GraspRobustness expected = of_first_samples(scene, grasps[g], errors, r.samples);
      EXPECT_EQ(r.failed, expected.failed) << g;
      EXPECT_EQ(r.p_force_closure, expected.p_force_closure) << g;
      EXPECT_EQ(r.epsilon_q25, expected.epsilon_q25) << g;
      if (r.samples < 16) {
        ++stopped;
        EXPECT_GT(r.failed, best.first) << g;
      }
    }
    EXPECT_GT(stopped, 0) << "threads " << threads;  // the early stop saved samples
  }
}

TEST(RobustScoring, ASampleWithoutEpsilonHasTheSameOutcomeAndForceClosure) {
  // need_epsilon = false decides force closure alone (the polytope stops once it proves it):
  // the same failed and force_closure on every sample, epsilon 0 unless the contacts are the
  // grasp's own (then its reported quality, as with epsilon).
  const CylinderScene cylinder;
  const planner_detail::RobustScene& scene = cylinder.scene;
  const std::vector<Eigen::Isometry3d> errors = position_errors(scene, 0.01, 24);
  int closures = 0, open = 0;
  for (const PlannedGrasp& grasp : rim_to_middle_grasps(cylinder)) {
    const std::optional<double> reference = planner_detail::reference_travel(scene, grasp);
    for (const Eigen::Isometry3d& error : errors) {
      const planner_detail::SampleScore with =
          planner_detail::execute_perturbed(scene, grasp, error, reference, false, true);
      const planner_detail::SampleScore without =
          planner_detail::execute_perturbed(scene, grasp, error, reference, false, false);
      EXPECT_EQ(without.failed, with.failed);
      EXPECT_EQ(without.force_closure, with.force_closure);
      EXPECT_TRUE(without.epsilon == 0.0 || without.epsilon == with.epsilon);
      closures += with.force_closure ? 1 : 0;
      open += !with.failed && !with.force_closure ? 1 : 0;
    }
  }
  EXPECT_GT(closures, 20);  // both answers occur
  EXPECT_GT(open, 0);
}

}  // namespace
}  // namespace primgrasp
