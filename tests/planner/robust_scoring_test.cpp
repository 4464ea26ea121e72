// Robust ranking (PlanRequest::robustness, issue 18): grasps executed again on perturbed
// models, scored by their probability of force closure and the 25th percentile of epsilon.
#include "robust_scoring.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/plan.hpp>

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
    const ObjectPlan robust = plan(scene, barrett(), robust_request(0.0, 0.0, 4)).objects.front();
    ASSERT_FALSE(nominal.grasps.empty()) << file;
    ASSERT_EQ(robust.grasps.size(), nominal.grasps.size()) << file;
    for (std::size_t g = 0; g < robust.grasps.size(); ++g) {
      const PlannedGrasp& r = robust.grasps[g];
      ASSERT_TRUE(r.robustness) << file << g;
      EXPECT_EQ(r.robustness->samples, 4);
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

/// p_force_closure of `grasp` on 32 models of a position spread `sigma` per axis.
double p_force_closure(const planner_detail::RobustScene& scene, const PlannedGrasp& grasp,
                       double sigma) {
  RobustnessRequest request;
  request.samples = 32;
  request.position_sigma = Eigen::Vector3d::Constant(sigma);
  request.angle_sigma = 0.0;
  const std::vector<Eigen::Isometry3d> errors =
      planner_detail::hand_errors(request, 0, scene.object.mass_properties().center_of_mass);
  const std::optional<double> reference = planner_detail::reference_travel(scene, grasp);
  std::vector<planner_detail::SampleScore> scores;
  for (const Eigen::Isometry3d& error : errors)
    scores.push_back(planner_detail::execute_perturbed(scene, grasp, error, reference, false));
  return planner_detail::summarise(scores, 0.25).p_force_closure;
}

TEST(RobustScoring, ForceClosureProbabilityFallsAsTheSpreadGrowsNearAnEdge) {
  // The palm 20 mm under the rim: the fingers wrap the cylinder just below its top edge. The
  // larger the positioning error, the more often the grasp fails (measured: 1, 0.94, 0.69,
  // 0.47 at 0, 5, 10, 20 mm), and at 10 mm more often than the same grasp at mid-height,
  // where the fingers have the whole side to meet (1 at 10 mm).
  const Object cylinder = testing::upright_cylinder();
  const GraspObject model(cylinder);
  const HandCollisionModel hand(barrett());
  const ClosingChains chains(hand);
  const GraspRequest knobs;
  const planner_detail::RobustScene scene{model, hand, chains, knobs};
  const PlannedGrasp edge = side_grasp(model, hand, 0.02);
  const PlannedGrasp middle = side_grasp(model, hand, 0.075);
  ASSERT_TRUE(edge.quality.force_closure);
  ASSERT_TRUE(middle.quality.force_closure);
  for (double sg : {0.0, 0.002, 0.005, 0.01, 0.015, 0.02})
    std::cerr << sg << " edge " << p_force_closure(scene, edge, sg) << " mid "
              << p_force_closure(scene, middle, sg) << "\n";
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
    if (lowest_fingertip(g, barrett()) >= 0.25 * 0.05) continue;
    ++low;
    EXPECT_LT(g.robustness->p_force_closure, best.robustness->p_force_closure);
  }
  EXPECT_GE(low, 1);  // the case has such grasps: the ranking had them to avoid
  EXPECT_GT(best.robustness->p_force_closure, 0.5);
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

TEST(RobustScoring, RobustRankingOrdersByProbabilityThenQuantile) {
  const Scene scene = example_scene("box.json");
  const ObjectPlan robust = plan(scene, barrett(), robust_request(0.005, 0.035, 8)).objects.front();
  ASSERT_GE(robust.grasps.size(), 2u);
  for (std::size_t g = 1; g < robust.grasps.size(); ++g) {
    const GraspRobustness& a = *robust.grasps[g - 1].robustness;
    const GraspRobustness& b = *robust.grasps[g].robustness;
    EXPECT_TRUE(a.p_force_closure > b.p_force_closure ||
                (a.p_force_closure == b.p_force_closure && a.epsilon_q25 >= b.epsilon_q25))
        << g;
  }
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
}

}  // namespace
}  // namespace primgrasp
