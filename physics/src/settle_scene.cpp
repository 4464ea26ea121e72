#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/settle_scene.hpp>

#include "convex_decomposition.hpp"
#include "lift_world.hpp"
#include "request_checks.hpp"

namespace primgrasp {

using namespace physics_detail;

namespace {

/// `object` moved rigidly by T_new_old: its primitives, its mesh (and the mesh's pose in the
/// object frame, and its convex decomposition), its centre-of-mass override.
Object moved(const Object& object, const Eigen::Isometry3d& T_new_old) {
  Object out = object;
  for (Primitive& p : out.primitives) p = transformed(p, T_new_old);
  if (out.mesh) {
    out.mesh->pose = T_new_old * out.mesh->pose;
    out.mesh->mesh = transformed(object.mesh->mesh, T_new_old);
    // The check of the settled object then finds the given mesh's pieces moved with it, not a
    // second HACD run on the moved vertices (seconds per mesh, and a different decomposition).
    if (!out.mesh->mesh.empty())
      share_moved_decomposition(object.mesh->mesh, T_new_old, out.mesh->mesh);
  }
  if (out.center_of_mass) out.center_of_mass = T_new_old * *out.center_of_mass;
  return out;
}

int steps_for(double duration, double dt) { return int(std::ceil(duration / dt - 1e-9)); }

/// Object `index` of `scene` settled in the check's world, the others static.
SettledObject settle_object(const Scene& scene, std::size_t index, const SettleRequest& request) {
  const Object& object = scene.objects[index];
  LiftWorld world(scene, index, object_mass(object, request.density, request.default_density),
                  SolverSettings{request.solver_iterations, request.solver_residual});
  const double dt = request.time_step;
  const LiftWorld::RestCriterion rest{request.rest_speed, request.rest_angular_speed,
                                      std::max(1, steps_for(request.rest_time, dt))};
  const LiftWorld::SettleOutcome outcome = world.settle(
      dt, steps_for(request.min_time, dt), steps_for(request.max_time, dt), rest, [] {});
  SettledObject settled;
  settled.T_rest_given = world.object_pose();
  const Eigen::Vector3d c = world.center_of_mass();
  settled.moved = (settled.T_rest_given * c - c).norm();
  settled.turned = Eigen::AngleAxisd(settled.T_rest_given.linear()).angle();
  settled.settle_time = outcome.steps * dt;
  settled.at_rest = outcome.at_rest;
  return settled;
}

}  // namespace

void validate(const SettleRequest& r) {
  constexpr const char* kRequest = "SettleRequest";
  require_positive(r.time_step, kRequest, "time_step");
  require(r.time_step <= 0.01, kRequest, "time_step", "at most 0.01 s", r.time_step);
  require(r.solver_iterations >= 1, kRequest, "solver_iterations", ">= 1", r.solver_iterations);
  require_non_negative(r.solver_residual, kRequest, "solver_residual");
  require_non_negative(r.min_time, kRequest, "min_time");
  require(std::isfinite(r.max_time) && r.max_time >= r.min_time, kRequest, "max_time",
          ">= min_time", r.max_time);
  require_positive(r.rest_time, kRequest, "rest_time");
  require_positive(r.rest_speed, kRequest, "rest_speed");
  require_positive(r.rest_angular_speed, kRequest, "rest_angular_speed");
  if (r.density) require_positive(*r.density, kRequest, "density");
  require_positive(r.default_density, kRequest, "default_density");
}

SettleResult settle_scene(const Scene& scene, const SettleRequest& request) {
  validate(request);
  if (!scene.table)
    throw InputError("settle_scene: the scene has no table: there is nothing to rest on");
  SettleResult result;
  result.scene = scene;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    result.objects.push_back(settle_object(result.scene, i, request));
    result.scene.objects[i] = moved(result.scene.objects[i], result.objects.back().T_rest_given);
  }
  return result;
}

}  // namespace primgrasp
