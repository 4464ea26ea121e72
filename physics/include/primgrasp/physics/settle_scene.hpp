#pragma once
/// Settle to rest: every object of a scene comes to rest on the table under gravity, in the same
/// Bullet world check_grasp() uses (its shapes, masses, friction, step and solver). A true scene
/// whose objects are given in poses they do not rest in (a rounded body rocks, a box on its edge
/// falls) would otherwise move in the check's settle, away from where a camera saw it.
/// Everything is in the frame of the scene.
// clang-format off
// object.hpp uses TessellationRequest without including its header: include it first.
#include <primgrasp/objects/tessellate.hpp>
// clang-format on
#include <optional>
#include <primgrasp/objects/scene.hpp>
#include <vector>

namespace primgrasp {

/// Options of settle_scene(). Lengths in metres, angles in radians, times in seconds.
struct SettleRequest {
  /// s, > 0 and <= 0.01: Bullet's fixed step, as LiftRequest::time_step (the check's default).
  double time_step = 1e-3;
  /// >= 1: as LiftRequest::solver_iterations. 20, not the check's 40: a body coming to rest
  /// alone on the table has no grip to resolve, and the trial's clouds stay those measured.
  int solver_iterations = 20;
  double solver_residual = 0.0;  ///< >= 0: as LiftRequest::solver_residual (the check's default)
  /// s, >= 0: each object falls and settles for at least this long ...
  double min_time = 0.3;
  /// s, >= min_time: ... and on until it has been at rest for `rest_time`, at most this long.
  double max_time = 5.0;
  /// s, > 0: at rest = its centre slower than `rest_speed` and its turn slower than
  /// `rest_angular_speed` for this long (a rocking body is still for an instant at each turn).
  double rest_time = 0.05;
  double rest_speed = 2e-3;          ///< m/s, > 0
  double rest_angular_speed = 0.02;  ///< rad/s, > 0
  /// kg/m^3, > 0: when set, every object's mass is its volume x this density (as
  /// LiftRequest::density); nullopt (default): the scene's masses. Only the contact's
  /// compliance depends on it: a rest pose hardly does.
  std::optional<double> density;
  /// kg/m^3, > 0: the density of an object whose mass is not positive.
  double default_density = 500.0;
};

/// Throws InputError naming the field ("SettleRequest.time_step: must be positive, got 0").
void validate(const SettleRequest& request);

/// What settle_scene() did to one object.
struct SettledObject {
  /// The rigid motion from the given pose to the rest pose (scene frame): the settled object
  /// is the given one moved by it.
  Eigen::Isometry3d T_rest_given = Eigen::Isometry3d::Identity();
  double moved = 0.0;        ///< m: how far its centre of mass moved
  double turned = 0.0;       ///< rad: the angle of T_rest_given's rotation
  double settle_time = 0.0;  ///< s: simulated until it was at rest (or max_time)
  bool at_rest = false;      ///< false when max_time ended the settle first
};

struct SettleResult {
  /// The input scene with every object in its rest pose (primitives, mesh, mesh pose and
  /// centre-of-mass override moved); everything else as given.
  Scene scene;
  std::vector<SettledObject> objects;  ///< one per scene object, in order
};

/// Lets each object of `scene` fall and come to rest on the table, in index order: object i is
/// the free body of a world in which the table and the other objects (those before i already
/// at rest) are static, exactly the world check_grasp() builds for it. Deterministic (same
/// input, same result) and callable from several threads at once. Throws InputError for a bad
/// request or a scene without a table (nothing to rest on).
SettleResult settle_scene(const Scene& scene, const SettleRequest& request = {});

}  // namespace primgrasp
