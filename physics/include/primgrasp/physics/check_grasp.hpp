#pragma once
/// The lift-and-shake check (issue 16): a planned grasp executed in Bullet dynamics on the true
/// object. The object settles on the table, the hand moves kinematically along the approach to
/// the planned palm pose, its fingers close under torque-limited motors (the HandModel's DOFs,
/// coupling, breakaway and limits) until they stall, then the hand lifts, holds and shakes.
/// Everything is in the frame of the scene (the frame of the grasp's pose).
// clang-format off
// object.hpp uses TessellationRequest without including its header: include it first.
#include <primgrasp/objects/tessellate.hpp>
// clang-format on
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/plan.hpp>
// A true scene is checked as given; settle_scene() first brings its objects to the rest poses
// the check's settle stage would reach, and comes with this header.
#include <primgrasp/physics/settle_scene.hpp>
#include <string>
#include <vector>

namespace primgrasp {

/// Options of one check. Lengths in metres, angles in radians, times in seconds.
struct LiftRequest {
  /// Index in truth.objects of the grasped object, the one free rigid body. The scene's other
  /// objects are static obstacles (the hand may hit them; they do not move).
  std::size_t object = 0;
  /// The hand starts this far back along -approach from grasp.pose (design.md: 80 mm, the
  /// planner's standoff), > 0.
  double approach_distance = 0.08;
  double approach_speed = 0.1;  ///< m/s, > 0: cruise speed of the approach
  /// m/s^2, > 0: acceleration and deceleration of every straight hand motion (approach, lift):
  /// a trapezoidal velocity profile, so the object is not hit by a velocity step.
  double hand_acceleration = 2.0;
  /// s, >= 0: the object settles on the table for at least this long before the approach ...
  double settle_time = 0.3;
  /// s, >= settle_time: ... and on until it is at rest (its centre slower than 2 mm/s and its
  /// turn slower than 0.02 rad/s), at most this long. A true scene need not give an object in
  /// a pose it rests in: a rounded body rocks for a while before it lies still, and the
  /// approach must not count that as the hand knocking it over.
  double max_settle_time = 2.0;
  double lift_height = 0.15;  ///< m, >= 0: along the table normal (+z without a table)
  double lift_speed = 0.1;    ///< m/s, > 0
  double hold_time = 1.0;     ///< s, >= 0: at the lifted pose
  /// m, >= 0: the shake's peak displacement along each palm axis (x, y, z in turn), a 2 Hz
  /// sinusoid under a sin^2 window over each axis's time, so it starts and ends at rest.
  double shake_amplitude = 0.02;
  double shake_frequency = 2.0;      ///< Hz, > 0
  double shake_time_per_axis = 1.0;  ///< s, >= 0
  /// s, > 0 and <= 0.01: Bullet's fixed step (one substep per step). 1 ms (1 kHz) resolves
  /// the finger servo's 10 ms time constant in 10 steps and the 2 Hz shake in 500 a period,
  /// and keeps a fingertip closing at 1.5 rad/s (about 0.2 m/s) to 0.2 mm a step, below the
  /// 0.5 mm shape margins, so it cannot tunnel into the object; finer steps cost time linearly.
  double time_step = 1e-3;
  /// >= 1: iterations of Bullet's sequential-impulse solver per step. 40: the fewest whose
  /// verdicts agree with finer solvers about as well as a 1 um nudge of the grasp agrees with
  /// itself; 20 under-resolves the grip (physics/README.md, "Convergence").
  int solver_iterations = 40;
  /// (N s)^2, >= 0: a step's solver iterations stop early once one changes the impulses by
  /// less than this (the sum of squares over every constraint row); 0: always all
  /// solver_iterations.
  double solver_residual = 0.0;
  /// A compound body's children (a mesh body's convex pieces, a hand body's link shapes) that
  /// are provably out of reach of the other body skip Bullet's per-child test: the same result
  /// bit for bit, cheaper for many-piece bodies (physics/README.md, "Speed"). false: Bullet's
  /// own compound algorithm, the reference this is tested against.
  bool cull_compound_children = true;
  /// kg/m^3, > 0: when set, the object's mass is its volume x this density (overriding the
  /// scene's mass); nullopt (default): the scene's mass.
  std::optional<double> density;
  /// kg/m^3, > 0: the density of an object whose mass is not positive (an Object built in code
  /// without one; a scene file always gives one).
  double default_density = 500.0;
  /// Held: the object's pose relative to the palm stays within these of its pose at the end of
  /// closing (its centre of mass moves less than held_distance, it turns less than held_angle).
  double held_distance = 0.01;              ///< m, > 0
  double held_angle = 0.17453292519943295;  ///< rad (10 deg), > 0
  /// m, >= 0: a hand link hits the table when it sinks deeper than this into it (0: any
  /// touch). A fingertip that closes onto the table is stopped by it and sinks less than the
  /// 0.5 mm contact margins; the kinematic palm driven into it sinks without bound. 1 mm
  /// removes the table from the outcomes that change with the solver's accuracy but not their
  /// number (physics/README.md, "Convergence"), so the default stays 0.
  double table_penetration = 0.0;
  /// Friction of every hand-object contact, > 0; nullopt (default): the material table (the
  /// link's material against the object's). The table is wood.
  std::optional<double> mu;
  /// N m, > 0: torque limit of the first (proximal) joint of each closing DOF (the Barrett
  /// URDF's effort limit of its inner joints).
  double proximal_torque = 2.0;
  /// N m, > 0: torque limit of the other joints a closing DOF drives (the Barrett's outer
  /// joints' effort limit).
  double distal_torque = 1.0;
  double closing_speed = 1.5;  ///< rad/s, > 0: a revolute DOF's command rate
  /// rad, > 0: a joint is blocked when it lags its coupled target by more than this; a
  /// blocked breakaway joint latches, a DOF whose joints are all blocked stalls.
  double stall_lag = 0.05;
  /// N, > 0: force limit of a prismatic finger joint's motor (a gripper's jaw; the bundled
  /// parallel-jaw gripper's URDF effort limit; the Panda hand's continuous force is 70 N).
  double finger_force = 40.0;
  /// m/s, > 0: a prismatic DOF's command rate (the Panda hand's jaws: 0.05 m/s each).
  double linear_closing_speed = 0.05;
  double linear_stall_lag = 0.002;  ///< m, > 0: stall_lag of a prismatic joint
  /// N m, > 0: when set, a revolute DOF also stalls once the object's contact forces on its
  /// links have loaded its first joint with more than this torque against closing for
  /// stall_time, even while the finger still moves (the BH8's motor current threshold; a light
  /// object squeezed out of the grip moves the fingers on at their torque limits, and only
  /// a load sensor sees it); its command then stays stall_lag ahead, so the motor squeezes on
  /// as after a lag stall. nullopt (default): the lag alone stalls a DOF. physics/README.md,
  /// "Closing", gives what each rule does to the held counts.
  std::optional<double> stall_torque;
  /// s, >= 0: how long the load must stay above stall_torque (0: one step), so the impulse of
  /// a fingertip's first touch does not stall a finger that then drags the object into the palm.
  double stall_time = 0.02;
  double max_closing_time = 2.5;  ///< s, > 0: closing ends here even if a DOF still moves
  /// s, >= 0: after every DOF stalled, the grip builds for this long before the lift.
  double grip_time = 0.1;
  /// Stop the simulation at the first failure (then slip_m, slip_rad and final_contacts are
  /// those of that moment); false: run every stage (failures are still reported at the first).
  bool stop_at_failure = true;
};

/// Throws InputError naming the field ("LiftRequest.time_step: must be positive, got 0").
void validate(const LiftRequest& request);

/// Where the check failed; Held when it did not.
enum class LiftStage {
  Held,      ///< held through the end of the shake
  Approach,  ///< the object moved (knocked over) while the hand approached
  Table,     ///< a hand link touched the table during the approach or the closing
  Closing,   ///< the fingers stalled (or the closing timed out) without touching the object
  Lift,      ///< the object slipped or fell during the lift
  Hold,      ///< ... during the hold
  Shake,     ///< ... during the shake
};

/// "held", "approach", "table", "closing", "lift", "hold", "shake".
std::string lift_stage_name(LiftStage stage);
/// The stage of that name, or nullopt.
std::optional<LiftStage> parse_lift_stage(const std::string& name);

/// A contact of the hand on the object at the end of the check.
struct LiftContact {
  std::string link;                                    ///< the hand link's name
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< on the object surface, scene frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, out of the object, scene frame
  double force = 0.0;                                  ///< N, the normal force of the last step
};

struct LiftResult {
  bool held = false;  ///< stage == Held
  LiftStage stage = LiftStage::Held;
  /// m: the largest displacement of the object's centre of mass relative to the palm since the
  /// end of closing (0 when the check ended before).
  double slip_m = 0.0;
  double slip_rad = 0.0;                    ///< rad: the same for its rotation
  std::vector<LiftContact> final_contacts;  ///< when the check ended
  double simulated_time = 0.0;              ///< s
  /// The object's pose (its frame, as in the scene) when the check ended, scene frame.
  Eigen::Isometry3d final_object_pose = Eigen::Isometry3d::Identity();
};

/// Executes `grasp` (planned for truth.objects[request.object] with `hand`) in a Bullet world of
/// its own: deterministic (same input, same result), callable from several threads at once.
/// Throws InputError for a bad request, an object index out of range, a grasp whose DOFs do
/// not name the hand's, or an object without a body.
LiftResult check_grasp(const Scene& truth, const HandModel& hand, const PlannedGrasp& grasp,
                       const LiftRequest& request = {});

/// Many checks in parallel (TBB, `threads` workers, 0 = all cores), each with its own world;
/// the results in input order, identical to serial check_grasp() calls.
std::vector<LiftResult> check_grasps(const Scene& truth, const HandModel& hand,
                                     const std::vector<PlannedGrasp>& grasps,
                                     const LiftRequest& request, int threads);

}  // namespace primgrasp
