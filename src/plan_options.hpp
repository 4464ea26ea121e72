#pragma once
/// The planning flags that `plan`, `compare` and `batch` share, the PlanRequest they make, and
/// the settings a grasp database records for them.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>

#include "hand_option.hpp"

namespace primgrasp::cli {

struct PlanOptions {
  HandArgs hand;  ///< --hand, --package-path, --root-link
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
  /// --robust [N]: robust ranking on N perturbed models (16 without a number); nullopt: off.
  std::optional<int> robust;
  /// --pose-sigma MM,DEG: the perturbations' spread (with --robust); empty: 5 mm, 2 deg.
  std::string pose_sigma;
  /// --table-clearance MM: PlanRequest::table_clearance in mm; nullopt: its default (0).
  std::optional<double> table_clearance_mm;
};

/// Adds --hand (with --package-path, --root-link), --method, --top-k, --density, --mu,
/// --seed, --threads, --units, --all, --no-volume, --backoffs, --robust, --pose-sigma and
/// --table-clearance to `command`.
void add_planning_options(CLI::App* command, PlanOptions& options);

/// --table-clearance MM in metres (PlanRequest::table_clearance); throws InputError naming the
/// flag for a negative or non-finite length.
double table_clearance_from_mm(double mm);

/// The flags as a PlanRequest, checked by the API's validate(); every bad value is reported
/// with the flag's name.
PlanRequest plan_request(const PlanOptions& options);

/// What decides a plan's result, as JSON: every planning flag but --threads (results are the
/// same at any thread count), the hand's name and file hash, and the program's version. A
/// grasp database stores an input once per distinct settings.
nlohmann::json planning_settings(const PlanOptions& options, const HandModel& hand);

}  // namespace primgrasp::cli
