#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/trial/run_trials.hpp>
#include <primgrasp/trial/truth_scene.hpp>
#include <random>

#include "support/test_data.hpp"

namespace primgrasp::trial {
namespace {

using Eigen::Vector3d;
using ::testing::HasSubstr;

Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Isometry3d random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI * u(rng), random_unit(rng)).toRotationMatrix();
  T.translation() = Vector3d(u(rng), u(rng), u(rng));
  return T;
}

PlannedGrasp random_grasp(std::mt19937_64& rng) {
  PlannedGrasp g;
  g.pose = random_pose(rng);
  g.approach = g.pose.linear().col(2);
  g.contacts = {{"f1_tip", Vector3d(0.1, 0.2, 0.3), random_unit(rng)}};
  return g;
}

TEST(PositioningError, MovesThePalmByExactlyTheDistanceAndTurnsItByExactlyTheAngle) {
  std::mt19937_64 rng(11);
  const PositioningError error{0.005, 2.0 * M_PI / 180.0};
  for (int sample = 0; sample < 200; ++sample) {
    const PlannedGrasp g = random_grasp(rng);
    const PlannedGrasp e = with_positioning_error(g, error, random_unit(rng), random_unit(rng));
    EXPECT_NEAR((e.pose.translation() - g.pose.translation()).norm(), 0.005, 1e-12);
    const Eigen::AngleAxisd turn(e.pose.linear() * g.pose.linear().transpose());
    EXPECT_NEAR(turn.angle(), error.angle, 1e-9);
    EXPECT_NEAR((e.approach - e.pose.linear().col(2)).norm(), 0.0, 1e-12)
        << "the approach turns with the palm";
  }
}

TEST(TransformedGrasp, MovesPoseApproachAndContactsRigidly) {
  std::mt19937_64 rng(12);
  for (int sample = 0; sample < 100; ++sample) {
    const PlannedGrasp g = random_grasp(rng);
    const Eigen::Isometry3d T = random_pose(rng);
    const PlannedGrasp t = transformed(g, T);
    EXPECT_TRUE(t.pose.isApprox(T * g.pose, 1e-12));
    EXPECT_NEAR((t.approach - T.linear() * g.approach).norm(), 0.0, 1e-12);
    EXPECT_NEAR((t.contacts[0].position - T * g.contacts[0].position).norm(), 0.0, 1e-12);
    const PlannedGrasp back = transformed(t, T.inverse());
    EXPECT_TRUE(back.pose.isApprox(g.pose, 1e-12));
    EXPECT_NEAR((back.contacts[0].normal - g.contacts[0].normal).norm(), 0.0, 1e-12);
  }
}

TEST(TrialRequest, BadFieldsAreNamed) {
  TrialRequest r;
  r.trials = 0;
  EXPECT_THAT([&] { validate(r); }, ::testing::ThrowsMessage<InputError>(
                                        HasSubstr("TrialRequest.trials: must be >= 1, got 0")));
  r = TrialRequest{};
  r.positioning_error.distance = -1;
  EXPECT_THAT([&] { validate(r); }, ::testing::ThrowsMessage<InputError>(HasSubstr(
                                        "TrialRequest.positioning_error.distance: must be >= 0")));
  r = TrialRequest{};
  r.viewpoint.height = 0;
  EXPECT_THAT([&] { validate(r); }, ::testing::ThrowsMessage<InputError>(HasSubstr(
                                        "TrialRequest.viewpoint.height: must be positive")));
  r = TrialRequest{};
  r.verify = VerifyRequest{};
  r.verify->samples = 0;
  EXPECT_THAT([&] { validate(r); }, ::testing::ThrowsMessage<InputError>(
                                        HasSubstr("VerifyRequest.samples: must be >= 1, got 0")));
}

TEST(RunTrials, ASceneWithoutATableIsRefused) {
  Scene scene;
  Object ball;
  ball.name = "ball";
  ball.primitives = {Sphere{Vector3d(0, 0, 0.05), 0.05}};
  scene.objects = {ball};
  EXPECT_THAT([&] { run_trials(scene, HandModel::barrett()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("needs a table")));
}

TEST(RunTrials, AnObjectPerceptionCannotSeeFailsEveryMethodForThatReasonWithVerifyToo) {
  // A 4 mm ball lies below perception's 1 cm object-point floor: no perceived object.
  Scene scene;
  scene.table = Table{};
  Object bead;
  bead.name = "bead";
  bead.primitives = {Sphere{Vector3d(0, 0, 0.004), 0.004}};
  scene.objects = {bead};
  TrialRequest request;
  request.verify = VerifyRequest{};
  const TrialRun run = run_trial(scene, 0, 0, HandModel::barrett(), request);
  ASSERT_FALSE(run.perception_failure.empty());
  for (const TrialGrasp* g : {&run.heuristic, &run.planner, &run.verified}) {
    EXPECT_FALSE(g->held());
    EXPECT_EQ(g->failure, "perception: " + run.perception_failure);
  }
}

TEST(TruthScene, UnsetDataFolderIsNamed) {
  const char* saved = std::getenv("PRIMGRASP_DATA");
  const std::string keep = saved ? saved : "";
  unsetenv("PRIMGRASP_DATA");
  const std::filesystem::path file = testing::source_dir() / "examples/trials/ycb_objects.json";
  EXPECT_THAT([&] { load_truth_scene(file); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "ycb_objects.json: objects[0].mesh: names $PRIMGRASP_DATA, which is not set")));
  if (saved) setenv("PRIMGRASP_DATA", keep.c_str(), 1);
}

TEST(TruthScene, YcbObjectsRestOnTheTableApart) {
  PRIMGRASP_REQUIRE_DATA(data);
  (void)data;
  const Scene scene = load_truth_scene(testing::source_dir() / "examples/trials/ycb_objects.json");
  ASSERT_EQ(scene.objects.size(), 9u);
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const Object& o : scene.objects) {
    ASSERT_TRUE(o.mesh.has_value()) << o.name;
    boxes.push_back(bounds(o.mesh->mesh));
    // The scans' lowest vertex, after the rotation that stands each object up, is put on z = 0.
    EXPECT_NEAR(boxes.back().min().z(), 0.0, 1e-4) << o.name;
  }
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j)
      EXPECT_FALSE(boxes[i].intersects(boxes[j]))
          << scene.objects[i].name << " and " << scene.objects[j].name;
}

TEST(TruthScene, ASceneWithoutDataPathsReadsAsLoadScene) {
  const std::filesystem::path file = testing::source_dir() / "examples/trials/thesis_objects.json";
  const Scene a = load_truth_scene(file), b = load_scene(file);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i)
    EXPECT_EQ(a.objects[i].name, b.objects[i].name);
  EXPECT_THAT([&] { load_truth_scene("/nonexistent.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("/nonexistent.json: no such file")));
}

}  // namespace
}  // namespace primgrasp::trial
