// settle_scene(): objects given in poses they do not rest in come to rest on the table, in
// the world check_grasp() uses; objects already at rest stay put.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/settle_scene.hpp>
#include <random>

#include "support/example_scenes.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

constexpr double kDeg = M_PI / 180.0;

Scene table_scene() {
  Scene scene;
  scene.table = Table{};
  return scene;
}

Object box_object(const Box& box) {
  Object object;
  object.name = "box";
  object.mass = 0.15;
  object.material = Material::Wood;
  object.primitives.push_back(box);
  return object;
}

/// The eight corners of a box, scene frame.
std::vector<Eigen::Vector3d> corners(const Box& box) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    out.push_back(box.center + box.orientation * (0.5 * sign.cwiseProduct(box.size)));
  }
  return out;
}

double lowest_z(const Box& box) {
  double z = INFINITY;
  for (const Eigen::Vector3d& c : corners(box)) z = std::min(z, c.z());
  return z;
}

/// The angle between the table normal and the box axis closest to it: 0 for a box on a face.
double tilt_from_a_face(const Box& box) {
  const Eigen::Matrix3d R = box.orientation.toRotationMatrix();
  double best = M_PI;
  for (int a = 0; a < 3; ++a)
    best = std::min(best, std::acos(std::min(1.0, std::abs(R.col(a).z()))));
  return best;
}

TEST(SettleScene, BoxTippedOntoAnEdgeFallsOntoAFaceWithinOneDegree) {
  // Seeded tilts about random horizontal axes, 20-35 deg: the centre of mass is outside the
  // edge the box stands on, so it must fall over onto a face.
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> tilt(20 * kDeg, 35 * kDeg), heading(0, 2 * M_PI);
  for (int sample = 0; sample < 4; ++sample) {
    Box box;
    box.size = Eigen::Vector3d(0.06, 0.08, 0.10);
    const double h = heading(rng);
    const Eigen::Vector3d axis(std::cos(h), std::sin(h), 0);
    box.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(tilt(rng), axis));
    box.center = Eigen::Vector3d(0.1, -0.2, 0);
    box.center.z() -= lowest_z(box);  // standing on its lowest corner/edge
    Scene scene = table_scene();
    scene.objects.push_back(box_object(box));

    const SettleResult r = settle_scene(scene);
    ASSERT_EQ(r.objects.size(), 1u);
    EXPECT_TRUE(r.objects[0].at_rest) << "sample " << sample;
    const Box& rest = std::get<Box>(r.scene.objects[0].primitives[0]);
    EXPECT_LT(tilt_from_a_face(rest), 1 * kDeg) << "sample " << sample;
    EXPECT_NEAR(lowest_z(rest), 0.0, 1e-3) << "sample " << sample;
    EXPECT_GT(r.objects[0].turned, 10 * kDeg) << "it fell: sample " << sample;
  }
}

TEST(SettleScene, SphereOneCentimetreAboveTheTableEndsTouchingItWithinAMillimetre) {
  Scene scene = table_scene();
  Object ball;
  ball.name = "ball";
  ball.mass = 0.4;
  ball.material = Material::Rubber;
  ball.primitives.push_back(Sphere{Eigen::Vector3d(0, 0, 0.11 + 0.01), 0.11});
  scene.objects.push_back(ball);
  const SettleResult r = settle_scene(scene);
  const Sphere& rest = std::get<Sphere>(r.scene.objects[0].primitives[0]);
  EXPECT_NEAR(rest.center.z(), 0.11, 1e-3);
  EXPECT_NEAR(r.objects[0].moved, 0.01, 1e-3);
  EXPECT_LT(Eigen::Vector2d(rest.center.x(), rest.center.y()).norm(), 1e-3) << "fell straight";
}

TEST(SettleScene, EveryExampleObjectAlreadyRestingMovesLessThanAMillimetre) {
  for (const char* file : {"box.json", "can.json", "bottle.json"}) {
    const Scene scene = testing::example_scene(file);
    const SettleResult r = settle_scene(scene);
    ASSERT_EQ(r.objects.size(), scene.objects.size());
    for (std::size_t i = 0; i < r.objects.size(); ++i) {
      EXPECT_LT(r.objects[i].moved, 1e-3) << file << " object " << i;
      EXPECT_LT(r.objects[i].turned, 1 * kDeg) << file << " object " << i;
      EXPECT_TRUE(r.objects[i].at_rest) << file << " object " << i;
    }
  }
}

TEST(SettleScene, SettledMeshBodyIsARestPoseSettlingAgainMovesLessThanAMillimetre) {
  // The trial's cuddly toy is given in a pose it does not rest in (it rolls centimetres).
  const Scene trial =
      load_scene(testing::source_dir() / "examples" / "trials" / "thesis_objects.json");
  const auto toy = std::find_if(trial.objects.begin(), trial.objects.end(),
                                [](const Object& o) { return o.name == "cuddly_toy"; });
  ASSERT_NE(toy, trial.objects.end());
  Scene scene = trial;
  scene.objects = {*toy};
  const SettleResult first = settle_scene(scene);
  EXPECT_GT(first.objects[0].moved, 5e-3) << "the given pose is not a rest pose";
  const Eigen::Vector3d first_vertex = first.scene.objects[0].mesh->mesh.vertices.front();
  EXPECT_TRUE(first_vertex.isApprox(first.objects[0].T_rest_given *
                                    scene.objects[0].mesh->mesh.vertices.front()))
      << "the mesh moved with the body";
  const SettleResult again = settle_scene(first.scene);
  EXPECT_LT(again.objects[0].moved, 1e-3);
  EXPECT_LT(again.objects[0].turned, 1 * kDeg);
}

TEST(SettleScene, SameSceneSettlesToTheSamePoseBitForBit) {
  Scene scene = table_scene();
  Box box;
  box.size = Eigen::Vector3d(0.06, 0.08, 0.10);
  box.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(25 * kDeg, Eigen::Vector3d::UnitX()));
  box.center.z() = -lowest_z(box);
  scene.objects.push_back(box_object(box));
  const SettleResult a = settle_scene(scene), b = settle_scene(scene);
  EXPECT_TRUE(a.objects[0].T_rest_given.matrix() == b.objects[0].T_rest_given.matrix());
  EXPECT_EQ(a.objects[0].settle_time, b.objects[0].settle_time);
}

TEST(SettleScene, SceneWithoutATableIsRefusedWithAMessage) {
  Scene scene = testing::example_scene("box.json");
  scene.table.reset();
  try {
    settle_scene(scene);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "settle_scene: the scene has no table: there is nothing to rest on");
  }
}

TEST(SettleScene, BadRequestFieldIsNamedInTheError) {
  const Scene scene = testing::example_scene("box.json");
  SettleRequest request;
  request.time_step = 0;
  try {
    settle_scene(scene, request);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "SettleRequest.time_step: must be positive, got 0");
  }
  request = {};
  request.max_time = 0.1;
  try {
    settle_scene(scene, request);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "SettleRequest.max_time: must be >= min_time, got 0.1");
  }
}

}  // namespace
}  // namespace primgrasp
