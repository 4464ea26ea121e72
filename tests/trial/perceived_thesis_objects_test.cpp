// Perception's primitives of the true thesis objects, seen from the trial's hand-mounted
// viewpoint (0.6 m above and 0.6 m in front, jittered in azimuth): primitives that describe the
// object the planner will grasp (issue 17's rule: an object rests on the table, no slab of a face).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/trial/run_trials.hpp>
#include <primgrasp/trial/truth_scene.hpp>
#include <string>
#include <vector>

#include "support/hand_above_table.hpp"
#include "support/hand_view.hpp"
#include "support/planned_grasp_joints.hpp"
#include "support/test_data.hpp"

namespace primgrasp::trial {
namespace {

const Scene& thesis_scene() {
  static const Scene scene =
      load_truth_scene(testing::source_dir() / "examples/trials/thesis_objects.json");
  return scene;
}

std::size_t object_index(const std::string& name) {
  const Scene& scene = thesis_scene();
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].name == name) return i;
  ADD_FAILURE() << "no object " << name;
  return 0;
}

struct SeenObject {
  std::vector<Primitive> primitives;  ///< of the perceived object with the most points, table frame
};

// The object alone on the table, seen from azimuth `azimuth` (rad about z, from +x), rendered
// with noise `seed`; the largest perceived object's primitives in the table frame.
SeenObject seen(const std::string& name, double azimuth, std::uint64_t seed) {
  const testing::HandView view = testing::hand_view_alone(
      thesis_scene(), thesis_scene().objects[object_index(name)], azimuth, seed);
  perception::PerceptionRequest perception;
  perception.threads = 1;
  const perception::PerceptionResult result = perception::extract(view.cloud.cloud, perception);
  SeenObject out;
  const perception::DetectedObject* largest = nullptr;
  for (const auto& object : result.objects) {
    if (object.primitives.empty()) continue;
    if (!largest || object.indices.size() > largest->indices.size()) largest = &object;
  }
  if (largest)
    for (const auto& detected : largest->primitives)
      out.primitives.push_back(primgrasp::transformed(detected.primitive, view.T_scene_camera));
  return out;
}

// Lowest point of the primitive's body (m, table frame: the table is z = 0).
double lowest(const Primitive& primitive) {
  Object body;
  body.primitives = {primitive};
  return bounds(collision_mesh(body)).min().z();
}

std::string describe(const std::vector<Primitive>& primitives) {
  std::string out;
  for (const auto& p : primitives) out += type_name(p) + " ";
  return out;
}

const double kViews[] = {-0.25, 0.0, 0.25};  // rad: the trial's +-15 deg of azimuth jitter

// The one box perception makes of the object in view `view` (noise seed `seed`); nullopt, with
// a failure naming what it made instead, otherwise.
std::optional<Box> one_box(const std::string& name, int view, std::uint64_t seed) {
  const SeenObject object = seen(name, kViews[view], seed);
  const Box* box =
      object.primitives.size() == 1 ? std::get_if<Box>(&object.primitives[0]) : nullptr;
  if (!box) {
    ADD_FAILURE() << name << " view " << view << ": " << describe(object.primitives);
    return std::nullopt;
  }
  return *box;
}

TEST(PerceivedThesisObjects, NoPrimitiveReachesUnderTheTableInAnyView) {
  for (const char* name : {"bottle", "box", "wooden_pentagon", "spectacle_case", "sponge",
                           "creme_tube", "massage_ball"}) {
    for (int view = 0; view < 3; ++view) {
      const SeenObject object = seen(name, kViews[view], 10 + view);
      ASSERT_FALSE(object.primitives.empty()) << name << " view " << view;
      for (const auto& p : object.primitives)
        EXPECT_GT(lowest(p), -0.018) << name << " view " << view << ": " << type_name(p);
    }
  }
}

TEST(PerceivedThesisObjects, SpectacleCaseIsABoxRestingOnTheTableNotACylinderUnderIt) {
  for (int view = 0; view < 3; ++view) {
    const auto box = one_box("spectacle_case", view, 20 + view);
    if (!box) continue;
    EXPECT_NEAR(lowest(*box), 0.0, 0.003);
    // The case is 0.16 long, 0.036 high and 0.06 across; the far side is hidden, so across is
    // a bound. Its length includes the rounded ends, which the cylinder fitted to its top does
    // not hold (0.13 from that cylinder's points alone); the far end's tip is hidden behind
    // the case's top, and the robust extent trims a few mm of the near tip.
    const Eigen::Vector3d size = box->size;
    EXPECT_NEAR(size.maxCoeff(), 0.16, 0.015) << size.transpose();
    EXPECT_NEAR(size.minCoeff(), 0.037, 0.004) << size.transpose();
  }
}

// The tube's flat end (4 mm high, the crimp seam 3 mm) lies below the object points' floor
// (1 cm); its points above the table's noise still bound the box: 0.16 long and 0.056 wide,
// not the 0.094 x 0.047 of the points above 1 cm.
TEST(PerceivedThesisObjects, CremeTubesBoxHoldsItsFlatEndBelowTheObjectPointsFloor) {
  for (int view = 0; view < 3; ++view) {
    const auto box = one_box("creme_tube", view, 50 + view);
    if (!box) continue;
    EXPECT_NEAR(lowest(*box), 0.0, 0.003);
    Eigen::Vector3d size = box->size;
    std::sort(size.data(), size.data() + 3);
    EXPECT_NEAR(size(2), 0.16, 0.01) << box->size.transpose();
    // Across, the far edge of the flat end is the least seen: 8 mm (the points above 1 cm
    // alone give 0.046-0.047, the round body's width).
    EXPECT_NEAR(size(1), 0.056, 0.008) << box->size.transpose();
    EXPECT_NEAR(size(0), 0.04, 0.004) << box->size.transpose();
  }
}

TEST(PerceivedThesisObjects, WoodenPentagonIsOneBoxWithoutAStrayPlane) {
  for (int view = 0; view < 3; ++view) {
    const auto box = one_box("wooden_pentagon", view, 30 + view);
    if (!box) continue;
    // The prism: 0.15 high, 0.0761 x 0.0724 across (circumradius 0.04).
    EXPECT_NEAR(box->size.maxCoeff(), 0.15, 0.005) << box->size.transpose();
    EXPECT_GT(box->size.minCoeff(), 0.06) << box->size.transpose();
    EXPECT_LT(box->size.minCoeff(), 0.08) << box->size.transpose();
  }
}

TEST(PerceivedThesisObjects, SpongeIsOneBoxInEveryView) {
  for (int view = 0; view < 3; ++view) {
    const auto box = one_box("sponge", view, 40 + view);
    if (!box) continue;
    EXPECT_NEAR(lowest(*box), 0.0, 0.003);
    EXPECT_NEAR(box->size.maxCoeff(), 0.09, 0.01) << box->size.transpose();
  }
}

// Segmentation may cut the bottle at its shoulder; the trial plans the piece with the most
// points (the body), and the neck is an obstacle.
TEST(RunTrials, BottleIsPlannedOnItsBodyCylinder) {
  TrialRequest request;
  const HandModel hand = HandModel::barrett();
  const TrialRun run = run_trial(thesis_scene(), object_index("bottle"), 0, hand, request);
  ASSERT_FALSE(run.primitives.empty()) << run.perception_failure;
  const auto* body = std::get_if<Cylinder>(&run.primitives[0]);
  ASSERT_NE(body, nullptr) << describe(run.primitives);
  EXPECT_NEAR(body->radius, 0.035, 0.003);
  EXPECT_GE(run.perceived_parts, 1);
}

// The camera sees each true object where physics has it: the cuddly toy of the scene file is
// not in a pose it rests in (it rolled 2.7 cm in the check's settle, after the camera had seen
// it), the box is.
TEST(RunTrials, TheTrueObjectComesToRestBeforeTheCameraSeesIt) {
  const HandModel hand = HandModel::barrett();
  TrialRequest request;
  request.plan.top_k = 1;
  const TrialRun toy = run_trial(thesis_scene(), object_index("cuddly_toy"), 0, hand, request);
  EXPECT_GT(toy.settle_moved, 0.005);
  const TrialRun box = run_trial(thesis_scene(), object_index("box"), 0, hand, request);
  EXPECT_LT(box.settle_moved, 0.001);
  EXPECT_LT(box.settle_turned, 0.01);
  request.settle = false;
  const TrialRun as_given = run_trial(thesis_scene(), object_index("cuddly_toy"), 0, hand, request);
  EXPECT_EQ(as_given.settle_moved, 0.0);
}

// The trial's planner keeps its table clearance (TrialRequest::plan, 5 mm) on the lying
// spectacle case, whose grasp without it closes with the fingertips just above the table (the
// trials' most frequent failure, the hand on the table under the positioning error). The
// clearance is kept from the table perception fitted; the true one may lie 1 mm off it.
TEST(RunTrials, ThePlannersGraspOfTheLyingSpectacleCaseKeepsTheTrialsTableClearance) {
  const HandModel hand = HandModel::barrett();
  TrialRequest request;
  ASSERT_EQ(request.plan.table_clearance, 0.005);
  auto lowest_hand = [&](const TrialRequest& r) {
    const TrialRun run = run_trial(thesis_scene(), object_index("spectacle_case"), 0, hand, r);
    EXPECT_TRUE(run.planner.planned) << run.planner.failure;
    if (!run.planner.planned) return 0.0;
    const PlannedGrasp& g = *run.planner.planned;
    return testing::lowest_above_table(*thesis_scene().table, hand, g.pose,
                                       testing::joints_of(g, hand));
  };
  EXPECT_GT(lowest_hand(request), 0.005 - 0.0015);
  request.plan.table_clearance = 0.0;
  EXPECT_LT(lowest_hand(request), 0.005 - 0.0015);
}

// Verified selection adds a third grasp; the planner needs more of its ranking for it (top_k),
// which must not change its best grasp nor the heuristic's.
TEST(RunTrials, VerificationChoosesTheFirstMostHeldCandidateAndLeavesTheOtherColumnsAlone) {
  const HandModel hand = HandModel::barrett();
  TrialRequest request;
  const TrialRun plain = run_trial(thesis_scene(), object_index("sponge"), 0, hand, request);
  request.verify = VerifyRequest{};
  request.verify->candidates = 3;
  request.verify->samples = 1;
  const TrialRun run = run_trial(thesis_scene(), object_index("sponge"), 0, hand, request);
  ASSERT_TRUE(run.planner.planned && plain.planner.planned) << run.planner.failure;
  EXPECT_TRUE(run.planner.planned->pose.isApprox(plain.planner.planned->pose, 1e-12));
  EXPECT_EQ(run.planner.held(), plain.planner.held());
  EXPECT_EQ(run.heuristic.held(), plain.heuristic.held());

  ASSERT_GE(run.verified_held.size(), 1u);
  ASSERT_LE(run.verified_held.size(), 3u);
  ASSERT_LT(run.verified_rank, run.verified_held.size());
  for (std::size_t k = 0; k < run.verified_held.size(); ++k) {
    if (k < run.verified_rank) {
      EXPECT_LT(run.verified_held[k], run.verified_held[run.verified_rank]);
    }
    EXPECT_LE(run.verified_held[k], run.verified_held[run.verified_rank]);
  }
  ASSERT_TRUE(run.verified.planned && run.verified.executed);
  EXPECT_NEAR(
      (run.verified.executed->pose.translation() - run.verified.planned->pose.translation()).norm(),
      request.positioning_error.distance, 1e-9);
  if (run.verified_rank == 0) {
    EXPECT_TRUE(run.verified.planned->pose.isApprox(run.planner.planned->pose, 1e-12));
    EXPECT_EQ(run.verified.held(), run.planner.held());
  } else {
    EXPECT_FALSE(run.verified.planned->pose.isApprox(run.planner.planned->pose, 1e-9));
  }
}

}  // namespace
}  // namespace primgrasp::trial
