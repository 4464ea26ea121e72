#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/physics/check_grasp.hpp>

#include "hand_motion.hpp"
#include "hand_rig.hpp"
#include "lift_world.hpp"
#include "object_symmetry.hpp"

namespace primgrasp {

using namespace physics_detail;

namespace {

/// The DOFs the hand starts with: every closing DOF open (the pre-grasp's value), every other
/// DOF (the Barrett's spread) at the grasp's final value, which the planner held while closing.
Eigen::VectorXd start_dofs(const HandModel& hand, const PlannedGrasp& grasp) {
  Eigen::VectorXd dofs = hand.pregrasp(grasp.pregrasp).dofs;
  for (const auto& [name, value] : grasp.dofs) {
    const std::optional<int> d = hand.dof_index(name);
    if (!d)
      throw InputError("check_grasp: grasp.dofs: '" + name + "' is not a DOF of hand '" +
                       hand.name() + "'");
    if (!hand.dofs()[std::size_t(*d)].closes()) dofs[*d] = value;
  }
  return dofs;
}

/// Each link's friction on the object: request.mu, else the material table.
std::vector<double> link_friction(const HandModel& hand, const Object& object,
                                  const LiftRequest& request) {
  std::vector<double> mu;
  for (const HandLink& link : hand.links())
    mu.push_back(request.mu ? *request.mu : friction_coefficient(link.material, object.material));
  return mu;
}

/// Removes the hand from the world before either is destroyed.
struct HandInWorld {
  HandRig& hand;
  LiftWorld& world;
  HandInWorld(HandRig& h, LiftWorld& w) : hand(h), world(w) { hand.add_to(world.world()); }
  ~HandInWorld() { hand.remove_from(world.world()); }
};

/// One check's run through its stages: steps the world, moves the palm, records the first
/// failure and the slip.
class LiftRun {
 public:
  LiftRun(LiftWorld& world, HandRig& hand, const LiftRequest& request,
          const ObjectSymmetry& symmetry)
      : world_(world),
        hand_(hand),
        request_(request),
        dt_(request.time_step),
        symmetry_(symmetry) {}

  void settle(const Eigen::Isometry3d& T_start) {
    // At rest for 50 ms on end: a rocking body is still for an instant at each turn.
    const LiftWorld::RestCriterion rest{2e-3, 0.02, steps_for(0.05)};
    world_.settle(dt_, steps_for(request_.settle_time), steps_for(request_.max_settle_time), rest,
                  [&] {
                    hand_.move_palm(T_start);
                    hand_.hold(dt_);
                    time_ += dt_;
                  });
    settled_ = world_.object_pose();
  }

  /// Moves the palm from T_start to T_grasp; false when the run ends here.
  bool approach(const Eigen::Isometry3d& T_start, const Eigen::Isometry3d& T_grasp) {
    const StraightMove move{T_start.translation(), T_grasp.translation(), request_.approach_speed,
                            request_.hand_acceleration};
    for (int k = 0; k < steps_for(move.duration()); ++k) {
      Eigen::Isometry3d T = T_grasp;
      T.translation() = move.at((k + 1) * dt_);
      step(T, [this] { hand_.hold(dt_); });
      if (world_.hand_touches_table(hand_, request_.table_penetration) && fail(LiftStage::Table))
        return false;
      const auto [moved, turned] = deviation(settled_, world_.object_pose());
      if ((moved > request_.held_distance || turned > request_.held_angle) &&
          fail(LiftStage::Approach))
        return false;
    }
    return true;
  }

  /// Closes the fingers until they stall, lets the grip build; false when the run ends here.
  bool close() {
    const Eigen::Isometry3d T = hand_.palm_pose();
    const int max_steps = steps_for(request_.max_closing_time);
    for (int k = 0; k < max_steps && !hand_.all_stalled(); ++k) {
      step(T, [this] {
        hand_.close(dt_, hand_.senses_load()
                             ? object_pushes(*world_.world().getDispatcher(), hand_, dt_)
                             : std::vector<ObjectPush>{});
      });
      if (world_.hand_touches_table(hand_, request_.table_penetration) && fail(LiftStage::Table))
        return false;
    }
    for (int k = 0; k < steps_for(request_.grip_time); ++k) {
      step(T, [this] { hand_.hold(dt_); });
      if (world_.hand_touches_table(hand_, request_.table_penetration) && fail(LiftStage::Table))
        return false;
    }
    // Contacts before the release: re-adding the object to the world clears its manifolds.
    const bool touching = !world_.hand_contacts(hand_, dt_).empty();
    world_.release_object();
    T_palm_object_ = T.inverse() * world_.object_pose();
    return touching || !fail(LiftStage::Closing);
  }

  /// The palm along `path(t)` for `duration` s as stage `stage`; false when the run ends here.
  template <class Path>
  bool carry(LiftStage stage, double duration, const Path& path) {
    for (int k = 0; k < steps_for(duration); ++k) {
      step(path((k + 1) * dt_), [this] { hand_.hold(dt_); });
      const auto [slip, turn] =
          deviation(T_palm_object_, hand_.palm_pose().inverse() * world_.object_pose());
      slip_m_ = std::max(slip_m_, slip);
      slip_rad_ = std::max(slip_rad_, turn);
      if ((slip > request_.held_distance || turn > request_.held_angle) && fail(stage))
        return false;
    }
    return true;
  }

  LiftResult result() const {
    LiftResult r;
    r.stage = failure_ ? *failure_ : LiftStage::Held;
    r.held = !failure_;
    r.slip_m = slip_m_;
    r.slip_rad = slip_rad_;
    r.final_contacts = world_.hand_contacts(hand_, dt_);
    r.simulated_time = time_;
    r.final_object_pose = world_.object_pose();
    return r;
  }

 private:
  int steps_for(double duration) const { return int(std::ceil(duration / dt_ - 1e-9)); }

  template <class Drive>
  void step(const Eigen::Isometry3d& T_world_hand, const Drive& drive) {
    hand_.move_palm(T_world_hand);
    drive();
    world_.step(dt_);
    time_ += dt_;
  }

  /// Records the first failure; true when the run stops at it.
  bool fail(LiftStage stage) {
    if (!failure_) failure_ = stage;
    return request_.stop_at_failure;
  }

  /// How far the centre of mass moved and how far the object turned from pose a to pose b, up
  /// to the object's symmetry (see ObjectSymmetry).
  std::pair<double, double> deviation(const Eigen::Isometry3d& a,
                                      const Eigen::Isometry3d& b) const {
    const Eigen::Vector3d c = world_.center_of_mass();
    const double moved = (a * c - b * c).norm();
    return {moved, symmetry_.turn(a.linear(), b.linear())};
  }

  LiftWorld& world_;
  HandRig& hand_;
  const LiftRequest& request_;
  const double dt_;
  const ObjectSymmetry symmetry_;
  double time_ = 0.0;
  Eigen::Isometry3d settled_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_palm_object_ = Eigen::Isometry3d::Identity();
  std::optional<LiftStage> failure_;
  double slip_m_ = 0.0, slip_rad_ = 0.0;
};

}  // namespace

LiftResult check_grasp(const Scene& truth, const HandModel& hand, const PlannedGrasp& grasp,
                       const LiftRequest& request) {
  validate(request);
  if (request.object >= truth.objects.size())
    throw InputError("LiftRequest.object: must be an index of the truth scene's " +
                     std::to_string(truth.objects.size()) + " objects, got " +
                     std::to_string(request.object));
  const Object& object = truth.objects[request.object];

  const Eigen::Vector3d approach = grasp.pose.linear().col(2);
  Eigen::Isometry3d T_start = grasp.pose;
  T_start.translation() -= request.approach_distance * approach;

  LiftWorld world(truth, request.object,
                  object_mass(object, request.density, request.default_density),
                  SolverSettings{request.solver_iterations, request.solver_residual,
                                 request.cull_compound_children});
  FingerDrive drive{request.proximal_torque, request.distal_torque, request.closing_speed,
                    request.stall_lag,       request.finger_force,  request.linear_closing_speed,
                    request.linear_stall_lag};
  if (request.stall_torque) drive.stall_torque = *request.stall_torque;
  drive.stall_time = request.stall_time;
  HandRig rig(hand, start_dofs(hand, grasp), T_start, link_friction(hand, object, request), drive);
  const HandInWorld hand_in_world(rig, world);

  LiftRun run(world, rig, request, object_symmetry(object));
  run.settle(T_start);
  if (!run.approach(T_start, grasp.pose) || !run.close()) return run.result();

  const Eigen::Isometry3d T_grasp = rig.palm_pose();
  const StraightMove lift{T_grasp.translation(),
                          T_grasp.translation() + request.lift_height * world.up(),
                          request.lift_speed, request.hand_acceleration};
  auto lifted = [&](double t) {
    Eigen::Isometry3d T = T_grasp;
    T.translation() = lift.at(t);
    return T;
  };
  if (!run.carry(LiftStage::Lift, lift.duration(), lifted)) return run.result();
  const Eigen::Isometry3d T_lifted = lifted(lift.duration());
  if (!run.carry(LiftStage::Hold, request.hold_time, [&](double) { return T_lifted; }))
    return run.result();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d direction = T_lifted.linear().col(axis);
    auto shaken = [&](double t) {
      Eigen::Isometry3d T = T_lifted;
      T.translation() +=
          direction * shake_offset(t, request.shake_amplitude, request.shake_frequency,
                                   request.shake_time_per_axis);
      return T;
    };
    if (!run.carry(LiftStage::Shake, request.shake_time_per_axis, shaken)) return run.result();
  }
  return run.result();
}

}  // namespace primgrasp
