#include "solver_options.hpp"

#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <string>

namespace primgrasp::cli {

namespace {

// A check's cost grows with its iterations and with 1 / step: beyond these bounds one check of
// about 7 s simulated would run for minutes (at 1000 iterations and 0.05 ms, about 20 times
// 40 iterations at 1 ms each), and no finer setting changes a verdict beyond the trial's noise
// floor (physics/README.md, "Convergence").
constexpr int kMaxSolverIterations = 1000;
constexpr double kMinTimeStepMs = 0.05;
constexpr double kMaxTimeStepMs = 10.0;  // LiftRequest::time_step <= 0.01 s

}  // namespace

void SolverOptions::add_to(CLI::App* command) {
  const LiftRequest defaults;
  command->add_option("--solver-iterations", iterations,
                      "physics: iterations of Bullet's solver per step, 1 to " +
                          std::to_string(kMaxSolverIterations) + " (default " +
                          std::to_string(defaults.solver_iterations) +
                          "; physics/README.md, \"Convergence\")");
  command->add_option("--solver-residual", residual,
                      "physics: a step's solver iterations stop early once one changes the "
                      "impulses by less than this, (N s)^2 >= 0 (default " +
                          format_number(defaults.solver_residual) + ": always all iterations)");
  command->add_option("--time-step", time_step_ms,
                      "MS: physics: Bullet's fixed step, " + format_number(kMinTimeStepMs) +
                          " to " + format_number(kMaxTimeStepMs) + " (default " +
                          format_number(defaults.time_step * 1e3) + ")");
}

LiftRequest SolverOptions::applied_to(LiftRequest request) const {
  if (iterations) {
    if (*iterations < 1 || *iterations > kMaxSolverIterations)
      throw InputError("--solver-iterations: must be 1 to " + std::to_string(kMaxSolverIterations) +
                       ", got " + std::to_string(*iterations));
    request.solver_iterations = *iterations;
  }
  if (residual) {
    if (!(std::isfinite(*residual) && *residual >= 0.0))
      throw InputError("--solver-residual: must be a number >= 0, got " + format_number(*residual));
    request.solver_residual = *residual;
  }
  if (time_step_ms) {
    if (!(std::isfinite(*time_step_ms) && *time_step_ms >= kMinTimeStepMs &&
          *time_step_ms <= kMaxTimeStepMs))
      throw InputError("--time-step: must be a step in ms from " + format_number(kMinTimeStepMs) +
                       " to " + format_number(kMaxTimeStepMs) + ", got " +
                       format_number(*time_step_ms));
    request.time_step = *time_step_ms * 1e-3;
  }
  return request;
}

nlohmann::json solver_json(const LiftRequest& request) {
  return {{"solver_iterations", request.solver_iterations},
          {"solver_residual", request.solver_residual},
          {"time_step", request.time_step}};
}

}  // namespace primgrasp::cli
