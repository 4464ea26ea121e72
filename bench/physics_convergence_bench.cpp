// Convergence of the physics check: the trial's executed grasps (tests/physics/data/
// trial_grasps.json) replayed at the default solver settings and at finer ones. A check that
// judges grasps must not change its outcome when the solver gets more iterations or a finer
// step. Prints, per grasp, the stage at each setting, and per setting the held count, the
// outcomes (stages) that differ from the first setting's (the default before, 20 iterations), and
// the CPU time of all checks.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <primgrasp/physics/check_grasp.hpp>

#include "support/trial_grasps.hpp"

namespace {

using primgrasp::LiftRequest;
using primgrasp::LiftResult;

const std::vector<primgrasp::testing::TrialGrasp>& grasps() {
  static const auto g = primgrasp::testing::trial_grasps();
  return g;
}

const primgrasp::HandModel& barrett() {
  static const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  return hand;
}

std::vector<LiftResult> replay(const LiftRequest& request) {
  return primgrasp::testing::replay_trial_grasps(grasps(), barrett(), request, 2);
}

LiftRequest setting(int iterations, double time_step, double residual) {
  LiftRequest r;
  r.solver_iterations = iterations;
  r.time_step = time_step;
  r.solver_residual = residual;
  return r;
}

/// The settings run so far, in order, by name ("20it/1000us").
std::vector<std::string>& order() {
  static std::vector<std::string> o;
  return o;
}

/// The outcomes of every setting run so far, by its name, for the table at the end.
std::map<std::string, std::vector<LiftResult>>& outcomes() {
  static std::map<std::string, std::vector<LiftResult>> o;
  return o;
}

/// Args: solver iterations, time step in microseconds, the solver residual as 10^-arg (N s)^2
/// (0: none, every iteration runs).
void BM_ReplayTrialGrasps(benchmark::State& state) {
  const double residual = state.range(2) == 0 ? 0.0 : std::pow(10.0, -double(state.range(2)));
  const LiftRequest request = setting(int(state.range(0)), double(state.range(1)) * 1e-6, residual);
  std::vector<LiftResult> results;
  for (auto _ : state) results = replay(request);
  // Compared with the first setting run (20 iterations at 1 ms, unless filtered).
  const std::vector<LiftResult>& reference =
      order().empty() ? results : outcomes()[order().front()];
  int held = 0, changed_held = 0, changed_stage = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    held += results[i].held;
    changed_held += results[i].held != reference[i].held;
    changed_stage += results[i].stage != reference[i].stage;
  }
  state.counters["grasps"] = double(results.size());
  state.counters["held"] = held;
  state.counters["held_changed"] = changed_held;
  state.counters["stage_changed"] = changed_stage;
  order().push_back(std::to_string(state.range(0)) + "it/" + std::to_string(state.range(1)) + "us" +
                    (residual > 0 ? "/r" + std::to_string(state.range(2)) : ""));
  outcomes()[order().back()] = results;
}
BENCHMARK(BM_ReplayTrialGrasps)
    ->Args({20, 1000, 0})   // the default before 40
    ->Args({40, 1000, 0})   // the default
    ->Args({40, 500, 0})    // the default at half the step
    ->Args({80, 1000, 0})   // the default's iterations doubled
    ->Args({80, 500, 0})    // both: the pair tests/physics/convergence_test.cpp compares
    ->Args({100, 1000, 9})  // iterations until the residual is below 1e-9 (N s)^2, at most 100
    ->Args({200, 500, 9})   // the same doubled
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kSecond);

void print_table() {
  std::printf("\n%-28s %-8s", "grasp", "main");
  for (const std::string& name : order()) std::printf(" %-12s", name.c_str());
  std::printf("\n");
  for (std::size_t i = 0; i < grasps().size(); ++i) {
    std::printf("%-28s %-8s", grasps()[i].label.c_str(), grasps()[i].stage_at_main.c_str());
    for (const std::string& name : order())
      std::printf(" %-7s %4.1f", primgrasp::lift_stage_name(outcomes()[name][i].stage).c_str(),
                  outcomes()[name][i].slip_m * 1e3);
    std::printf("\n");
  }
  std::printf("\nheld outcomes that differ between two settings (of %zu):\n%-14s", grasps().size(),
              "");
  for (const std::string& name : order()) std::printf(" %-12s", name.c_str());
  for (const std::string& a : order()) {
    std::printf("\n%-14s", a.c_str());
    for (const std::string& b : order()) {
      int changed = 0;
      for (std::size_t i = 0; i < grasps().size(); ++i)
        changed += outcomes()[a][i].held != outcomes()[b][i].held;
      std::printf(" %-12d", changed);
    }
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_table();
  return 0;
}
