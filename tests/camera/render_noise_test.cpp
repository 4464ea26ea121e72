// The depth noise matches its model: sigma(z) = 1.5 mm (z / 1 m)^2 plus the disparity
// quantisation, measured on a table seen straight from above (every pixel at one depth).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>

#include "scenes.hpp"

namespace primgrasp {
namespace {

struct DepthErrors {
  double mean = 0.0;
  double std_dev = 0.0;
  int count = 0;
};

DepthErrors depth_errors_over_table(double height, const DepthNoiseModel& model) {
  Scene scene;
  scene.table = Table{};
  RenderRequest request;
  request.intrinsics = scaled(request.intrinsics, 0.25);  // 160 x 120: 19200 samples
  request.T_scene_camera = look_at({0, 0, height}, {0, 0, 0});
  request.noise_model = model;
  request.table.length = request.table.width = 4.0;  // fills the view at both heights
  request.seed = 42;
  const RenderedCloud rendered = render(scene, request);
  DepthErrors errors;
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < rendered.cloud.size(); ++i) {
    if (rendered.hit_object[i] != kHitTable) continue;
    const double error = rendered.cloud.points[i].z - rendered.true_depth[i];
    sum += error;
    sum2 += error * error;
    ++errors.count;
  }
  errors.mean = sum / errors.count;
  errors.std_dev = std::sqrt(sum2 / errors.count - errors.mean * errors.mean);
  return errors;
}

TEST(RenderNoise, DepthErrorStandardDeviationMatchesTheModelAtTwoDistances) {
  const DepthNoiseModel model;  // Kinect-like defaults
  for (const double height : {1.0, 2.0}) {
    const DepthErrors errors = depth_errors_over_table(height, model);
    ASSERT_EQ(errors.count, 160 * 120) << "height " << height;
    const double predicted = depth_sigma(model, height);
    EXPECT_NEAR(errors.std_dev / predicted, 1.0, 0.10)
        << "height " << height << " m: measured " << errors.std_dev << " predicted " << predicted;
  }
}

TEST(RenderNoise, GaussianPartAloneHasTheAxialSigma) {
  DepthNoiseModel model;
  model.subpixel = 0;  // no quantisation
  for (const double height : {0.8, 1.6}) {
    const DepthErrors errors = depth_errors_over_table(height, model);
    EXPECT_NEAR(errors.std_dev / axial_sigma(model, height), 1.0, 0.05) << "height " << height;
    // Unbiased: the mean error is within 4 standard errors of 0.
    EXPECT_LT(std::abs(errors.mean), 4 * errors.std_dev / std::sqrt(errors.count));
  }
}

TEST(RenderNoise, ModelFiguresAreTheKinectOnes) {
  const DepthNoiseModel model;
  EXPECT_NEAR(axial_sigma(model, 1.0), 1.5e-3, 1e-12);
  EXPECT_NEAR(axial_sigma(model, 2.0), 6.0e-3, 1e-12);
  // dz = z^2 q / (f b) = 1 * 0.125 / (525 * 0.075)
  EXPECT_NEAR(quantisation_step(model, 1.0), 0.125 / (525 * 0.075), 1e-12);
  EXPECT_NEAR(quantisation_step(model, 2.0), 4 * 0.125 / (525 * 0.075), 1e-12);
}

TEST(RenderNoise, MeasuredDepthsLieOnTheDisparityGrid) {
  Scene scene = testing::ball_on_table();
  RenderRequest request;
  request.intrinsics = scaled(request.intrinsics, 0.25);
  request.T_scene_camera = look_at({0.7, -0.5, 0.6}, {0, 0, 0.05});
  const RenderedCloud rendered = render(scene, request);
  const DepthNoiseModel& model = request.noise_model;
  int checked = 0;
  for (const auto& point : rendered.cloud.points) {
    if (!std::isfinite(point.z)) continue;
    const double steps = model.disparity_focal_length * model.baseline / point.z / model.subpixel;
    EXPECT_NEAR(steps, std::round(steps), 1e-3);  // float z: ~1e-5 of a step at 1 m
    ++checked;
  }
  EXPECT_GT(checked, 5000);
}

TEST(RenderNoise, NoisePointsStayOnTheirPixelRays) {
  // Noise moves a point along its ray only: it still projects onto its own pixel.
  Scene scene = testing::ball_on_table();
  RenderRequest request;
  request.intrinsics = scaled(request.intrinsics, 0.25);
  request.T_scene_camera = look_at({0.7, -0.5, 0.6}, {0, 0, 0.05});
  const RenderedCloud rendered = render(scene, request);
  const CameraIntrinsics& K = request.intrinsics;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const auto& p = rendered.cloud.at(u, v);
      if (!std::isfinite(p.z)) continue;
      EXPECT_NEAR(K.fx * p.x / p.z + K.cx, u, 1e-3);
      EXPECT_NEAR(K.fy * p.y / p.z + K.cy, v, 1e-3);
    }
}

}  // namespace
}  // namespace primgrasp
