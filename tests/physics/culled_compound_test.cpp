// The culled compound algorithm (physics/src/culled_compound_algorithm.hpp) against Bullet's
// own: its bound never cuts a child Bullet's AABB test would pass, and checks on many-piece
// mesh bodies give Bullet's result bit for bit.
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/planner/plan.hpp>
#include <random>
#include <set>

#include "culled_compound_algorithm.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/trial_grasps.hpp"

namespace primgrasp {
namespace {

using physics_detail::child_bound;
using physics_detail::ChildBound;

using testing::barrett;

btTransform random_pose(std::mt19937& rng, float reach) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  btQuaternion q(u(rng), u(rng), u(rng), u(rng) + 1.5f);
  q.normalize();
  return btTransform(q, btVector3(reach * u(rng), reach * u(rng), reach * u(rng)));
}

/// One of the shapes the lift world puts in compounds, with random sizes and a 0.5 mm margin.
std::unique_ptr<btCollisionShape> random_shape(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<float> size(0.002f, 0.08f);
  std::unique_ptr<btCollisionShape> shape;
  switch (kind) {
    case 0:
      shape = std::make_unique<btBoxShape>(btVector3(size(rng), size(rng), size(rng)));
      break;
    case 1:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(size(rng), size(rng), size(rng)));
      break;
    case 2:
      shape = std::make_unique<btSphereShape>(size(rng));
      break;
    case 3:
      shape = std::make_unique<btCapsuleShapeZ>(size(rng), size(rng));
      break;
    default: {
      auto hull = std::make_unique<btConvexHullShape>();
      std::uniform_real_distribution<float> u(-1.0f, 1.0f);
      const btVector3 scale(size(rng), size(rng), size(rng));
      const btVector3 offset(size(rng), size(rng), size(rng));
      for (int k = 0; k < 24; ++k)
        hull->addPoint(offset + btVector3(u(rng), u(rng), u(rng)) * scale, false);
      hull->recalcLocalAabb();
      shape = std::move(hull);
    }
  }
  shape->setMargin(5e-4f);
  return shape;
}

TEST(CulledCompounds, EveryChildsWorldAabbLiesWithinItsBoundAtAnyPose) {
  std::mt19937 rng(16);
  int samples = 0;
  for (int s = 0; s < 3000; ++s) {
    const std::unique_ptr<btCollisionShape> shape = random_shape(rng, s % 5);
    const btTransform T_compound_child = random_pose(rng, 0.1f);
    const ChildBound bound = child_bound(*shape, T_compound_child);
    const btTransform T_world_compound = random_pose(rng, 1.0f);
    btVector3 lo, hi;
    shape->getAabb(T_world_compound * T_compound_child, lo, hi);
    const btVector3 c = T_world_compound * bound.center;
    // The algorithm adds 0.1 mm to every bound for rounding; the claim holds without it up to
    // a micrometre.
    const btScalar r = bound.radius + 1e-6f;
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_GE(lo[axis], c[axis] - r) << "sample " << s << " axis " << axis;
      EXPECT_LE(hi[axis], c[axis] + r) << "sample " << s << " axis " << axis;
    }
    ++samples;
  }
  EXPECT_EQ(samples, 3000);
}

void expect_same_result(const LiftResult& culled, const LiftResult& bullet,
                        const std::string& label) {
  EXPECT_EQ(culled.stage, bullet.stage) << label;
  EXPECT_EQ(culled.held, bullet.held) << label;
  EXPECT_EQ(culled.slip_m, bullet.slip_m) << label;
  EXPECT_EQ(culled.slip_rad, bullet.slip_rad) << label;
  EXPECT_EQ(culled.simulated_time, bullet.simulated_time) << label;
  EXPECT_TRUE(culled.final_object_pose.matrix() == bullet.final_object_pose.matrix()) << label;
  ASSERT_EQ(culled.final_contacts.size(), bullet.final_contacts.size()) << label;
  for (std::size_t k = 0; k < culled.final_contacts.size(); ++k) {
    EXPECT_EQ(culled.final_contacts[k].link, bullet.final_contacts[k].link) << label;
    EXPECT_TRUE(culled.final_contacts[k].position == bullet.final_contacts[k].position) << label;
    EXPECT_EQ(culled.final_contacts[k].force, bullet.final_contacts[k].force) << label;
  }
}

// The first executed grasp of the trial on the massage ball (187 HACD pieces), the creme tube
// (11) and the box (a primitive: only the hand's compounds), with the culling and with
// Bullet's algorithm.
TEST(CulledCompounds, TrialGraspsGiveBulletsResultBitForBit) {
  std::vector<testing::TrialGrasp> grasps = testing::trial_grasps();
  std::vector<testing::TrialGrasp> chosen;
  std::set<std::string> seen;
  for (testing::TrialGrasp& g : grasps) {
    const std::string object = g.label.substr(0, g.label.find('/'));
    if (object == "massage_ball" || object == "creme_tube" || object == "box")
      if (seen.insert(object).second) chosen.push_back(std::move(g));
  }
  ASSERT_EQ(chosen.size(), 3u);
  LiftRequest bullet;
  bullet.cull_compound_children = false;
  const std::vector<LiftResult> a = testing::replay_trial_grasps(chosen, barrett(), {}, 2);
  const std::vector<LiftResult> b = testing::replay_trial_grasps(chosen, barrett(), bullet, 2);
  for (std::size_t i = 0; i < chosen.size(); ++i) expect_same_result(a[i], b[i], chosen[i].label);
}

TEST(CulledCompounds, GraspItMugGivesBulletsResultBitForBit) {
  const char* data = std::getenv("PRIMGRASP_DATA");
  if (data == nullptr) GTEST_SKIP() << "PRIMGRASP_DATA is not set: GraspIt!'s mug is not checked";
  const std::filesystem::path file = std::filesystem::path(data) / "graspit_mug" / "mug_scene.json";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " does not exist";
  const Scene scene = load_scene(file);
  const PlannedGrasp grasp = plan(scene, barrett()).objects.at(0).grasps.at(0);
  LiftRequest bullet;
  bullet.cull_compound_children = false;
  expect_same_result(check_grasp(scene, barrett(), grasp),
                     check_grasp(scene, barrett(), grasp, bullet), "mug");
}

}  // namespace
}  // namespace primgrasp
