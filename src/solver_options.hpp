#pragma once
/// --solver-iterations, --solver-residual and --time-step of `plan --lift` and `trial`: the
/// physics check's solver accuracy (LiftRequest's fields of the same meaning), so a verdict
/// can be checked against a finer solver from the command line (physics/README.md,
/// "Convergence").
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <primgrasp/physics/check_grasp.hpp>

namespace primgrasp::cli {

struct SolverOptions {
  std::optional<int> iterations;       ///< --solver-iterations N; nullopt: LiftRequest's
  std::optional<double> residual;      ///< --solver-residual R, (N s)^2; nullopt: LiftRequest's
  std::optional<double> time_step_ms;  ///< --time-step MS; nullopt: LiftRequest's

  /// Adds the three options to `command`.
  void add_to(CLI::App* command);
  bool any() const { return iterations || residual || time_step_ms; }
  /// `request` with the options given set. Throws InputError naming the option
  /// ("--time-step: must be a step in ms from 0.05 to 10, got 0").
  LiftRequest applied_to(LiftRequest request) const;
};

/// {"solver_iterations", "solver_residual", "time_step"} of `request` (time_step in s).
nlohmann::json solver_json(const LiftRequest& request);

}  // namespace primgrasp::cli
