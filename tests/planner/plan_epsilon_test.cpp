// plan()'s pass 1 decides force closure alone at every closing and computes epsilon once per
// congruence class of the kept grasps: every grasp's epsilon is grasp_quality()'s on its own
// contacts, members of one class share their first member's bits, and the nearest facet normal
// carried over by the congruence map is a facet normal of the member's own wrenches.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

#include "support/example_scenes.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

using testing::barrett;
using testing::example_scenes;

/// Every kept grasp (top_k large, with and without force closure), epsilon alone or with the
/// volume.
PlanRequest every_grasp(bool volume) {
  PlanRequest request;
  request.method = PlanMethod::Both;
  request.top_k = 100000;
  request.include_without_force_closure = true;
  request.grasp.compute_volume = volume;
  return request;
}

/// The quality options plan() scores the grasps of `object` with.
WrenchSpaceRequest quality_request(const GraspObject& object, bool volume) {
  GraspRequest grasp;
  grasp.compute_volume = volume;
  return quality_request_for(object, grasp);
}

double support(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches,
               const Eigen::Matrix<double, 6, 1>& direction) {
  return (direction.transpose() * wrenches).maxCoeff();
}

TEST(PlanEpsilon, EveryGraspsEpsilonIsGraspQualityOfItsContacts) {
  // Epsilon alone: pass 1's class representative is scored by the same expanding polytope,
  // and congruent wrench sets give it within roundoff (1e-12 relative); force closure is the
  // grasp's own decision.
  ASSERT_FALSE(example_scenes().empty());
  std::size_t checked = 0;
  for (const auto& file : example_scenes()) {
    const Scene scene = load_scene(file);
    const PlanResult result = plan(scene, barrett(), every_grasp(false));
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      const GraspObject object(scene.objects[o]);
      const WrenchSpaceRequest r = quality_request(object, false);
      for (const PlannedGrasp& g : result.objects[o].grasps) {
        SCOPED_TRACE(file.filename().string() + " " + scene.objects[o].name + ": " + g.label);
        const GraspQuality own = grasp_quality(g.contacts, r);
        EXPECT_EQ(g.quality.force_closure, own.force_closure);
        EXPECT_NEAR(g.quality.epsilon, own.epsilon, 1e-12 * own.epsilon);
        EXPECT_EQ(g.quality.volume, 0.0);
        if (g.method == GraspMethod::Heuristic) {
          EXPECT_EQ(g.quality.epsilon, own.epsilon);  // scored on its own, bit for bit
        }
        if (own.force_closure) {
          // The shared normal, mapped, is the member's own nearest facet: its support on the
          // member's wrenches is epsilon.
          EXPECT_NEAR(g.quality.nearest_facet_normal.norm(), 1.0, 1e-12);
          EXPECT_NEAR(support(contact_wrenches(g.contacts, r), g.quality.nearest_facet_normal),
                      own.epsilon, 1e-9 * own.epsilon);
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 300u);  // 439 today, over all example objects
}

TEST(PlanEpsilon, WithTheVolumeEveryGraspsEpsilonIsGraspQualityOfItsContacts) {
  // With the volume, the grasps pass 2 rescored carry qhull's epsilon of their class (or of
  // the heuristic's congruent grasp), the others pass 1's: either is the grasp's own
  // grasp_quality() within roundoff (qhull and the polytope agree within 1e-9 relative).
  for (const std::string file : {"soccer_ball.json", "bottle.json"}) {
    const Scene scene = testing::example_scene(file);
    const PlanResult result = plan(scene, barrett(), every_grasp(true));
    const GraspObject object(scene.objects[0]);
    const WrenchSpaceRequest r = quality_request(object, true);
    for (const PlannedGrasp& g : result.objects[0].grasps) {
      SCOPED_TRACE(file + ": " + g.label);
      const GraspQuality own = grasp_quality(g.contacts, r);
      EXPECT_EQ(g.quality.force_closure, own.force_closure);
      EXPECT_NEAR(g.quality.epsilon, own.epsilon, 1e-9 * own.epsilon);
    }
  }
}

TEST(PlanEpsilon, SoccerBallClassMembersShareTheirEpsilonBitForBit) {
  // The sphere's rings of candidates: congruent grasps, one epsilon per class (the first
  // member's), so their ties are exact and the candidate index orders them.
  const Scene scene = testing::example_scene("soccer_ball.json");
  const PlanResult result = plan(scene, barrett(), every_grasp(false));
  const GraspObject object(scene.objects[0]);
  const WrenchSpaceRequest r = quality_request(object, false);
  struct Class {
    WrenchCongruenceKey key;
    std::vector<const PlannedGrasp*> members;
  };
  std::vector<Class> classes;
  std::vector<const PlannedGrasp*> planner;
  for (const PlannedGrasp& g : result.objects[0].grasps)
    if (g.method == GraspMethod::Planner && g.quality.force_closure) planner.push_back(&g);
  std::sort(planner.begin(), planner.end(), [](const PlannedGrasp* a, const PlannedGrasp* b) {
    return a->candidate < b->candidate;
  });
  for (const PlannedGrasp* g : planner) {
    WrenchCongruenceKey key = wrench_congruence_key(g->contacts, r);
    const auto c = std::find_if(classes.begin(), classes.end(),
                                [&](const Class& k) { return congruent(k.key, key); });
    if (c == classes.end()) {
      classes.push_back({std::move(key), {g}});
    } else {
      c->members.push_back(g);
    }
  }
  std::size_t largest = 0;
  std::size_t exact_ties = 0;
  for (const Class& c : classes) {
    largest = std::max(largest, c.members.size());
    const PlannedGrasp& first = *c.members.front();
    EXPECT_EQ(first.quality.epsilon, grasp_quality(first.contacts, r).epsilon) << first.label;
    for (const PlannedGrasp* m : c.members) {
      EXPECT_EQ(m->quality.epsilon, first.quality.epsilon) << m->label << " vs " << first.label;
      if (m != &first && m->quality.epsilon == first.quality.epsilon) ++exact_ties;
    }
  }
  EXPECT_GT(largest, 50u);  // most of the 112 force-closure grasps
  EXPECT_GT(exact_ties, 50u);
  EXPECT_LE(classes.size(), 8u);
}

TEST(PlanEpsilon, SoccerBallSameBitsAtOneAndTwoThreads) {
  const Scene scene = testing::example_scene("soccer_ball.json");
  for (bool volume : {false, true}) {
    PlanRequest one = every_grasp(volume);
    PlanRequest two = one;
    two.threads = 2;
    const ObjectPlan a = plan(scene, barrett(), one).objects[0];
    const ObjectPlan b = plan(scene, barrett(), two).objects[0];
    ASSERT_EQ(a.grasps.size(), b.grasps.size());
    EXPECT_EQ(a.force_closure, b.force_closure);
    for (std::size_t i = 0; i < a.grasps.size(); ++i) {
      EXPECT_EQ(a.grasps[i].candidate, b.grasps[i].candidate) << i;
      EXPECT_EQ(a.grasps[i].quality.epsilon, b.grasps[i].quality.epsilon) << i;
      EXPECT_EQ(a.grasps[i].quality.volume, b.grasps[i].quality.volume) << i;
      EXPECT_TRUE(a.grasps[i].quality.nearest_facet_normal ==
                  b.grasps[i].quality.nearest_facet_normal)
          << i;
    }
  }
}

TEST(PlanEpsilon, PlanIgnoresTheRequestsComputeEpsilon) {
  // PlanRequest::grasp.compute_epsilon = false must not leave the heuristic grasp (executed
  // with the request's knobs) or any planner grasp without its epsilon.
  const Scene scene = testing::example_scene("box.json");
  PlanRequest request;
  request.method = PlanMethod::Both;
  PlanRequest decision_only = request;
  decision_only.grasp.compute_epsilon = false;
  const ObjectPlan a = plan(scene, barrett(), request).objects[0];
  const ObjectPlan b = plan(scene, barrett(), decision_only).objects[0];
  ASSERT_TRUE(a.heuristic.has_value());
  ASSERT_TRUE(b.heuristic.has_value());
  EXPECT_EQ(a.heuristic->quality.epsilon, b.heuristic->quality.epsilon);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  ASSERT_FALSE(a.grasps.empty());
  EXPECT_GT(b.grasps.front().quality.epsilon, 0.0);
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].candidate, b.grasps[i].candidate) << i;
    EXPECT_EQ(a.grasps[i].quality.epsilon, b.grasps[i].quality.epsilon) << i;
    EXPECT_EQ(a.grasps[i].quality.volume, b.grasps[i].quality.volume) << i;
  }
}

TEST(PlanEpsilon, ForceClosureOnlyExecutionKeepsTheDecisionAndTheClosing) {
  // GraspRequest::compute_epsilon = false: the same back-offs and contacts as the full
  // quality, reported with epsilon 0 (what pass 1 runs).
  const Scene scene = testing::example_scene("cuddly_toy.json");
  const HandModel& hand = barrett();
  const HandCollisionModel collision(hand);
  const GraspObject object(scene.objects[0]);
  const std::vector<GraspCandidate> candidates = plan_candidates(scene.objects[0], scene, hand);
  ASSERT_FALSE(candidates.empty());
  std::size_t force_closure = 0;
  for (std::size_t i = 0; i < candidates.size(); i += 3) {
    GraspRequest full = candidate_grasp_request(candidates[i], scene);
    full.compute_volume = false;
    GraspRequest decision = full;
    decision.compute_epsilon = false;
    const GraspOutcome a = execute_candidate(object, collision, candidates[i], full);
    const GraspOutcome b = execute_candidate(object, collision, candidates[i], decision);
    SCOPED_TRACE(candidates[i].label);
    EXPECT_EQ(a.quality.force_closure, b.quality.force_closure);
    EXPECT_EQ(a.backoffs, b.backoffs);
    EXPECT_EQ(a.closings, b.closings);
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    for (std::size_t c = 0; c < a.contacts.size(); ++c)
      EXPECT_TRUE(a.contacts[c].position == b.contacts[c].position);
    EXPECT_EQ(b.quality.epsilon, 0.0);
    if (a.quality.force_closure) ++force_closure;
  }
  EXPECT_GT(force_closure, 5u);
}

}  // namespace
}  // namespace primgrasp
