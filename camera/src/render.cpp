#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <limits>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/limits.hpp>
#include <primgrasp/objects/object.hpp>
#include <random>

#include "ray_scene.hpp"

namespace primgrasp {

namespace {

void validate_request(const RenderRequest& request) {
  validate(request.intrinsics, "intrinsics");
  validate(request.noise_model, "noise");
  const Eigen::Matrix3d R = request.T_scene_camera.linear();
  if (!request.T_scene_camera.matrix().allFinite() ||
      !(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0)
    throw InputError(
        "T_scene_camera: the rotation must be orthonormal and right-handed (use look_at)");
  if (!(std::isfinite(request.min_depth) && request.min_depth >= 0))
    throw InputError("min_depth: must be finite and >= 0 (m), got " +
                     format_number(request.min_depth));
  if (!(std::isfinite(request.max_depth) && request.max_depth > request.min_depth))
    throw InputError("max_depth: must be finite and greater than min_depth " +
                     format_number(request.min_depth) + " m, got " +
                     format_number(request.max_depth));
  const TableTopRequest& table = request.table;
  for (auto [name, value] :
       {std::pair{"table.length", table.length}, std::pair{"table.width", table.width},
        std::pair{"table.thickness", table.thickness}})
    if (!(std::isfinite(value) && value > 0))
      throw InputError(std::string(name) + ": must be positive (m), got " + format_number(value));
  if (table.center && !table.center->allFinite())
    throw InputError("table.center: must be finite, got " + format_vector(*table.center));
  if (request.threads < 0 || request.threads > kMaxThreads)
    throw InputError("threads: must be within [0, 256] (0: all cores), got " +
                     std::to_string(request.threads));
}

void check_camera_outside(const Scene& scene, const Eigen::Vector3d& camera) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& object = scene.objects[i];
    if (object.primitives.empty() && !object.mesh) continue;
    if (signed_distance(object, camera) <= 0)
      throw InputError("camera position " + format_vector(camera) + " is inside object " +
                       std::to_string(i) + " '" + object.name +
                       "': a depth camera must look at objects from outside");
  }
}

}  // namespace

std::optional<Eigen::Vector3d> objects_center(const Scene& scene,
                                              const TessellationRequest& tessellation) {
  Eigen::AlignedBox3d box;
  for (const Object& object : scene.objects) {
    const TriangleMesh mesh = collision_mesh(object, tessellation);
    if (!mesh.empty()) box.extend(bounds(mesh));
  }
  if (box.isEmpty()) return std::nullopt;
  return Eigen::Vector3d(box.center());
}

RenderedCloud render(const Scene& scene, const RenderRequest& request) {
  validate_request(request);
  const Eigen::Isometry3d& T_scene_camera = request.T_scene_camera;
  const Eigen::Vector3d camera = T_scene_camera.translation();
  check_camera_outside(scene, camera);
  const camera_detail::RayScene rays(scene, request);

  const CameraIntrinsics& K = request.intrinsics;
  RenderedCloud out;
  out.T_scene_camera = T_scene_camera;
  out.frame = request.frame;
  const std::size_t pixels = std::size_t(K.width) * std::size_t(K.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.cloud.width = K.width;
  out.cloud.height = K.height;
  out.cloud.is_dense = false;
  out.cloud.points.assign(pixels, pcl::PointXYZ(nan, nan, nan));
  out.hit_object.assign(pixels, kHitNone);
  out.true_depth.assign(pixels, nan);
  if (request.frame == CloudFrame::Scene) {
    out.cloud.sensor_origin_ =
        Eigen::Vector4f(float(camera.x()), float(camera.y()), float(camera.z()), 0.0f);
    out.cloud.sensor_orientation_ =
        Eigen::Quaternionf(Eigen::Quaterniond(T_scene_camera.linear()).cast<float>());
  } else {
    out.cloud.sensor_origin_ = Eigen::Vector4f::Zero();
    out.cloud.sensor_orientation_ = Eigen::Quaternionf::Identity();
  }

  const Eigen::Matrix3d R = T_scene_camera.linear();
  const bool noisy = request.noise;
  const DepthNoiseModel& noise = request.noise_model;
  auto render_rows = [&](const tbb::blocked_range<int>& rows) {
    std::vector<std::pair<float, int>> scratch;
    for (int v = rows.begin(); v != rows.end(); ++v) {
      // One generator per row, seeded by (seed, row): the same numbers whatever thread
      // renders the row, and rows draw in pixel order.
      std::seed_seq seeds{std::uint32_t(request.seed), std::uint32_t(request.seed >> 32),
                          std::uint32_t(v)};
      std::mt19937_64 rng(seeds);
      std::normal_distribution<double> gauss(0.0, 1.0);
      for (int u = 0; u < K.width; ++u) {
        const Eigen::Vector3d ray_camera((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
        const double ray_length = ray_camera.norm();
        const Eigen::Vector3d direction = R * (ray_camera / ray_length);
        // depth z = t / ray_length along the unit direction
        const std::optional<camera_detail::RayHit> hit =
            rays.cast(camera, direction, request.max_depth * ray_length * (1 + 1e-9), scratch);
        if (!hit) continue;
        const double depth = hit->t / ray_length;
        if (depth < request.min_depth || depth > request.max_depth) continue;
        double measured = depth;
        if (noisy) {
          measured = quantise_depth(noise, depth + axial_sigma(noise, depth) * gauss(rng));
          if (!std::isfinite(measured) || measured <= 0) continue;
        }
        const std::size_t index = std::size_t(v) * K.width + u;
        out.hit_object[index] = hit->label;
        out.true_depth[index] = float(depth);
        Eigen::Vector3d p = measured * ray_camera;
        if (request.frame == CloudFrame::Scene) p = T_scene_camera * p;
        out.cloud.points[index] = pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z()));
      }
    }
  };
  const int concurrency = request.threads > 0 ? request.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(concurrency);
  arena.execute([&] { tbb::parallel_for(tbb::blocked_range<int>(0, K.height), render_rows); });
  return out;
}

}  // namespace primgrasp
