// The planning API end to end on every example scene (issue 5's acceptance), its request
// checks, determinism over thread counts, and GraspIt!'s mug.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/candidates.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

#include "support/example_scenes.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/hand_above_table.hpp"
#include "support/planned_grasp_joints.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

using testing::barrett;
using testing::example_scenes;
using ::testing::HasSubstr;
using testing::joints_of;
using testing::lowest_above_table;

struct PlannedScene {
  Scene scene;
  PlanResult result;
};

/// Every example scene planned once with both methods (shared by the tests below).
const std::map<std::string, PlannedScene>& planned_examples() {
  static const std::map<std::string, PlannedScene> planned = [] {
    std::map<std::string, PlannedScene> out;
    PlanRequest request;
    request.method = PlanMethod::Both;
    for (const auto& file : example_scenes()) {
      PlannedScene p{load_scene(file), {}};
      p.result = plan(p.scene, barrett(), request);
      out.emplace(file.filename().string(), std::move(p));
    }
    return out;
  }();
  return planned;
}

TEST(Plan, EveryExampleObjectGetsAForceClosureGrasp) {
  ASSERT_FALSE(example_scenes().empty());
  for (const auto& [file, p] : planned_examples()) {
    ASSERT_EQ(p.result.objects.size(), p.scene.objects.size()) << file;
    for (const ObjectPlan& object : p.result.objects) {
      EXPECT_GT(object.force_closure, 0u) << file << ": " << object.name;
      ASSERT_FALSE(object.grasps.empty()) << file << ": " << object.name;
      EXPECT_TRUE(object.grasps.front().quality.force_closure) << file << ": " << object.name;
      EXPECT_GT(object.grasps.front().quality.epsilon, 0.0) << file << ": " << object.name;
      EXPECT_LE(object.executed, object.candidates);
      EXPECT_GE(object.closings, object.executed);
    }
  }
}

TEST(Plan, GraspsAreRankedAndAtMostTopK) {
  for (const auto& [file, p] : planned_examples())
    for (const ObjectPlan& object : p.result.objects) {
      std::size_t planner = 0;
      for (std::size_t i = 0; i < object.grasps.size(); ++i) {
        if (object.grasps[i].method == GraspMethod::Planner) ++planner;
        if (i > 0) {
          EXPECT_FALSE(ranks_before(object.grasps[i], object.grasps[i - 1]))
              << file << ": " << object.name << " rank " << i + 1;
        }
      }
      EXPECT_LE(planner, 10u) << file << ": " << object.name;  // top_k default
    }
}

TEST(Plan, NoGraspTouchesTheTableOrPenetratesTheObject) {
  const HandModel& hand = barrett();
  for (const auto& [file, p] : planned_examples()) {
    for (std::size_t o = 0; o < p.scene.objects.size(); ++o) {
      const Object& object = p.scene.objects[o];
      for (const PlannedGrasp& grasp : p.result.objects[o].grasps) {
        const Eigen::VectorXd joints = joints_of(grasp, hand);
        // The simulator stops links 0.1..0.2 mm off a mesh that lies up to 0.1 mm inside the
        // primitives: 0.3 mm of overlap with the exact surface is the most it may show.
        EXPECT_LT(testing::deepest_penetration(object, hand, grasp.pose, joints), 3e-4)
            << file << ": " << object.name << " " << grasp.label;
        if (p.scene.table) {
          EXPECT_GT(lowest_above_table(*p.scene.table, hand, grasp.pose, joints), 0.0)
              << file << ": " << object.name << " " << grasp.label;
        }
      }
    }
  }
}

TEST(Plan, ContactsLieOnTheSurfaceWithOutwardNormals) {
  for (const auto& [file, p] : planned_examples()) {
    for (std::size_t o = 0; o < p.scene.objects.size(); ++o) {
      const Object& object = p.scene.objects[o];
      for (const PlannedGrasp& grasp : p.result.objects[o].grasps) {
        EXPECT_FALSE(grasp.contacts.empty()) << grasp.label;
        for (const Contact& c : grasp.contacts) {
          EXPECT_LT(std::abs(signed_distance(object, c.position)), 1e-3)
              << file << ": " << object.name << " " << grasp.label << " " << c.link;
          EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
          // Outward: the signed distance grows along the normal (a derivative of at least
          // 0.5 allows the normal of one face at an edge; exactly 0.5 on the ridge where two
          // primitives meet, such as the creme tube's cylinder and nozzle: inside, the point
          // lies on their shared cap, where the minimum of the primitives' distances is 0).
          const double h = 1e-3;
          const double rise = signed_distance(object, c.position + h * c.normal) -
                              signed_distance(object, c.position - h * c.normal);
          EXPECT_GT(rise, (1.0 - 1e-9) * h)
              << file << ": " << object.name << " " << grasp.label << " " << c.link;
        }
      }
    }
  }
}

TEST(Plan, PlannerBestIsAtLeastTheHeuristic) {
  for (const auto& [file, p] : planned_examples()) {
    for (const ObjectPlan& object : p.result.objects) {
      ASSERT_FALSE(object.grasps.empty());
      double best_planner = 0.0;
      for (const PlannedGrasp& g : object.grasps)
        if (g.method == GraspMethod::Planner)
          best_planner = std::max(best_planner, g.quality.epsilon);
      const double heuristic = object.heuristic ? object.heuristic->quality.epsilon : 0.0;
      std::cout << "[ plan     ] " << file << " " << object.name << ": planner " << best_planner
                << ", heuristic " << heuristic
                << (object.heuristic ? "" : " (" + object.heuristic_failure + ")") << "\n";
      // Issue 5's acceptance, on every object: the cracker box needs the box faces' thumb
      // flips, the lying spectacle case the raised variants (plan_candidates()). Where the
      // planner's best is the heuristic's own pose (cracker box), the two poses are built by
      // different arithmetic and their epsilons differ in the last bits (5e-16): "at least"
      // up to 1e-12 relative.
      EXPECT_GE(best_planner, heuristic * (1.0 - 1e-12)) << file << ": " << object.name;
      if (!object.heuristic) {
        EXPECT_FALSE(object.heuristic_failure.empty());
      }
    }
  }
}

/// The planner grasps plan() returns, for each of `requests` (which differ in top_k and
/// include_without_force_closure only), against a reference that executes every candidate
/// with the volume computed in the simulator (qhull at every closing) and ranks them all:
/// pass 2's volume from the stored contacts of the few grasps it needs must give the same
/// grasps, in the same order, with the same qualities, poses and contacts.
void expect_same_as_executing_every_candidate_with_volume(
    const std::string& file, const std::vector<PlanRequest>& requests) {
  SCOPED_TRACE(file);
  const Scene scene = testing::example_scene(file);
  const HandModel& hand = barrett();
  const HandCollisionModel collision(hand);
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const GraspObject object(scene.objects[o]);
    const std::vector<GraspCandidate> candidates =
        plan_candidates(scene.objects[o], scene, hand, requests.front());
    std::vector<PlannedGrasp> executed;  // every grasp executed to a closing, off the table
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const GraspOutcome outcome =
          execute_candidate(object, collision, candidates[i],
                            candidate_grasp_request(candidates[i], scene, requests.front()));
      if (!outcome.rejected.empty() || !outcome.made_contact || outcome.touched_table) continue;
      PlannedGrasp g;
      g.quality = outcome.quality;
      g.candidate = i;
      g.pose = outcome.palm_pose;
      g.contacts = outcome.contacts;
      executed.push_back(g);
    }
    std::sort(executed.begin(), executed.end(), ranks_before);
    for (const PlanRequest& request : requests) {
      SCOPED_TRACE("top_k " + std::to_string(request.top_k) +
                   (request.include_without_force_closure ? ", all" : ""));
      const PlanResult result = plan(scene, hand, request);
      ASSERT_EQ(candidates.size(), result.objects[o].candidates);
      std::vector<const PlannedGrasp*> reference;
      for (const PlannedGrasp& g : executed)
        if (reference.size() < static_cast<std::size_t>(request.top_k) &&
            (g.quality.force_closure || request.include_without_force_closure))
          reference.push_back(&g);
      std::vector<const PlannedGrasp*> planned;
      for (const PlannedGrasp& g : result.objects[o].grasps)
        if (g.method == GraspMethod::Planner) planned.push_back(&g);
      ASSERT_EQ(planned.size(), reference.size());
      for (std::size_t r = 0; r < reference.size(); ++r) {
        const PlannedGrasp& got = *planned[r];
        const PlannedGrasp& want = *reference[r];
        SCOPED_TRACE("rank " + std::to_string(r + 1) + ": " + got.label);
        // Pass 2 scores one grasp per congruence class and gives its quality to the others,
        // so congruent grasps tie exactly (then the candidate index decides) where the
        // reference's separate hulls differ by roundoff: the same keys at every rank (1e-9
        // relative), the same grasp up to such ties, and each grasp as executed.
        EXPECT_EQ(got.quality.force_closure, want.quality.force_closure);
        EXPECT_NEAR(got.quality.epsilon, want.quality.epsilon, 1e-9 * want.quality.epsilon);
        EXPECT_NEAR(got.quality.volume, want.quality.volume, 1e-9 * want.quality.volume);
        if (want.quality.force_closure) {
          EXPECT_GT(got.quality.volume, 0.0);
        }
        const auto own = std::find_if(executed.begin(), executed.end(), [&](const PlannedGrasp& g) {
          return g.candidate == got.candidate;
        });
        ASSERT_NE(own, executed.end());
        EXPECT_NEAR(own->quality.epsilon, want.quality.epsilon, 1e-9 * want.quality.epsilon);
        EXPECT_NEAR(own->quality.volume, want.quality.volume, 1e-9 * want.quality.volume);
        EXPECT_NEAR(got.quality.epsilon, own->quality.epsilon, 1e-9 * own->quality.epsilon);
        EXPECT_NEAR(got.quality.volume, own->quality.volume, 1e-9 * own->quality.volume);
        EXPECT_TRUE(got.pose.matrix() == own->pose.matrix());
        ASSERT_EQ(got.contacts.size(), own->contacts.size());
        for (std::size_t c = 0; c < got.contacts.size(); ++c)
          EXPECT_TRUE(got.contacts[c].position == own->contacts[c].position);
      }
    }
  }
}

TEST(Plan, VolumeFromStoredContactsEqualsExecutingWithTheVolume) {
  PlanRequest request;
  request.method = PlanMethod::Both;
  PlanRequest small_k = request;  // the boundary of the top k falls among equal epsilons
  small_k.top_k = 3;
  PlanRequest all = request;  // grasps without force closure tie at 0: the volume ranks them
  all.top_k = 1000;
  all.include_without_force_closure = true;
  // bottle: two primitives; spectacle_case: raised variants; cracker_box: a box with many
  // grasps of equal epsilon by symmetry, where the volume decides the order.
  expect_same_as_executing_every_candidate_with_volume("bottle.json", {request, all});
  expect_same_as_executing_every_candidate_with_volume("spectacle_case.json", {request});
  expect_same_as_executing_every_candidate_with_volume("cracker_box.json", {request, small_k});
  // soccer_ball: 95 of 112 grasps tie in epsilon by the sphere's symmetry; pass 2 scores one
  // per congruence class (and the heuristic's class from the heuristic's hull).
  expect_same_as_executing_every_candidate_with_volume("soccer_ball.json", {request});
}

TEST(Plan, TopKChangesOnlyHowManyAreReturned) {
  // With top_k = 1 pass 2 scores only the best grasp and its ties; every kept grasp is still
  // counted, and the best is the same grasp with the same volume.
  const Scene scene = testing::example_scene("bottle.json");
  PlanRequest request;
  request.top_k = 1;
  const PlanResult one = plan(scene, barrett(), request);
  request.top_k = 1000;
  const PlanResult all = plan(scene, barrett(), request);
  ASSERT_EQ(one.objects[0].grasps.size(), 1u);
  EXPECT_EQ(one.objects[0].planner_kept, all.objects[0].planner_kept);
  EXPECT_GT(all.objects[0].planner_kept, 10u);
  EXPECT_EQ(one.objects[0].grasps[0].candidate, all.objects[0].grasps[0].candidate);
  EXPECT_EQ(one.objects[0].grasps[0].quality.volume, all.objects[0].grasps[0].quality.volume);
}

TEST(Plan, RaisedVariantsCloseAboveTheLyingSpectacleCase) {
  // The thin case lying on the table (r 25 mm): its straight-down candidates get raised
  // variants; a raised one closes from above without touching the table and has force
  // closure, as the heuristic's raised grasp does.
  const Scene scene = testing::example_scene("spectacle_case.json");
  const std::vector<GraspCandidate> candidates =
      plan_candidates(scene.objects[0], scene, barrett(), PlanRequest{});
  std::size_t raised = 0;
  for (const GraspCandidate& c : candidates)
    if (c.max_approach) {
      ++raised;
      EXPECT_THAT(c.label, HasSubstr(" raised"));
      EXPECT_LT(c.approach().z(), -0.99) << c.label;
    }
  EXPECT_EQ(raised, 6u);  // 3 planes x (wrap, axial) from the top
  PlanRequest request;
  request.top_k = 1000;
  const PlanResult result = plan(scene, barrett(), request);
  bool raised_with_force_closure = false;
  for (const PlannedGrasp& g : result.objects[0].grasps)
    if (candidates[g.candidate].max_approach && g.quality.force_closure)
      raised_with_force_closure = true;
  EXPECT_TRUE(raised_with_force_closure);
}

TEST(Plan, CompareCountsPlannerGraspsBeatingTheHeuristic) {
  const Scene scene = testing::example_scene("bottle.json");
  const Comparison comparison = compare(scene, barrett());
  ASSERT_EQ(comparison.objects.size(), scene.objects.size());
  const ObjectComparison& row = comparison.objects[0];
  ASSERT_TRUE(row.planner_best.has_value());
  EXPECT_EQ(row.planner_best->method, GraspMethod::Planner);
  EXPECT_LE(row.beat_heuristic, row.planner_grasps);
  if (row.heuristic) {
    EXPECT_EQ(row.heuristic->method, GraspMethod::Heuristic);
    // The best planner grasp beats the heuristic exactly when some planner grasp does.
    EXPECT_EQ(row.beat_heuristic > 0, ranks_before(*row.planner_best, *row.heuristic));
  }
}

TEST(Plan, SameResultAtAnyThreadCount) {
  const Scene scene = testing::example_scene("bottle.json");
  PlanRequest one;
  one.method = PlanMethod::Both;
  one.include_without_force_closure = true;
  one.top_k = 1000;
  PlanRequest two = one;
  two.threads = 2;
  const PlanResult a = plan(scene, barrett(), one);
  const PlanResult b = plan(scene, barrett(), two);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t o = 0; o < a.objects.size(); ++o) {
    ASSERT_EQ(a.objects[o].grasps.size(), b.objects[o].grasps.size());
    EXPECT_EQ(a.objects[o].closings, b.objects[o].closings);
    for (std::size_t i = 0; i < a.objects[o].grasps.size(); ++i) {
      const PlannedGrasp& x = a.objects[o].grasps[i];
      const PlannedGrasp& y = b.objects[o].grasps[i];
      EXPECT_EQ(x.label, y.label);
      EXPECT_EQ(x.quality.epsilon, y.quality.epsilon);  // bit for bit
      EXPECT_TRUE(x.pose.matrix() == y.pose.matrix());
    }
  }
}

TEST(Plan, WithoutForceClosureOnlyWhenAsked) {
  const Scene scene = testing::example_scene("bottle.json");
  PlanRequest request;
  request.top_k = 1000;
  const PlanResult strict = plan(scene, barrett(), request);
  request.include_without_force_closure = true;
  const PlanResult all = plan(scene, barrett(), request);
  for (const PlannedGrasp& g : strict.objects[0].grasps) EXPECT_TRUE(g.quality.force_closure);
  EXPECT_EQ(strict.objects[0].grasps.size(), strict.objects[0].force_closure);
  EXPECT_GE(all.objects[0].grasps.size(), strict.objects[0].grasps.size());
}

TEST(Plan, TopKLimitsThePlannerGrasps) {
  const Scene scene = testing::example_scene("bottle.json");
  PlanRequest request;
  request.top_k = 3;
  const PlanResult result = plan(scene, barrett(), request);
  EXPECT_EQ(result.objects[0].grasps.size(), 3u);
  request.method = PlanMethod::Heuristic;
  const PlanResult heuristic = plan(scene, barrett(), request);
  EXPECT_EQ(heuristic.objects[0].candidates, 0u);
  for (const PlannedGrasp& g : heuristic.objects[0].grasps)
    EXPECT_EQ(g.method, GraspMethod::Heuristic);
}

TEST(Plan, HeuristicExecutesOnTheFlatSponge) {
  // The sponge lies flat on the table: its heuristic grasp comes from the top, raised, and
  // executes (the side grasp it had started with the palm below the table): contacts on the
  // object, no table touch (plan() reports a failure for either), force closure.
  const Scene scene = testing::example_scene("sponge.json");
  PlanRequest request;
  request.method = PlanMethod::Heuristic;
  const PlanResult result = plan(scene, barrett(), request);
  ASSERT_EQ(result.objects.size(), 1u);
  const ObjectPlan& sponge = result.objects[0];
  EXPECT_EQ(sponge.heuristic_failure, "");
  ASSERT_TRUE(sponge.heuristic.has_value());
  EXPECT_EQ(sponge.heuristic->label, "heuristic box flat top raised");
  EXPECT_GE(sponge.heuristic->contacts.size(), 3u);
  EXPECT_TRUE(sponge.heuristic->quality.force_closure);
  for (const Contact& contact : sponge.heuristic->contacts)
    EXPECT_GT(contact.position.z(), 1e-3);  // on the sponge, not at the table
}

TEST(Plan, MeshOnlyObjectIsSampledFromItsPrincipalBox) {
  Object box_mesh;
  box_mesh.name = "carton";
  MeshBody body;
  body.mesh = tessellate(Box{{0, 0, 0.05}, {0.06, 0.08, 0.1}, Eigen::Quaterniond::Identity()});
  box_mesh.mesh = body;
  Scene scene;
  scene.table = Table{};
  scene.objects.push_back(box_mesh);
  const PlanResult result = plan(scene, barrett());
  ASSERT_EQ(result.objects.size(), 1u);
  EXPECT_GT(result.objects[0].candidates, 0u);
  EXPECT_GT(result.objects[0].force_closure, 0u);
}

TEST(Plan, SoccerBallGetsCandidatesFromTheHandsOwnSpan) {
  // r 0.11 m: wider than CandidateRequest's fixed 0.18 m gate, within the open Barrett hand's
  // 0.31 m fingertip-to-thumb span.
  const Scene scene = testing::example_scene("soccer_ball.json");
  PlanRequest fixed_gate;
  fixed_gate.max_span = CandidateRequest{}.max_span;
  EXPECT_EQ(plan(scene, barrett(), fixed_gate).objects[0].candidates, 0u);
  const PlanResult result = plan(scene, barrett());
  EXPECT_GT(result.objects[0].candidates, 0u);
  EXPECT_GT(result.objects[0].force_closure, 0u);
}

TEST(Plan, BadRequestsNameTheField) {
  const Scene scene = testing::example_scene("bottle.json");
  auto message = [&](const PlanRequest& request) {
    try {
      plan(scene, barrett(), request);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PlanRequest r;
  r.top_k = 0;
  EXPECT_THAT(message(r), HasSubstr("PlanRequest.top_k: must be >= 1, got 0"));
  r = {};
  r.mu = -1.0;
  EXPECT_THAT(message(r), HasSubstr("PlanRequest.mu: must be finite and positive, got -1"));
  r = {};
  r.density = 4;
  EXPECT_THAT(message(r), HasSubstr("PlanRequest.density: must be 1, 2 or 3, got 4"));
  r = {};
  r.threads = -1;
  EXPECT_THAT(message(r), HasSubstr("PlanRequest.threads: must be within [0, 256]"));
  r = {};
  r.view_direction = Eigen::Vector3d::Zero();
  EXPECT_THAT(message(r), HasSubstr("PlanRequest.view_direction"));
  EXPECT_EQ(parse_plan_method("both"), PlanMethod::Both);
  EXPECT_FALSE(parse_plan_method("random").has_value());
}

TEST(Plan, GraspItMugWithGraspItMaterials) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Scene scene = load_scene(data / "graspit_mug" / "mug_scene.json");
  // The mug is glass; the Barrett description makes its links wood and its palm plastic, so
  // the material table gives GraspIt!'s 0.3 on the links and 0.2 on the palm.
  ASSERT_EQ(scene.objects.size(), 1u);
  ASSERT_EQ(scene.objects[0].material, Material::Glass);
  EXPECT_DOUBLE_EQ(friction_coefficient(Material::Wood, Material::Glass), 0.3);
  EXPECT_DOUBLE_EQ(friction_coefficient(Material::Plastic, Material::Glass), 0.2);
  const PlanResult result = plan(scene, barrett());
  const ObjectPlan& mug = result.objects[0];
  EXPECT_GT(mug.force_closure, 0u);
  ASSERT_FALSE(mug.grasps.empty());
  for (const Contact& c : mug.grasps.front().contacts)
    EXPECT_DOUBLE_EQ(c.mu, c.link == "bh_palm_link" ? 0.2 : 0.3) << c.link;
  std::cout << "[ mug      ] candidates " << mug.candidates << ", executed " << mug.executed
            << ", closings " << mug.closings << ", force closure " << mug.force_closure
            << ", best epsilon " << mug.grasps.front().quality.epsilon
            << " (GraspIt!: 72 candidates, 549 closings, 53 with quality > 0, best 0.128)\n";
  RecordProperty("mug_best_epsilon", std::to_string(mug.grasps.front().quality.epsilon));
}

}  // namespace
}  // namespace primgrasp

namespace primgrasp {
namespace {

TEST(Plan, SoccerBallEpsilonTiesFallIntoFewCongruenceClasses) {
  // What makes pass 2 cheap on the soccer ball: the simulator's grasps that tie in epsilon
  // (the sphere's rings of candidates) are congruent within the 1e-9 tolerance, so pass 2
  // needs a handful of hulls instead of one per tie.
  const Scene scene = testing::example_scene("soccer_ball.json");
  const HandModel& hand = barrett();
  const HandCollisionModel collision(hand);
  const GraspObject object(scene.objects[0]);
  const std::vector<GraspCandidate> candidates = plan_candidates(scene.objects[0], scene, hand);
  std::vector<GraspOutcome> kept;
  for (const GraspCandidate& candidate : candidates) {
    GraspRequest request = candidate_grasp_request(candidate, scene);
    request.compute_volume = false;
    GraspOutcome outcome = execute_candidate(object, collision, candidate, request);
    if (outcome.rejected.empty() && outcome.made_contact && !outcome.touched_table &&
        outcome.quality.force_closure)
      kept.push_back(std::move(outcome));
  }
  double best = 0.0;
  for (const GraspOutcome& g : kept) best = std::max(best, g.quality.epsilon);
  WrenchSpaceRequest quality_request;
  quality_request.center_of_mass = object.mass_properties().center_of_mass;
  quality_request.max_radius = object.mass_properties().max_radius;
  std::vector<WrenchCongruenceKey> classes;
  std::size_t ties = 0;
  for (const GraspOutcome& g : kept) {
    if (best - g.quality.epsilon > 1e-6 * best) continue;
    ++ties;
    const WrenchCongruenceKey key = wrench_congruence_key(g.contacts, quality_request);
    if (std::none_of(classes.begin(), classes.end(),
                     [&](const WrenchCongruenceKey& c) { return congruent(c, key); }))
      classes.push_back(key);
  }
  std::cout << "[ plan     ] soccer_ball: " << kept.size() << " force-closure grasps, " << ties
            << " tie the best epsilon, in " << classes.size() << " congruence classes\n";
  EXPECT_GT(ties, 50u);
  EXPECT_LE(classes.size(), 8u);
}

}  // namespace
}  // namespace primgrasp
