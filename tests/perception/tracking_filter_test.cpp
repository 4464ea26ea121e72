// The pieces of the particle filter: the motion model, the sensor model, the tempered
// normalisation and low-variance resampling.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/particle_filter.hpp>
#include <primgrasp/perception/primitive_tracker.hpp>
#include <primgrasp/perception/sensor_model.hpp>
#include <random>

#include "organized_normals.hpp"

namespace primgrasp {
namespace {

using namespace perception;
using ::testing::HasSubstr;

Eigen::Isometry3d random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

std::vector<Primitive> one_of_each() {
  PlanePatch patch;
  patch.center = {0.1, 0.0, 0.8};
  patch.normal = {0, 0, -1};
  patch.x_axis = {1, 0, 0};
  patch.width = 0.1;
  patch.height = 0.05;
  return {Sphere{{0.0, 0.1, 0.9}, 0.04},
          Cylinder{{0.1, 0.0, 1.0}, Eigen::Vector3d(0, 1, 0), 0.03, 0.12},
          Cone{{0.0, -0.1, 0.9}, Eigen::Vector3d(0, 1, 0), 0.3, 0.02, 0.08},
          Box{{0.2, 0.1, 0.9}, {0.05, 0.06, 0.07}, Eigen::Quaterniond::Identity()}, patch};
}

double parameter_distance(const Primitive& a, const Primitive& b) {
  // Points of a and b that must agree: surface probes from a fixed grid.
  double worst = 0.0;
  for (double x = -0.3; x <= 0.3; x += 0.1) {
    for (double y = -0.3; y <= 0.3; y += 0.1) {
      for (double z = 0.5; z <= 1.3; z += 0.1) {
        const Eigen::Vector3d p(x, y, z);
        worst = std::max(worst, std::abs(signed_distance(a, p) - signed_distance(b, p)));
      }
    }
  }
  return worst;
}

TEST(TrackingMotionModel, NoiseFreePredictionKeepsEveryParticleFixedInTheWorld) {
  std::mt19937_64 rng(7);
  for (int sample = 0; sample < 50; ++sample) {
    const Eigen::Isometry3d T_world_previous = random_pose(rng);
    const Eigen::Isometry3d T_world_current = random_pose(rng);
    const Eigen::Isometry3d M = sensor_motion(T_world_previous, T_world_current);
    for (const Primitive& in_previous : one_of_each()) {
      const Primitive in_current = predicted(in_previous, M);  // p' = M^-1 p, d' = R^-1 d
      const Primitive world_before = transformed(in_previous, T_world_previous);
      const Primitive world_after = transformed(in_current, T_world_current);
      EXPECT_LT(parameter_distance(world_before, world_after), 1e-9)
          << type_name(in_previous) << " sample " << sample;
    }
  }
}

TEST(TrackingMotionModel, MotionIsThePreviousCameraToTheCurrentOne) {
  std::mt19937_64 rng(8);
  const Eigen::Isometry3d A = random_pose(rng), B = random_pose(rng);
  EXPECT_TRUE((A * sensor_motion(A, B)).isApprox(B, 1e-12));
}

TEST(TrackingNoise, PerturbationIsSmallSeededAndKeepsPrimitivesValid) {
  ParticleNoise noise;
  for (const Primitive& primitive : one_of_each()) {
    std::mt19937_64 a(3), b(3);
    const Primitive first = perturbed(primitive, noise, a);
    const Primitive again = perturbed(primitive, noise, b);
    EXPECT_EQ(parameter_distance(first, again), 0.0) << type_name(primitive);
    EXPECT_GT(parameter_distance(first, primitive), 0.0) << type_name(primitive);
    // A few sigma of position and angle over ~1 m of lever arm at most.
    EXPECT_LT(parameter_distance(first, primitive), 0.06) << type_name(primitive);
    Primitive copy = first;
    EXPECT_NO_THROW(validate(copy, "perturbed", false)) << type_name(primitive);
  }
}

// Points on the lateral surface of a cylinder (z axis through c, radius r, height h) with
// their exact normals, on a regular grid.
OrientedPoints cylinder_surface(const Cylinder& c, int rings, int around) {
  OrientedPoints points;
  const Eigen::Vector3d u = c.axis.unitOrthogonal(), v = c.axis.cross(u);
  for (int i = 0; i < rings; ++i) {
    const double t = -0.5 * c.height + c.height * (i + 0.5) / rings;
    for (int j = 0; j < around; ++j) {
      const double a = 2 * M_PI * j / around;
      const Eigen::Vector3d radial = std::cos(a) * u + std::sin(a) * v;
      points.points.push_back(c.center + t * c.axis + c.radius * radial);
      points.normals.push_back(radial);
    }
  }
  return points;
}

std::vector<int> all_of(const OrientedPoints& points) {
  std::vector<int> indices(points.points.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<int>(i);
  return indices;
}

TEST(TrackingSensorModel, CountsTheCylindersOwnSurfaceAndNothingBeyondEpsilonOrAlpha) {
  const Cylinder truth{{0.0, 0.0, 1.0}, Eigen::Vector3d::UnitY(), 0.035, 0.15};
  const OrientedPoints view = cylinder_surface(truth, 20, 36);
  const SupportThresholds thresholds;  // 5 mm, 25 deg
  EXPECT_EQ(count_support(truth, view, all_of(view), thresholds), 720);
  Cylinder wider = truth;
  wider.radius += 0.006;  // beyond inlier_distance
  EXPECT_EQ(count_support(wider, view, all_of(view), thresholds), 0);
  wider.radius = truth.radius + 0.004;  // within inlier_distance
  EXPECT_EQ(count_support(wider, view, all_of(view), thresholds), 720);
  Cylinder shorter = truth;
  shorter.height = 0.075;  // half the rings lie beyond its caps
  EXPECT_EQ(count_support(shorter, view, all_of(view), thresholds), 360);
  // Normals turned 30 deg (> alpha) about the axis no longer support.
  OrientedPoints turned = view;
  const Eigen::AngleAxisd turn(30 * M_PI / 180, truth.axis);
  for (auto& n : turned.normals) n = turn * n;
  EXPECT_EQ(count_support(truth, turned, all_of(turned), thresholds), 0);
  // A point without a normal never supports.
  OrientedPoints no_normal = view;
  no_normal.normals[0] = Eigen::Vector3d::Constant(std::nan(""));
  EXPECT_EQ(count_support(truth, no_normal, all_of(no_normal), thresholds), 719);
}

TEST(TrackingSensorModel, SupportIsInvariantUnderRigidMotion) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (const Primitive& primitive : one_of_each()) {
    // Points near the primitive's surface, normals from the surface with noise.
    OrientedPoints view;
    std::uniform_real_distribution<double> u(-0.15, 0.15);
    const Eigen::Vector3d c = centroid(primitive);
    const SupportThresholds thresholds;
    const double cos_alpha = std::cos(thresholds.alpha);
    while (view.points.size() < 3000) {
      const Eigen::Vector3d q = c + Eigen::Vector3d(u(rng), u(rng), u(rng));
      const Eigen::Vector3d s = closest_surface_point(primitive, q);
      const Eigen::Vector3d n = outward_normal(primitive, s);
      const Eigen::Vector3d p = s + noise(rng) * n;
      const Eigen::Vector3d n_noisy =
          (n + 0.3 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) / 0.003).normalized();
      // Keep points clear of every threshold (many land exactly on an edge or a cap rim, where
      // rounding decides), so the count must not change at all under motion.
      const bool supported =
          supports_particle(primitive, p, n_noisy, thresholds.inlier_distance, cos_alpha);
      bool clear = true;
      for (int axis = 0; axis < 3 && clear; ++axis) {
        for (double step : {-1e-5, 1e-5}) {
          const Eigen::Vector3d nudged = p + step * Eigen::Vector3d::Unit(axis);
          if (supports_particle(primitive, nudged, n_noisy, thresholds.inlier_distance,
                                cos_alpha) != supported) {
            clear = false;
          }
        }
      }
      if (!clear) continue;
      view.points.push_back(p);
      view.normals.push_back(n_noisy);
    }
    const int count = count_support(primitive, view, all_of(view), {});
    EXPECT_GT(count, 100) << type_name(primitive);
    EXPECT_LT(count, 2900) << type_name(primitive);  // caps, edges and turned normals do not
    for (int sample = 0; sample < 5; ++sample) {
      const Eigen::Isometry3d T = random_pose(rng);
      OrientedPoints moved = view;
      for (auto& p : moved.points) p = T * p;
      for (auto& n : moved.normals) n = T.linear() * n;
      // The nudge above keeps points off the distance thresholds, not off the normal-angle
      // one: the transform's roundoff may move one normal across it (seen with clang -O1).
      EXPECT_NEAR(count_support(transformed(primitive, T), moved, all_of(moved), {}), count, 1)
          << type_name(primitive);
    }
    EXPECT_EQ(supporting_indices(primitive, view, all_of(view), {}).size(),
              static_cast<std::size_t>(count));
  }
}

TEST(TrackingNormalisation, BestWeighsOneAndAParticleSqrtBestShortWeighsAboutOneOverE) {
  const std::vector<double> support = {400, 380, 0, 200};
  const auto w = group_weights(support, 1.0);
  EXPECT_DOUBLE_EQ(w[0], 1.0);
  EXPECT_NEAR(w[1], std::exp(-1.0), 0.02);  // 20 = sqrt(400) points short
  EXPECT_EQ(w[2], 0.0);
  EXPECT_LT(w[3], 1e-5);
  const auto flat = group_weights(support, 0.0);  // no selection pressure
  EXPECT_DOUBLE_EQ(flat[1], 1.0);
  EXPECT_EQ(flat[2], 0.0);
  EXPECT_THAT(group_weights({0.0, 0.0}, 1.0), ::testing::ElementsAre(0.0, 0.0));
}

TEST(TrackingResampling, SystematicResamplingDrawsEachParticleInProportionToItsWeight) {
  std::mt19937_64 rng(5);
  for (int sample = 0; sample < 20; ++sample) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> weights(37);
    double total = 0.0;
    for (auto& w : weights) total += (w = u(rng) < 0.3 ? 0.0 : u(rng));
    const std::size_t count = 500;
    const auto chosen = systematic_resample(weights, count, rng);
    ASSERT_EQ(chosen.size(), count);
    std::vector<int> drawn(weights.size(), 0);
    for (std::size_t i : chosen) ++drawn[i];
    for (std::size_t i = 0; i < weights.size(); ++i) {
      const double expected = count * weights[i] / total;
      // Low-variance resampling: within one of the expected number, never a zero weight.
      EXPECT_NEAR(drawn[i], expected, 1.0 + 1e-9) << "particle " << i;
      if (weights[i] == 0.0) {
        EXPECT_EQ(drawn[i], 0);
      }
    }
  }
}

TEST(TrackerRequestRules, BrokenFieldsAreNamed) {
  TrackerRequest request;
  request.particles_per_group = 0;
  try {
    PrimitiveTracker tracker(request);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("particles_per_group: must be >= 1, got 0"));
  }
  request = TrackerRequest{};
  request.motion_noise.angle = -1;
  EXPECT_THROW(validate(request), InputError);
  request = TrackerRequest{};
  request.exclusive_min = 0.7;  // above exclusive_full
  EXPECT_THROW(validate(request), InputError);
}

TEST(TrackerHypotheses, UnknownObjectIdAndInvalidPrimitiveAreNamed) {
  PrimitiveTracker tracker;
  try {
    tracker.add_hypothesis(Sphere{{0, 0, 0}, 0.05}, 3);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("object_id: no tracked object has id 3"));
  }
  EXPECT_THROW(tracker.add_hypothesis(Sphere{{0, 0, 0}, -0.05}), InputError);
  const int id = tracker.add_hypothesis(Sphere{{0, 0, 0}, 0.05});
  EXPECT_EQ(tracker.add_hypothesis(Cylinder{{0, 0, 0}, {0, 0, 1}, 0.02, 0.1}, id), id);
  EXPECT_EQ(tracker.particles(0).size(), 500u);
}

}  // namespace
}  // namespace primgrasp

namespace primgrasp {
namespace {

TEST(TrackingOrganizedNormals, PlaneNormalsFaceTheViewpointAndHolesGiveNaN) {
  // A 40 x 30 organized cloud of the tilted plane z = 1 + 0.3 x, one pixel a hole.
  perception::Cloud cloud(40, 30);
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 40; ++u) {
      const double x = (u - 20) * 0.002, y = (v - 15) * 0.002;
      cloud.at(u, v) = pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y),
                                     static_cast<float>(1.0 + 0.3 * x));
    }
  }
  cloud.at(5, 5).z = std::nanf("");
  const Eigen::Vector3d expected = Eigen::Vector3d(0.3, 0, -1).normalized();  // to the origin
  std::vector<int> pixels = {0, 5 * 40 + 5, 15 * 40 + 20, 29 * 40 + 39};
  const auto normals = perception::organized_normals(cloud, pixels, Eigen::Vector3d::Zero());
  ASSERT_EQ(normals.size(), 4u);
  EXPECT_TRUE(std::isnan(normals[1].x()));
  for (std::size_t k : {0u, 2u, 3u}) {
    EXPECT_GT(normals[k].dot(expected), 1.0 - 1e-6) << "pixel " << pixels[k];
  }
}

}  // namespace
}  // namespace primgrasp
