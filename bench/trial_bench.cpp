// primgrasp trial's cost: one trial of one object (render, perception, plan both, two lift
// checks; with --verify the 15 checks of verified selection and a third execution) and the thesis's
// whole experiment, 9 objects x 3 trials on 2 threads (design.md section 8: under 30 s).
// Wall-clock; the physics caches each mesh's convex decomposition per process, so the first
// iteration of a mesh object pays for it.
#include <benchmark/benchmark.h>

#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/trial/run_trials.hpp>

namespace {

const primgrasp::Scene& thesis_objects() {
  static const primgrasp::Scene scene =
      primgrasp::load_scene(PRIMGRASP_BENCH_SOURCE_DIR "/examples/trials/thesis_objects.json");
  return scene;
}

/// One trial of the box (object 2): a primitive body, no convex decomposition.
void BM_TrialOfTheBox(benchmark::State& state) {
  const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  for (auto _ : state) {
    const primgrasp::trial::TrialRun run =
        primgrasp::trial::run_trial(thesis_objects(), 2, 0, hand);
    benchmark::DoNotOptimize(run.planner.held());
  }
}
BENCHMARK(BM_TrialOfTheBox)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The same trial with verified selection (the planner's top 5 grasps, 3 sampled errors each:
/// 15 lift checks on the perceived box) and the third execution it chooses: the cost of
/// --verify per trial, beside BM_TrialOfTheBox.
void BM_TrialOfTheBoxVerified(benchmark::State& state) {
  const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  primgrasp::trial::TrialRequest request;
  request.verify = primgrasp::VerifyRequest{};
  for (auto _ : state) {
    const primgrasp::trial::TrialRun run =
        primgrasp::trial::run_trial(thesis_objects(), 2, 0, hand, request);
    benchmark::DoNotOptimize(run.verified.held());
  }
}
BENCHMARK(BM_TrialOfTheBoxVerified)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ThesisExperimentTwoThreads(benchmark::State& state) {
  const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  primgrasp::trial::TrialRequest request;
  request.threads = 2;
  int held = 0;
  for (auto _ : state) {
    const primgrasp::trial::TrialResult result =
        primgrasp::trial::run_trials(thesis_objects(), hand, request);
    held = 0;
    for (const auto& object : result.objects) held += object.held_planner;
  }
  state.counters["planner_held"] = held;
}
BENCHMARK(BM_ThesisExperimentTwoThreads)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
