// Bad input: one clear message each.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/camera/view_arc.hpp>
#include <primgrasp/objects/error.hpp>

#include "scenes.hpp"

namespace primgrasp {
namespace {

using ::testing::HasSubstr;

template <typename Call>
std::string message_of(Call call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(RenderInput, CameraInsideAnObjectIsRejected) {
  const Scene scene = testing::ball_on_table(0.05);
  RenderRequest request;
  request.T_scene_camera = look_at({0.01, 0, 0.05}, {1, 0, 0.05});
  EXPECT_THAT(message_of([&] { render(scene, request); }), HasSubstr("is inside object 0 'ball'"));
}

TEST(RenderInput, LookAtTheCameraPositionIsRejected) {
  EXPECT_THAT(message_of([] {
                look_at({0.5, 0.5, 0.5}, {0.5, 0.5, 0.5});
              }),
              HasSubstr("equals the camera position"));
}

TEST(RenderInput, ZeroOrNegativeIntrinsicsAreRejected) {
  const Scene scene = testing::ball_on_table();
  RenderRequest request;
  request.T_scene_camera = look_at({1, 0, 0.5}, {0, 0, 0});
  auto with = [&](auto change) {
    RenderRequest bad = request;
    change(bad.intrinsics);
    return message_of([&] { render(scene, bad); });
  };
  EXPECT_THAT(with([](CameraIntrinsics& k) { k.fx = 0; }),
              HasSubstr("intrinsics.fx: focal length must be positive (pixels), got 0"));
  EXPECT_THAT(with([](CameraIntrinsics& k) { k.fy = -525; }),
              HasSubstr("intrinsics.fy: focal length must be positive (pixels), got -525"));
  EXPECT_THAT(with([](CameraIntrinsics& k) { k.width = 0; }),
              HasSubstr("intrinsics.width: must be within [1, 16384] pixels, got 0"));
  EXPECT_THAT(with([](CameraIntrinsics& k) { k.height = -4; }),
              HasSubstr("intrinsics.height: must be within [1, 16384] pixels, got -4"));
  EXPECT_THAT(with([](CameraIntrinsics& k) { k.cx = std::nan(""); }),
              HasSubstr("intrinsics.cx: must be finite"));
}

TEST(RenderInput, OtherBadRequestFieldsAreNamed) {
  const Scene scene = testing::ball_on_table();
  RenderRequest request;
  request.T_scene_camera = look_at({1, 0, 0.5}, {0, 0, 0});
  RenderRequest bad = request;
  bad.max_depth = 0.2;
  EXPECT_THAT(message_of([&] { render(scene, bad); }), HasSubstr("max_depth"));
  bad = request;
  bad.T_scene_camera.linear() *= 2;
  EXPECT_THAT(message_of([&] { render(scene, bad); }), HasSubstr("T_scene_camera"));
  bad = request;
  bad.noise_model.axial_sigma_at_1m = -1;
  EXPECT_THAT(message_of([&] { render(scene, bad); }), HasSubstr("noise.axial_sigma_at_1m"));
  bad = request;
  bad.table.width = 0;
  EXPECT_THAT(message_of([&] { render(scene, bad); }), HasSubstr("table.width"));
  EXPECT_THAT(message_of([] { view_arc_poses(ViewArc{}, 0); }), HasSubstr("views"));
}

}  // namespace
}  // namespace primgrasp
