// The whole plan of one object (docs/design.md section 8): candidates at density 2, every one
// executed in the contact simulator and scored, ranked. Per example object (each object of
// examples/scenes/*.json planned alone, with its scene's table) and for GraspIt!'s mug
// ($PRIMGRASP_DATA/graspit_mug, skipped without it), on one and on two threads.
// Targets: under 20 ms per example object and under 17 ms for the mug on one thread
// (GraspIt! takes 16.8 s for the mug on this kind of machine, scoring epsilon alone, as
// BM_PlanEpsilonOnly does). BM_PlanWithoutBackoffs shows what GraspIt!'s back-offs (docs/design.md
// section 5: up to 20 re-closings of a grasp without force closure) cost: BM_PlanEpsilonOnly's
// plan with every candidate closed once; BM_PlanWithVolumeWithoutBackoffs the same with the
// volume, as BM_Plan. BM_PlanRobust16 is BM_Plan with robust ranking on 16 perturbed models
// (--robust 16: 5 mm, 2 deg; PlanRequest::robustness): target at most 3x BM_Plan's time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace {

const primgrasp::HandModel& barrett() {
  static const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  return hand;
}

void BM_Plan(benchmark::State& state, const primgrasp::Scene& scene, int threads, bool volume,
             int max_backoffs, int robust_samples = 0) {
  primgrasp::PlanRequest request;
  request.robustness.enabled = robust_samples > 0;
  if (robust_samples > 0) request.robustness.samples = robust_samples;
  request.threads = threads;
  request.grasp.compute_volume = volume;  // false: epsilon alone (no qhull hull volume)
  request.grasp.max_backoffs = max_backoffs;
  primgrasp::PlanResult result;
  for (auto _ : state) {
    result = primgrasp::plan(scene, barrett(), request);
    benchmark::DoNotOptimize(result);
  }
  const primgrasp::ObjectPlan& object = result.objects.front();
  state.counters["candidates"] = static_cast<double>(object.candidates);
  state.counters["closings"] = static_cast<double>(object.closings);
  state.counters["force_closure"] = static_cast<double>(object.force_closure);
  state.counters["best_epsilon"] =
      object.grasps.empty() ? 0.0 : object.grasps.front().quality.epsilon;
  state.counters["executions_per_s"] = benchmark::Counter(
      static_cast<double>(object.candidates), benchmark::Counter::kIsIterationInvariantRate);
  if (!object.grasps.empty() && object.grasps.front().robustness) {
    state.counters["best_p_force_closure"] = object.grasps.front().robustness->p_force_closure;
    state.counters["best_epsilon_q25"] = object.grasps.front().robustness->epsilon_q25;
  }
}

/// Each object of a scene as a scene of its own (the same frame and table).
std::vector<std::pair<std::string, primgrasp::Scene>> single_object_scenes(
    const std::filesystem::path& file) {
  const primgrasp::Scene scene = primgrasp::load_scene(file);
  std::vector<std::pair<std::string, primgrasp::Scene>> out;
  for (const primgrasp::Object& object : scene.objects) {
    primgrasp::Scene single = scene;
    single.objects = {object};
    out.emplace_back(file.stem().string() + "/" + object.name, single);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int kBackoffs = primgrasp::GraspRequest{}.max_backoffs;  // the default: GraspIt!'s 20
  std::vector<std::pair<std::string, primgrasp::Scene>> scenes;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(PRIMGRASP_BENCH_SOURCE_DIR) / "examples" / "scenes"))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& file : files)
    for (auto& s : single_object_scenes(file)) scenes.push_back(std::move(s));
  if (const char* data = std::getenv("PRIMGRASP_DATA")) {
    const std::filesystem::path mug =
        std::filesystem::path(data) / "graspit_mug" / "mug_scene.json";
    if (std::filesystem::exists(mug))
      scenes.emplace_back("graspit_mug", primgrasp::load_scene(mug));
  } else {
    std::cerr << "PRIMGRASP_DATA is not set: GraspIt!'s mug is not benchmarked\n";
  }
  for (const auto& [name, scene] : scenes) {
    for (int threads : {1, 2}) {
      benchmark::RegisterBenchmark(
          ("BM_Plan/" + name + "/threads:" + std::to_string(threads)).c_str(), BM_Plan, scene,
          threads, true, kBackoffs, 0)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(
          ("BM_PlanRobust16/" + name + "/threads:" + std::to_string(threads)).c_str(), BM_Plan,
          scene, threads, true, kBackoffs, 16)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
    benchmark::RegisterBenchmark(("BM_PlanEpsilonOnly/" + name + "/threads:1").c_str(), BM_Plan,
                                 scene, 1, false, kBackoffs, 0)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    // What GraspIt!'s back-offs cost: the same without any (each candidate closes once).
    benchmark::RegisterBenchmark(("BM_PlanWithoutBackoffs/" + name + "/threads:1").c_str(), BM_Plan,
                                 scene, 1, false, 0, 0)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(
        ("BM_PlanWithVolumeWithoutBackoffs/" + name + "/threads:1").c_str(), BM_Plan, scene, 1,
        true, 0, 0)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
