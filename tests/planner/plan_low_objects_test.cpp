// The thesis's objects that lie low on the table (the spectacle case, the sponge, the creme
// tube: 40-50 mm high) get only top grasps from the planner. The Barrett palm is about 89 mm
// across and the thumb's and fingers' first joints sit 50 mm from its centre, so a palm
// facing the object from the side or an end, centred at the object's height, reaches below
// the table before it moves. These tests pin that reason (planner/README.md, "Low objects":
// it is why the lift-and-shake check of these objects only ever sees top grasps).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <primgrasp/planner/grasp_object.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

#include "support/example_scenes.hpp"
#include "support/grasp_fixtures.hpp"

namespace primgrasp {
namespace {

using testing::barrett;
using testing::example_scene;
using ::testing::HasSubstr;

const char* const kLowObjects[] = {"spectacle_case.json", "sponge.json", "creme_tube.json"};

/// Cosine of the angle between a grasp's approach and straight down (the scenes' table
/// frame has +z up).
double downwardness(const Eigen::Vector3d& approach) { return -approach.normalized().z(); }

// Every candidate that does not come from above (its approach more than 60 deg from straight
// down: the sides, the ends, the 45 deg and lower azimuths of a lying cylinder, the bottom)
// is refused, and all but a few because of the table: its start pose has a link below it, or
// the hand reaches it on the way in. The few others start inside the object itself (the
// creme tube's cone base faces its own cylinder). No other rule hides a side grasp.
TEST(LowObjects, EveryCandidateNotFromAboveIsRefusedAndAlmostAllByTheTable) {
  const HandModel& hand = barrett();
  const HandCollisionModel collision(hand);
  for (const std::string file : kLowObjects) {
    SCOPED_TRACE(file);
    const Scene scene = example_scene(file);
    const GraspObject object(scene.objects[0]);
    const std::vector<GraspCandidate> candidates = plan_candidates(scene.objects[0], scene, hand);
    std::size_t not_from_above = 0, by_table = 0;
    for (const GraspCandidate& candidate : candidates) {
      if (downwardness(candidate.approach()) >= std::cos(M_PI / 3.0)) continue;
      ++not_from_above;
      SCOPED_TRACE(candidate.label);
      const GraspOutcome outcome = execute_candidate(object, collision, candidate,
                                                     candidate_grasp_request(candidate, scene));
      const bool table =
          outcome.touched_table || outcome.rejected.find("table") != std::string::npos;
      if (table) {
        ++by_table;
      } else {
        EXPECT_THAT(outcome.rejected, HasSubstr("intersects the object"));
      }
    }
    // Most of the candidates: 6 of 8 azimuths of each side ring, the ends, 5 of 6 box faces.
    EXPECT_GT(2 * not_from_above, candidates.size());
    EXPECT_GT(10 * by_table, 9 * not_from_above);
  }
}

// Hence what plan() keeps of them: top grasps only, within 30 deg of straight down.
TEST(LowObjects, EveryKeptPlannerGraspOfALyingObjectComesFromAbove) {
  for (const std::string file : kLowObjects) {
    SCOPED_TRACE(file);
    PlanRequest request;
    request.top_k = 100;
    const ObjectPlan plan = primgrasp::plan(example_scene(file), barrett(), request).objects[0];
    ASSERT_FALSE(plan.grasps.empty());
    EXPECT_GT(2 * plan.start_in_collision, plan.candidates);
    for (const PlannedGrasp& g : plan.grasps)
      EXPECT_GT(downwardness(g.pose.linear().col(2)), std::cos(M_PI / 6.0))
          << "candidate " << g.candidate;
  }
}

}  // namespace
}  // namespace primgrasp
