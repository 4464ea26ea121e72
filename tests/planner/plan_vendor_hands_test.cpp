// plan() with the hands as their makers publish them (PRIMGRASP_DATA/hands): the Panda hand
// (a mesh palm) and the Allegro hand grasp example objects in force closure, and no link of a
// reported grasp enters the object or the table, measured here on the link geometry itself
// (vertices and 1 mm surface samples), not by the contact simulator's distances.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>

#include "support/example_scenes.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/gripper.hpp"
#include "support/planned_grasp_joints.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

/// The lowest point of any link above the table (m; negative: below its surface).
double lowest_above_table(const Table& table, const HandModel& hand,
                          const Eigen::Isometry3d& T_scene_palm, const Eigen::VectorXd& joints) {
  const std::vector<Eigen::Isometry3d> T_palm_link = hand.link_poses(joints);
  double lowest = std::numeric_limits<double>::infinity();
  for (size_t l = 0; l < hand.links().size(); ++l) {
    const Eigen::Isometry3d T = T_scene_palm * T_palm_link[l];
    auto consider = [&](const Eigen::Vector3d& p) {
      lowest = std::min(lowest, table.normal.dot(T * p) + table.offset);
    };
    for (const Eigen::Vector3d& v : hand.links()[l].mesh.vertices) consider(v);
    for (const LinkShape& s : hand.links()[l].shapes)
      for (const Eigen::Vector3d& p : testing::shape_surface_points(s, 1e-3)) consider(p);
  }
  return lowest;
}

/// Plans `file` and checks every planner grasp it returns; returns them.
std::vector<PlannedGrasp> expect_force_closure_without_penetration(
    const HandModel& hand, const std::string& file, const PlanRequest& request = {}) {
  const Scene scene = testing::example_scene(file);
  const PlanResult result = plan(scene, hand, request);
  const ObjectPlan& planned = result.objects.front();
  EXPECT_GT(planned.force_closure, 0u) << hand.name() << " " << file;
  for (const PlannedGrasp& grasp : planned.grasps) {
    if (grasp.method != GraspMethod::Planner) continue;
    EXPECT_TRUE(grasp.quality.force_closure) << hand.name() << " " << file << " " << grasp.label;
    const Eigen::VectorXd joints = testing::joints_of(grasp, hand);
    EXPECT_LT(testing::deepest_penetration(scene.objects.front(), hand, grasp.pose, joints), 5e-4)
        << hand.name() << " " << file << " " << grasp.label;
    if (scene.table) {
      EXPECT_GT(lowest_above_table(*scene.table, hand, grasp.pose, joints), -5e-4)
          << hand.name() << " " << file << " " << grasp.label;
    }
  }
  return planned.grasps;
}

/// The plan of a two-jaw hand: mu 0.5 pads (the acceptance), every grasp returned.
PlanRequest pads_at_mu_half() {
  PlanRequest request;
  request.mu = 0.5;
  request.top_k = 1000;
  return request;
}

/// Whether a grasp approaches the can from its side (within 10 deg of horizontal) with its pads
/// on the side: a horizontal closing line.
bool side_grasp(const PlannedGrasp& grasp) {
  const Eigen::Vector3d closing = grasp.pose.linear().col(1);
  return std::abs(grasp.approach.z()) < std::sin(10.0 * M_PI / 180.0) &&
         std::abs(closing.z()) < 1e-6;
}

void expect_side_grasps_on_the_can(const HandModel& hand) {
  const std::vector<PlannedGrasp> grasps =
      expect_force_closure_without_penetration(hand, "can.json", pads_at_mu_half());
  const auto sides = std::count_if(grasps.begin(), grasps.end(), [](const PlannedGrasp& g) {
    return side_grasp(g) && g.quality.force_closure;
  });
  EXPECT_GE(sides, 8) << hand.name();  // all round the can
}

HandLoadOptions data_packages(const std::filesystem::path& data) {
  HandLoadOptions options;
  options.package_path = {data / "hands"};
  return options;
}

TEST(PlanVendorHands, PandaGraspsCanBoxAndBallInForceClosureWithoutPenetration) {
  PRIMGRASP_REQUIRE_DATA(data);
  const HandModel panda = HandModel::find("panda", data_packages(data));
  for (const std::string file : {"can.json", "box.json", "massage_ball.json"})
    expect_force_closure_without_penetration(panda, file);
}

TEST(PlanVendorHands, GripperSideGraspsOnTheCanAreForceClosureWithMuHalfPads) {
  expect_side_grasps_on_the_can(testing::gripper());
}

TEST(PlanVendorHands, PandaSideGraspsOnTheCanAreForceClosureWithMuHalfPads) {
  PRIMGRASP_REQUIRE_DATA(data);
  expect_side_grasps_on_the_can(HandModel::find("panda", data_packages(data)));
}

TEST(PlanVendorHands, GripperGraspsSpongeSpectacleCaseAndBoxInForceClosureWithoutPenetration) {
  for (const std::string file : {"sponge.json", "spectacle_case.json", "box.json"})
    EXPECT_FALSE(
        expect_force_closure_without_penetration(testing::gripper(), file, pads_at_mu_half())
            .empty())
        << file;
}

TEST(PlanVendorHands, PandaGraspsSpongeAndSpectacleCaseInForceClosureWithoutPenetration) {
  PRIMGRASP_REQUIRE_DATA(data);
  const HandModel panda = HandModel::find("panda", data_packages(data));
  for (const std::string file : {"sponge.json", "spectacle_case.json"})
    EXPECT_FALSE(expect_force_closure_without_penetration(panda, file, pads_at_mu_half()).empty())
        << file;
}

TEST(PlanVendorHands, AllegroGraspsCanAndBoxInForceClosureWithoutPenetration) {
  PRIMGRASP_REQUIRE_DATA(data);
  const HandModel allegro = HandModel::find("allegro", data_packages(data));
  for (const std::string file : {"can.json", "box.json"})
    expect_force_closure_without_penetration(allegro, file);
}

}  // namespace
}  // namespace primgrasp
