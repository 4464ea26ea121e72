// Objects that touch or stand closer than the clustering distance, stacked objects, objects
// on their side, and objects seen in parts behind a nearer one, on clouds the virtual camera
// renders (Kinect-like noise).
#include <gtest/gtest.h>

#include <cmath>
#include <primgrasp/perception/perception.hpp>

#include "synthetic_scene.hpp"

namespace primgrasp::perception {
namespace {

using primgrasp::testing::object_with;
using primgrasp::testing::render_view;
using primgrasp::testing::SyntheticView;

Cylinder upright_can(double x, double y, double radius = 0.033, double height = 0.12,
                     double base = 0.0) {
  return Cylinder{Eigen::Vector3d(x, y, base + 0.5 * height), Eigen::Vector3d::UnitZ(), radius,
                  height};
}

PerceptionRequest two_threads() {
  PerceptionRequest request;
  request.threads = 2;
  return request;
}

// Which detected object holds most points within `radius` of `centre` (camera frame).
std::string count_text(const PerceptionResult& result) {
  std::string text = std::to_string(result.objects.size()) + " objects:";
  for (const auto& o : result.objects) text += " " + std::to_string(o.indices.size());
  return text;
}

TEST(TouchingObjects, TwoCansThreeMillimetresApartAreTwoObjects) {
  const double r = 0.033;
  const auto view = render_view({object_with("a", {upright_can(-r - 0.0015, 0, r)}),
                                 object_with("b", {upright_can(r + 0.0015, 0, r)})});
  const auto result = extract(view.cloud, two_threads());
  ASSERT_EQ(result.objects.size(), 2u) << count_text(result);
  for (const auto& object : result.objects) {
    ASSERT_FALSE(object.primitives.empty());
    const auto* cylinder = std::get_if<Cylinder>(&object.primitives[0].primitive);
    ASSERT_NE(cylinder, nullptr) << "each can is a cylinder";
    EXPECT_NEAR(cylinder->radius, r, 0.005);
  }
}

TEST(TouchingObjects, TwoTouchingCansAreTwoObjects) {
  const double r = 0.033;
  const auto view = render_view(
      {object_with("a", {upright_can(-r, 0, r)}), object_with("b", {upright_can(r, 0, r)})});
  const auto result = extract(view.cloud, two_threads());
  ASSERT_EQ(result.objects.size(), 2u) << count_text(result);
  // Each object's points lie on one side of the contact line x = 0 (scene frame).
  for (const auto& object : result.objects) {
    int left = 0, right = 0;
    for (int i : object.indices) {
      const Eigen::Vector3d p_scene =
          view.T_camera_scene.inverse() * view.cloud[i].getVector3fMap().cast<double>();
      (p_scene.x() < 0.0 ? left : right)++;
    }
    EXPECT_LT(std::min(left, right), 0.05 * (left + right)) << left << " left, " << right;
  }
}

TEST(TouchingObjects, CanStandingOnABoxIsTwoObjects) {
  const Box box{Eigen::Vector3d(0, 0, 0.04), Eigen::Vector3d(0.16, 0.12, 0.08),
                Eigen::Quaterniond::Identity()};
  const auto view = render_view(
      {object_with("box", {box}), object_with("can", {upright_can(0, 0, 0.033, 0.12, 0.08)})},
      Eigen::Vector3d(0, 0, 0.1), 0.9);
  const auto result = extract(view.cloud, two_threads());
  ASSERT_EQ(result.objects.size(), 2u) << count_text(result);
  bool box_found = false, can_found = false;
  for (const auto& object : result.objects) {
    ASSERT_FALSE(object.primitives.empty());
    box_found |= std::holds_alternative<Box>(object.primitives[0].primitive);
    can_found |= std::holds_alternative<Cylinder>(object.primitives[0].primitive);
  }
  EXPECT_TRUE(box_found);
  EXPECT_TRUE(can_found);
}

TEST(TouchingObjects, BottleOfCylinderAndSphereStaysOneObject) {
  const auto view = render_view({object_with(
      "bottle", {Cylinder{Eigen::Vector3d(0, 0, 0.075), Eigen::Vector3d::UnitZ(), 0.035, 0.15},
                 Sphere{Eigen::Vector3d(0, 0, 0.17), 0.03}})});
  const auto result = extract(view.cloud, two_threads());
  EXPECT_EQ(result.objects.size(), 1u) << count_text(result);
}

TEST(TouchingObjects, LyingCanIsAHorizontalCylinderOfItsRadius) {
  const double r = 0.035;
  const auto view = render_view({object_with(
      "can", {Cylinder{Eigen::Vector3d(0, 0, r), Eigen::Vector3d::UnitX(), r, 0.12}})});
  const auto result = extract(view.cloud, two_threads());
  ASSERT_EQ(result.objects.size(), 1u) << count_text(result);
  ASSERT_FALSE(result.objects[0].primitives.empty());
  const auto* cylinder = std::get_if<Cylinder>(&result.objects[0].primitives[0].primitive);
  ASSERT_NE(cylinder, nullptr);
  EXPECT_NEAR(cylinder->radius, r, 0.004);
  // Horizontal: perpendicular to the table normal within 10 degrees.
  EXPECT_LT(std::abs(cylinder->axis.normalized().dot(result.table->normal)),
            std::sin(10.0 * M_PI / 180.0));
}

TEST(TouchingObjects, OneCanStaysOneObjectOverSeeds) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto view = render_view({object_with("can", {upright_can(0, 0, 0.04)})},
                                  Eigen::Vector3d(0, 0, 0.06), 0.8, 35.0 * M_PI / 180.0, seed);
    const auto result = extract(view.cloud, two_threads());
    EXPECT_EQ(result.objects.size(), 1u) << "render seed " << seed << ": " << count_text(result);
  }
}

// Points of `object` left and right of the scene's x = 0 plane.
std::pair<int, int> left_right(const SyntheticView& view, const DetectedObject& object) {
  int left = 0, right = 0;
  for (int i : object.indices) {
    const Eigen::Vector3d p =
        view.T_camera_scene.inverse() *
        view.cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
    (p.x() < 0.0 ? left : right)++;
  }
  return {left, right};
}

Box box_at(double x, double y, const Eigen::Vector3d& size) {
  return Box{Eigen::Vector3d(x, y, 0.5 * size.z()), size, Eigen::Quaterniond::Identity()};
}

// The camera looks along +y; the tall can in front hides the middle of the wide box behind it.
TEST(OccludedParts, BoxSeenLeftAndRightOfACanInFrontIsOneObject) {
  const Cylinder can{Eigen::Vector3d(0, -0.05, 0.11), Eigen::Vector3d::UnitZ(), 0.04, 0.22};
  const auto view = render_view(
      {object_with("box", {box_at(0, 0.08, {0.30, 0.06, 0.10})}), object_with("can", {can})});
  const auto result = extract(view.cloud, two_threads());
  ASSERT_EQ(result.objects.size(), 2u) << count_text(result);
  int boxes = 0;
  for (const auto& object : result.objects) {
    ASSERT_FALSE(object.primitives.empty());
    const auto* box = std::get_if<Box>(&object.primitives[0].primitive);
    if (!box) continue;
    ++boxes;
    const auto [left, right] = left_right(view, object);
    EXPECT_GT(std::min(left, right), 0.3 * (left + right))
        << "the box holds both of its parts: " << left << " left, " << right << " right";
    EXPECT_NEAR(box->size.maxCoeff(), 0.30, 0.02) << "the box spans the hidden middle";
  }
  EXPECT_EQ(boxes, 1);
}

// Nothing hides the gap between two boxes of one height with their fronts in one plane: they
// are two objects, however alike their boxes are.
TEST(OccludedParts, AlignedBoxesWithTheGapInSightStayTwoObjects) {
  const Eigen::Vector3d size(0.10, 0.06, 0.10);
  const auto view = render_view(
      {object_with("a", {box_at(-0.08, 0.05, size)}), object_with("b", {box_at(0.08, 0.05, size)}),
       object_with("can", {Cylinder{Eigen::Vector3d(0, -0.12, 0.06), Eigen::Vector3d::UnitZ(), 0.03,
                                    0.12}})});
  const auto result = extract(view.cloud, two_threads());
  ASSERT_EQ(result.objects.size(), 3u) << count_text(result);
}

}  // namespace
}  // namespace primgrasp::perception
