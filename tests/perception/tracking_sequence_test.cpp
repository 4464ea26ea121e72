// The particle filter on rendered sequences (issue 8's acceptance): the virtual camera moves on
// an arc around a bottle (cylinder + sphere) and a ball on a table, 6 views at 320 x 240 with
// the sensor's noise; in the first view the ball is half hidden behind the bottle.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <primgrasp/camera/cloud_io.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/perception/primitive_tracker.hpp>
#include <random>

#include "support/tracking_scenes.hpp"

namespace primgrasp {
namespace {

using namespace perception;
namespace fs = std::filesystem;

// Rendering is the slow part: each seed's sequence once for all tests.
const std::vector<View>& sequence(unsigned long long seed) {
  static std::map<unsigned long long, std::vector<View>> cache;
  auto found = cache.find(seed);
  if (found == cache.end()) {
    testing::SequenceOptions options;
    options.seed = seed;
    found =
        cache.emplace(seed, testing::render_sequence(testing::bottle_and_ball(), options)).first;
  }
  return found->second;
}

// The primitive of type T nearest to `center` among `primitives` (nullptr when none).
template <typename T>
const T* nearest(const std::vector<Primitive>& primitives, const Eigen::Vector3d& center) {
  const T* best = nullptr;
  double distance = 0.0;
  for (const auto& primitive : primitives) {
    if (const T* typed = std::get_if<T>(&primitive)) {
      const double d = (typed->center - center).norm();
      if (!best || d < distance) best = typed, distance = d;
    }
  }
  return best;
}

struct Errors {
  double cylinder_radius, cylinder_center, ball_radius, ball_center;
};

Errors errors_of(const std::vector<Primitive>& primitives) {
  const Cylinder* body = nearest<Cylinder>(primitives, testing::kBottleBody.center);
  const Sphere* ball = nearest<Sphere>(primitives, testing::kBall.center);
  EXPECT_NE(body, nullptr);
  EXPECT_NE(ball, nullptr);
  if (!body || !ball) return {1, 1, 1, 1};
  return {std::abs(body->radius - testing::kBottleBody.radius),
          (body->center - testing::kBottleBody.center).norm(),
          std::abs(ball->radius - testing::kBall.radius),
          (ball->center - testing::kBall.center).norm()};
}

std::vector<Primitive> estimated_primitives(const std::vector<TrackedObject>& objects) {
  std::vector<Primitive> primitives;
  for (const auto& object : objects) primitives.push_back(object.primitives.front().primitive);
  return primitives;
}

TrackerRequest one_thread(unsigned long long seed) {
  TrackerRequest request;
  request.seed = seed;
  request.threads = 1;
  return request;
}

TEST(TrackingSequence, FilterIsMoreAccurateThanSingleViewRansacOnTheFirstViewOverFiveSeeds) {
  Errors filter{0, 0, 0, 0}, ransac{0, 0, 0, 0};
  for (unsigned long long seed = 1; seed <= 5; ++seed) {
    const auto& views = sequence(seed);
    PerceptionRequest perception;
    perception.threads = 1;
    const PerceptionResult first = extract(views[0].cloud, perception);
    std::vector<Primitive> single_view;
    for (const auto& object : first.objects) {
      for (const auto& detected : object.primitives) {
        single_view.push_back(transformed(detected.primitive, views[0].T_world_camera));
      }
    }
    const Errors r = errors_of(single_view);
    const TrackingResult tracked = track_views(views, one_thread(seed));
    ASSERT_EQ(tracked.objects.size(), 2u) << "seed " << seed;
    const Errors f = errors_of(estimated_primitives(tracked.objects));
    for (auto [sum, one] : {std::pair{&filter, f}, std::pair{&ransac, r}}) {
      sum->cylinder_radius += one.cylinder_radius / 5;
      sum->cylinder_center += one.cylinder_center / 5;
      sum->ball_radius += one.ball_radius / 5;
      sum->ball_center += one.ball_center / 5;
    }
    // Every seed on its own: the filter's estimates are accurate (docs/design.md 8: radius within
    // 2 mm, centre within 3 mm).
    EXPECT_LT(f.cylinder_radius, 2e-3) << "seed " << seed;
    EXPECT_LT(f.ball_radius, 2e-3) << "seed " << seed;
    EXPECT_LT(f.cylinder_center, 3e-3) << "seed " << seed;
    EXPECT_LT(f.ball_center, 3e-3) << "seed " << seed;
  }
  std::cout << "mean errors over 5 seeds (mm), filter vs first-view RANSAC: cylinder radius "
            << filter.cylinder_radius * 1e3 << " vs " << ransac.cylinder_radius * 1e3
            << ", cylinder centre " << filter.cylinder_center * 1e3 << " vs "
            << ransac.cylinder_center * 1e3 << ", ball radius " << filter.ball_radius * 1e3
            << " vs " << ransac.ball_radius * 1e3 << ", ball centre " << filter.ball_center * 1e3
            << " vs " << ransac.ball_center * 1e3 << "\n";
  // Radius and centre errors both lower: per object for the centres and the partly hidden
  // ball; the cylinder's radius, seen whole-front in every view, is already at the noise's
  // floor in one view, so the radius is compared over both objects together.
  EXPECT_LT(filter.ball_radius, ransac.ball_radius);
  EXPECT_LT(filter.ball_center, ransac.ball_center);
  EXPECT_LT(filter.cylinder_center, ransac.cylinder_center);
  EXPECT_LT(filter.cylinder_radius + filter.ball_radius,
            ransac.cylinder_radius + ransac.ball_radius);
}

TEST(TrackingSequence, InjectedFalsePlanePatchOnTheCylinderLosesItsWeightWithinThreeViews) {
  const auto& views = sequence(1);
  PrimitiveTracker tracker(one_thread(1));
  tracker.update(views[0].cloud, views[0].T_world_camera);
  const auto after_first = tracker.estimates();
  const TrackedObject* bottle = nullptr;
  for (const auto& object : after_first) {
    if (std::holds_alternative<Cylinder>(object.primitives.front().primitive)) bottle = &object;
  }
  ASSERT_NE(bottle, nullptr);
  // The patch a plane RANSAC could fit on the cylinder's front in view 1: tangent to it where
  // it faces the camera, along the whole height, 3 cm across (within 3 mm of the surface).
  const Eigen::Vector3d camera = views[0].T_world_camera.translation();
  Eigen::Vector3d facing = camera - testing::kBottleBody.center;
  facing.z() = 0.0;
  facing.normalize();
  PlanePatch patch;
  patch.center = testing::kBottleBody.center + testing::kBottleBody.radius * facing;
  patch.normal = facing;
  patch.x_axis = Eigen::Vector3d::UnitZ();
  patch.width = 0.14;
  patch.height = 0.03;
  const int object_id = tracker.add_hypothesis(patch, bottle->id);
  EXPECT_EQ(object_id, bottle->id);
  double false_weight = 1.0;
  bool removed = false;
  for (std::size_t i = 1; i <= 3 && !removed; ++i) {
    tracker.update(views[i].cloud, views[i].T_world_camera);
    removed = true;
    for (const auto& object : tracker.estimates()) {
      if (object.id != object_id) continue;
      for (const auto& primitive : object.primitives) {
        if (!primitive.from_ransac) {
          removed = false;
          false_weight = primitive.weight;
          // It explains points of the view (it does lie on the surface) ...
          EXPECT_GT(primitive.support, 50) << "view " << i;
        } else {
          EXPECT_TRUE(std::holds_alternative<Cylinder>(primitive.primitive));
        }
      }
    }
    // ... but none the cylinder does not: no weight from the first view it is weighed in.
    if (!removed) {
      EXPECT_LT(false_weight, 0.05) << "view " << i;
    }
  }
  EXPECT_TRUE(removed) << "weight still " << false_weight;
  for (const auto& object : tracker.estimates()) {
    if (object.id == object_id) {
      EXPECT_NEAR(object.primitives.front().weight, 1.0, 1e-12);
    }
  }
}

bool same_estimates(const std::vector<TrackedObject>& a, const std::vector<TrackedObject>& b,
                    double tolerance) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].primitives.size() != b[i].primitives.size()) return false;
    for (std::size_t k = 0; k < a[i].primitives.size(); ++k) {
      const Primitive& p = a[i].primitives[k].primitive;
      const Primitive& q = b[i].primitives[k].primitive;
      if (p.index() != q.index()) return false;
      if (std::abs(a[i].primitives[k].weight - b[i].primitives[k].weight) > tolerance) return false;
      // Signed distances on a grid of probes agree when the parameters do.
      for (double x = -0.1; x <= 0.2; x += 0.05) {
        for (double z = 0.0; z <= 0.2; z += 0.05) {
          const Eigen::Vector3d probe(x, 0.5 * x, z);
          if (std::abs(signed_distance(p, probe) - signed_distance(q, probe)) > tolerance) {
            return false;
          }
        }
      }
    }
  }
  return true;
}

TEST(TrackingSequence, DeterministicWithASeedAtAnyThreadCount) {
  std::vector<View> views(sequence(2).begin(), sequence(2).begin() + 4);
  const auto once = track_views(views, one_thread(9)).objects;
  const auto again = track_views(views, one_thread(9)).objects;
  EXPECT_TRUE(same_estimates(once, again, 0.0));
  TrackerRequest two = one_thread(9);
  two.threads = 2;
  EXPECT_TRUE(same_estimates(once, track_views(views, two).objects, 0.0));
  EXPECT_FALSE(same_estimates(once, track_views(views, one_thread(10)).objects, 1e-12));
}

TEST(TrackingSequence, EstimatesMoveWithTheWorldFrame) {
  // Re-expressing every camera pose in another world frame G moves the estimates by G: the
  // filter works in the camera frames, so only the world frame's choice changes.
  std::vector<View> views(sequence(3).begin(), sequence(3).begin() + 3);
  const auto in_table = track_views(views, one_thread(4)).objects;
  Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
  G.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  G.translation() = Eigen::Vector3d(0.4, -1.2, 0.3);
  for (auto& view : views) view.T_world_camera = G * view.T_world_camera;
  auto moved = track_views(views, one_thread(4)).objects;
  for (auto& object : moved) {
    for (auto& primitive : object.primitives) {
      primitive.primitive = transformed(primitive.primitive, G.inverse());
    }
  }
  EXPECT_TRUE(same_estimates(in_table, moved, 1e-6));
}

TEST(TrackingSequence, ManifestOnDiskGivesTheSameTrackAndAWorldFrameScene) {
  const auto& views = sequence(1);
  const fs::path folder =
      fs::temp_directory_path() / ("primgrasp_tracking_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string name = "view_" + std::to_string(i) + ".pcd";
    save_cloud(views[i].cloud, folder / name);
    const Eigen::Quaterniond q(views[i].T_world_camera.linear());
    const Eigen::Vector3d t = views[i].T_world_camera.translation();
    list.push_back(
        {{"file", name},
         {"pose",
          {{"position", {t.x(), t.y(), t.z()}}, {"orientation", {q.x(), q.y(), q.z(), q.w()}}}}});
  }
  std::ofstream(folder / "views.json")
      << nlohmann::json{{"frame", "camera"}, {"world_frame", "table"}, {"views", list}}.dump();
  const TrackingResult from_file = track_views(folder / "views.json", one_thread(1));
  const TrackingResult in_memory = track_views(views, one_thread(1));
  fs::remove_all(folder);
  EXPECT_EQ(from_file.frame, "table");
  ASSERT_EQ(from_file.times.size(), views.size());
  // The PCD stores floats as the render does; the poses round-trip through decimal JSON.
  EXPECT_TRUE(same_estimates(from_file.objects, in_memory.objects, 1e-6));
  const Scene scene = to_scene(from_file);
  EXPECT_EQ(scene.frame, "table");
  ASSERT_TRUE(scene.table.has_value());
  EXPECT_GT(scene.table->normal.z(), 0.999);  // the table z = 0, in the world frame
  EXPECT_NEAR(scene.table->offset, 0.0, 3e-3);
  ASSERT_EQ(scene.objects.size(), 2u);
  for (const auto& object : scene.objects) EXPECT_FALSE(object.primitives.empty());
}

}  // namespace
}  // namespace primgrasp
