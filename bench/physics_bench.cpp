// One lift-and-shake check (physics/check_grasp) of the planner's best grasp, single thread:
// the example can (examples/scenes/can.json) and GraspIt!'s mug ($PRIMGRASP_DATA/graspit_mug,
// a mesh body through its HACD decomposition, skipped without the data). Target: under 100 ms
// per check (design.md section 8: about 7-8 s of simulated time at 1 kHz).
// Also: the epsilon-band table (bench/physics_epsilon_bands), how often a force-closure grasp
// of the example scenes is held in physics.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/physics/settle_scene.hpp>
#include <primgrasp/planner/plan.hpp>

namespace {

struct Case {
  primgrasp::Scene scene;
  primgrasp::PlannedGrasp grasp;
};

const primgrasp::HandModel& barrett() {
  static const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  return hand;
}

Case planned_case(const std::filesystem::path& file) {
  Case c;
  c.scene = primgrasp::load_scene(file);
  c.grasp = primgrasp::plan(c.scene, barrett()).objects.at(0).grasps.at(0);
  return c;
}

void run_check(benchmark::State& state, const Case& c) {
  primgrasp::LiftResult result;
  for (auto _ : state) {
    result = primgrasp::check_grasp(c.scene, barrett(), c.grasp);
    benchmark::DoNotOptimize(result);
  }
  state.counters["held"] = result.held ? 1 : 0;
  state.counters["simulated_s"] = result.simulated_time;
  state.counters["steps_per_s"] = benchmark::Counter(
      result.simulated_time / 1e-3 * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_CheckGraspCan(benchmark::State& state) {
  static const Case c = planned_case(std::filesystem::path(PRIMGRASP_BENCH_SOURCE_DIR) /
                                     "examples" / "scenes" / "can.json");
  run_check(state, c);
}
BENCHMARK(BM_CheckGraspCan)->Unit(benchmark::kMillisecond);

void BM_CheckGraspGraspItMug(benchmark::State& state) {
  const char* data = std::getenv("PRIMGRASP_DATA");
  const std::filesystem::path mug =
      data ? std::filesystem::path(data) / "graspit_mug" / "mug_scene.json"
           : std::filesystem::path();
  if (!data || !std::filesystem::exists(mug)) {
    state.SkipWithError("PRIMGRASP_DATA is not set: GraspIt!'s mug is not benchmarked");
    return;
  }
  static const Case c = planned_case(mug);
  // The first check decomposes the mesh (HACD, cached for the process): not timed.
  static const bool warm = (primgrasp::check_grasp(c.scene, barrett(), c.grasp), true);
  (void)warm;
  run_check(state, c);
}
BENCHMARK(BM_CheckGraspGraspItMug)->Unit(benchmark::kMillisecond);

/// The trial's settle (run_trials: each true object alone on the table), one object of
/// examples/trials/thesis_objects.json per argument, single thread. A mesh body's first settle
/// decomposes its mesh (HACD, cached for the process): the first iteration pays it.
void BM_SettleThesisObject(benchmark::State& state) {
  static const primgrasp::Scene truth =
      primgrasp::load_scene(std::filesystem::path(PRIMGRASP_BENCH_SOURCE_DIR) / "examples" /
                            "trials" / "thesis_objects.json");
  const std::size_t index = std::size_t(state.range(0));
  primgrasp::Scene alone;
  alone.frame = truth.frame;
  alone.table = truth.table;
  alone.objects = {truth.objects.at(index)};
  primgrasp::SettleResult result;
  for (auto _ : state) {
    result = primgrasp::settle_scene(alone);
    benchmark::DoNotOptimize(result);
  }
  state.SetLabel(truth.objects[index].name);
  state.counters["settle_s"] = result.objects.front().settle_time;
  state.counters["at_rest"] = result.objects.front().at_rest ? 1 : 0;
}
BENCHMARK(BM_SettleThesisObject)->DenseRange(0, 8)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
