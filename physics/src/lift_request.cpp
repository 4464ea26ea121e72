#include <cmath>
#include <primgrasp/physics/check_grasp.hpp>

#include "request_checks.hpp"

namespace primgrasp {

namespace {

constexpr const char* kRequest = "LiftRequest";

void require(bool ok, const char* field, const char* rule, double value) {
  physics_detail::require(ok, kRequest, field, rule, value);
}
void require_positive(double value, const char* field) {
  physics_detail::require_positive(value, kRequest, field);
}
void require_non_negative(double value, const char* field) {
  physics_detail::require_non_negative(value, kRequest, field);
}

}  // namespace

void validate(const LiftRequest& r) {
  require_positive(r.approach_distance, "approach_distance");
  require_positive(r.approach_speed, "approach_speed");
  require_positive(r.hand_acceleration, "hand_acceleration");
  require_non_negative(r.settle_time, "settle_time");
  require(std::isfinite(r.max_settle_time) && r.max_settle_time >= r.settle_time, "max_settle_time",
          ">= settle_time", r.max_settle_time);
  require_non_negative(r.lift_height, "lift_height");
  require_positive(r.lift_speed, "lift_speed");
  require_non_negative(r.hold_time, "hold_time");
  require_non_negative(r.shake_amplitude, "shake_amplitude");
  require_positive(r.shake_frequency, "shake_frequency");
  require_non_negative(r.shake_time_per_axis, "shake_time_per_axis");
  require_positive(r.time_step, "time_step");
  require(r.time_step <= 0.01, "time_step", "at most 0.01 s", r.time_step);
  require(r.solver_iterations >= 1, "solver_iterations", ">= 1", r.solver_iterations);
  require_non_negative(r.solver_residual, "solver_residual");
  if (r.density) require_positive(*r.density, "density");
  require_positive(r.default_density, "default_density");
  require_positive(r.held_distance, "held_distance");
  require_positive(r.held_angle, "held_angle");
  require_non_negative(r.table_penetration, "table_penetration");
  if (r.mu) require_positive(*r.mu, "mu");
  require_positive(r.proximal_torque, "proximal_torque");
  require_positive(r.distal_torque, "distal_torque");
  require_positive(r.closing_speed, "closing_speed");
  require_positive(r.stall_lag, "stall_lag");
  require_positive(r.finger_force, "finger_force");
  require_positive(r.linear_closing_speed, "linear_closing_speed");
  require_positive(r.linear_stall_lag, "linear_stall_lag");
  if (r.stall_torque) require_positive(*r.stall_torque, "stall_torque");
  require_non_negative(r.stall_time, "stall_time");
  require_positive(r.max_closing_time, "max_closing_time");
  require_non_negative(r.grip_time, "grip_time");
}

}  // namespace primgrasp
