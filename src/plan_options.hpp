#pragma once
/// The planning flags that `plan`, `compare` and `batch` share, the PlanRequest they make, the
/// hand they name, and the settings a grasp database records for them.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>

namespace primgrasp::cli {

struct PlanOptions {
  std::string hand;  ///< description or URDF; empty = the Barrett hand
  std::string method = "planner";
  int top_k = 10;
  int density = 2;
  std::optional<double> mu;
  unsigned long long seed = 1;
  int threads = 1;
  std::string units = "m";
  bool all = false;
  bool no_volume = false;       ///< epsilon only: no hull volume (about a millisecond per grasp)
  std::optional<int> backoffs;  ///< re-closings without force closure; nullopt: GraspIt!'s 20
};

/// Adds --hand --method --top-k --density --mu --seed --threads --units --all --no-volume
/// --backoffs to `command`, bound to `options`.
void add_planning_options(CLI::App* command, PlanOptions& options);

/// The flags as a PlanRequest; every bad value is reported with the flag's name (InputError).
PlanRequest plan_request(const PlanOptions& options);

/// The hand the flags name (the Barrett hand by default).
HandModel load_hand(const PlanOptions& options);

/// What decides a plan's result, as JSON: every planning flag but --threads (results are the
/// same at any thread count), the hand's name and the program's version. A grasp database
/// stores an object once per distinct settings.
nlohmann::json planning_settings(const PlanOptions& options, const HandModel& hand);

}  // namespace primgrasp::cli
