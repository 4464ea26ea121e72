#pragma once
/// The Bullet world of one check: gravity, the table, the grasped object as a free rigid body,
/// the scene's other objects as static obstacles, and (added by the caller) the hand. One per
/// check and never shared, so checks on several threads do not meet.
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>
#include <BulletDynamics/Dynamics/btDiscreteDynamicsWorld.h>

#include <functional>
#include <memory>
#include <optional>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <vector>

#include "culled_compound_algorithm.hpp"
#include "hand_rig.hpp"
#include "object_body.hpp"

namespace primgrasp::physics_detail {

/// The sequential-impulse solver's effort per step (LiftRequest's solver fields).
struct SolverSettings {
  int iterations = 20;
  double residual = 0.0;  ///< (N s)^2: stop a step's iterations early below this; 0: never
  /// Compound children are culled by a bound before Bullet's own test
  /// (culled_compound_algorithm.hpp): the same result; false: Bullet's compound algorithm.
  bool cull_compound_children = true;
};

class LiftWorld {
 public:
  /// The world of `truth` with truth.objects[grasped] free (mass `mass` kg) and the others
  /// static, solved with `solver`. Gravity is -9.81 m/s^2 along the table normal (the scene's
  /// -z without a table).
  LiftWorld(const Scene& truth, std::size_t grasped, double mass, const SolverSettings& solver);
  ~LiftWorld();
  LiftWorld(const LiftWorld&) = delete;
  LiftWorld& operator=(const LiftWorld&) = delete;

  btDiscreteDynamicsWorld& world() { return *world_; }
  /// One fixed step of dt seconds (exactly one Bullet substep).
  void step(double dt);

  /// The table's up direction (the scene's +z without a table).
  const Eigen::Vector3d& up() const { return up_; }
  bool has_table() const { return table_body_ != nullptr; }
  /// Without a table the object is held in place (kinematic) until released.
  void release_object();

  /// The object's centre of mass in its own frame.
  Eigen::Vector3d center_of_mass() const { return object_.T_object_body.translation(); }
  /// The object's frame in the scene frame now.
  Eigen::Isometry3d object_pose() const;
  /// The object's centre moves slower than `speed` (m/s) and it turns slower than
  /// `angular_speed` (rad/s).
  bool object_at_rest(double speed, double angular_speed) const;

  /// When the object counts as at rest: slower than `speed` (m/s) and `angular_speed` (rad/s)
  /// for `steps` consecutive steps.
  struct RestCriterion {
    double speed = 2e-3;
    double angular_speed = 0.02;
    int steps = 50;
  };
  struct SettleOutcome {
    int steps = 0;         ///< steps taken
    bool at_rest = false;  ///< the criterion held at the end
  };
  /// Steps the world (dt s a step, `before_step` called before each: the check holds its hand
  /// there) for at least `min_steps` and on until the object is at rest, at most `max_steps`.
  /// check_grasp()'s settle stage and settle_scene() both settle with this.
  SettleOutcome settle(double dt, int min_steps, int max_steps, const RestCriterion& rest,
                       const std::function<void()>& before_step);
  /// Any hand body penetrating the table deeper than `penetration` (m).
  bool hand_touches_table(const HandRig& hand, double penetration);
  /// The hand's contacts on the object (points closer than 1 mm), forces over the last step dt.
  std::vector<LiftContact> hand_contacts(const HandRig& hand, double dt) const;

 private:
  std::unique_ptr<btRigidBody> make_static(btCollisionShape& shape, const btTransform& pose,
                                           double friction);

  btDefaultCollisionConfiguration configuration_{culled_compound_construction_info()};
  btCollisionDispatcher dispatcher_{&configuration_};
  std::unique_ptr<CulledCompounds> culled_compounds_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();

  std::unique_ptr<btStaticPlaneShape> table_shape_;
  std::unique_ptr<btRigidBody> table_body_;
  ObjectBody object_;
  std::unique_ptr<btDefaultMotionState> object_motion_;
  std::unique_ptr<btRigidBody> object_body_;
  std::vector<ObjectBody> obstacles_;
  std::vector<std::unique_ptr<btRigidBody>> obstacle_bodies_;
};

}  // namespace primgrasp::physics_detail
