#pragma once
/// The hand in Bullet: one rigid body per group of links that no closing DOF moves apart (the
/// palm with the Barrett's knuckles, whose spread is held, and finger 3's fixed base), hinge
/// constraints with torque-limited motors at the revolute joints of the closing DOFs and
/// slider constraints with force-limited motors at the prismatic ones (a gripper's jaws).
///
/// Why rigid bodies and constraints rather than btMultiBody: the palm follows a prescribed
/// trajectory (the arm), which Bullet models exactly as a kinematic rigid body (its velocity
/// taken from the motion, so contacts and the finger hinges see the arm's motion); a
/// btMultiBody base is either fixed or free. The fingers are two-link chains of light links on
/// that kinematic base, where the sequential-impulse solver's hinge drift stays small at a 1 ms
/// step, and each hinge motor takes its torque limit directly as a maximum
/// impulse per step, which is the Barrett's motor-and-clutch behaviour we need (the coupling and
/// breakaway come from the HandModel, commanded as per-joint targets).
#include <BulletCollision/BroadphaseCollision/btDispatcher.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/ConstraintSolver/btHingeConstraint.h>
#include <BulletDynamics/ConstraintSolver/btSliderConstraint.h>
#include <BulletDynamics/Dynamics/btDiscreteDynamicsWorld.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <LinearMath/btDefaultMotionState.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <memory>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/hand_state.hpp>
#include <primgrasp/objects/material.hpp>
#include <vector>

namespace primgrasp::physics_detail {

/// Collision groups of the lift world.
enum CollisionGroup : int {
  kTableGroup = 1,   ///< the table and the static obstacles
  kObjectGroup = 2,  ///< the grasped object
  kHandGroup = 4,    ///< every hand body
};

/// Motor limits and closing knobs (LiftRequest's, in one place).
struct FingerDrive {
  double proximal_torque = 2.0;        ///< N m
  double distal_torque = 1.0;          ///< N m
  double closing_speed = 1.5;          ///< rad/s of the DOF command
  double stall_lag = 0.05;             ///< rad
  double finger_force = 40.0;          ///< N, a prismatic joint's motor
  double linear_closing_speed = 0.05;  ///< m/s of a prismatic DOF's command
  double linear_stall_lag = 2e-3;      ///< m
  /// N m: a revolute DOF stalls once the object's push on its links has loaded its first joint
  /// with more than this torque against closing for stall_time (the motor's current threshold);
  /// infinity: never (the lag alone stalls it).
  double stall_torque = std::numeric_limits<double>::infinity();
  double stall_time = 0.02;  ///< s
  /// The load rule is on (close() needs the object's pushes).
  bool senses_load() const { return std::isfinite(stall_torque); }
};

/// One hand body: its shape and, per compound child, the link it belongs to and that link's
/// friction on the object (read by the contact callback of the lift world).
struct HandBody {
  std::unique_ptr<btCompoundShape> shape;
  std::vector<std::unique_ptr<btCollisionShape>> children;
  std::vector<int> child_link;   ///< link index per compound child
  std::vector<double> child_mu;  ///< friction on the object per compound child
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
  int root_link = -1;
  Eigen::Isometry3d T_hand_root = Eigen::Isometry3d::Identity();  ///< at the start posture
};

/// One contact's normal force of the object on a hand link.
struct ObjectPush {
  int link = -1;                                    ///< the hand link's index
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< m, on the link, world frame
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< N, on the link, world frame
};

class HandRig {
 public:
  /// Bodies at `dofs` (the hand's DOF values: the pre-grasp's open fingers, the grasp's spread)
  /// with the palm at T_world_hand; `mu_of_link` gives each link's friction on the object.
  HandRig(const HandModel& hand, const Eigen::VectorXd& dofs, const Eigen::Isometry3d& T_world_hand,
          const std::vector<double>& mu_of_link, const FingerDrive& drive);
  ~HandRig();
  HandRig(const HandRig&) = delete;
  HandRig& operator=(const HandRig&) = delete;

  void add_to(btDiscreteDynamicsWorld& world);
  void remove_from(btDiscreteDynamicsWorld& world);

  /// Where the palm is at the end of the next step (the kinematic target).
  void move_palm(const Eigen::Isometry3d& T_world_hand);
  const Eigen::Isometry3d& palm_pose() const { return T_world_hand_; }

  /// Holds every joint at the current targets (before closing).
  void hold(double dt);
  /// Advances every closing DOF that has not stalled by closing_speed * dt, latches blocked
  /// breakaway joints, and sets each hinge motor towards its coupled target.
  /// `pushes`: the object's contact forces on the hand over the last step (object_pushes()).
  void close(double dt, const std::vector<ObjectPush>& pushes);
  /// Every closing DOF stalled (all its joints blocked) or at its limit.
  bool all_stalled() const;
  /// close() stalls a DOF on its load too (FingerDrive::stall_torque is set).
  bool senses_load() const { return drive_.senses_load(); }
  /// The torque (N m) the pushes put on DOF d's first joint against closing; 0 for a DOF whose
  /// first joint is not a hinge.
  double closing_load(std::size_t d, const std::vector<ObjectPush>& pushes) const;

  const std::vector<HandBody>& bodies() const { return bodies_; }
  const btRigidBody& palm_body() const { return *bodies_[palm_body_].body; }
  /// The hand body of a collision object, or nullptr for one that is not the hand's.
  const HandBody* body_of(const btCollisionObject* object) const;
  const std::string& link_name(int link) const { return hand_.links()[std::size_t(link)].name; }

 private:
  /// A driven joint: a hinge (revolute) or a slider (prismatic) with its motor.
  struct FingerJoint {
    int joint = -1;
    int dof = -1;
    double direction = 1.0;   ///< +1 when the joint's value grows as its DOF closes
    double max_effort = 0.0;  ///< N m (hinge) or N (slider)
    double stall_lag = 0.0;   ///< rad or m
    double max_speed = 0.0;   ///< rad/s or m/s
    std::unique_ptr<btTypedConstraint> constraint;
    btHingeConstraint* hinge = nullptr;    ///< the constraint, when revolute
    btSliderConstraint* slider = nullptr;  ///< the constraint, when prismatic
    /// The joint value (rad or m).
    double value() const;
    /// The motor towards `velocity` (rad/s or m/s) at most at its effort limit.
    void drive(double velocity, double dt);
  };
  void build_bodies(const std::vector<double>& mu_of_link);
  void build_hinges();
  void drive_hinges(double dt);
  /// Stalls DOF d with its command stall_lag past where it is, so its motor keeps squeezing at
  /// its torque limit as a DOF stalled by its lag does.
  void stall_loaded(std::size_t d);

  const HandModel& hand_;
  FingerDrive drive_;
  HandState state_;
  Eigen::Isometry3d T_world_hand_;
  std::vector<int> group_root_;  ///< per link: the link whose body carries it
  std::vector<int> body_of_link_root_;
  std::vector<HandBody> bodies_;
  std::size_t palm_body_ = 0;
  std::vector<FingerJoint> hinges_;
  std::vector<double> dof_command_;
  std::vector<char> dof_stalled_;
  std::vector<double> dof_loaded_time_;  ///< s: how long each DOF's load has exceeded stall_torque
};

/// The contact forces the object put on the hand's links over the last step of dt seconds.
std::vector<ObjectPush> object_pushes(btDispatcher& dispatcher, const HandRig& hand, double dt);

}  // namespace primgrasp::physics_detail
