// Planning with the hands as their makers publish them beside the Barrett: the example can
// (examples/scenes/can.json) and GraspIt!'s mug ($PRIMGRASP_DATA/graspit_mug), each planned
// with the Barrett, the bundled parallel-jaw gripper, the Franka Panda hand (mesh palm, four
// boxes per finger; the gripper and the Panda are two-jaw: antipodal candidates and pad
// patches) and the Allegro hand (16 DOFs), one thread, default request. Also the load of each
// vendor hand (URDF parse, package:// resolution, STL read through assimp). Skips the vendor hands
// without PRIMGRASP_DATA.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

void BM_PlanWithHand(benchmark::State& state, const primgrasp::Scene& scene,
                     const primgrasp::HandModel& hand) {
  primgrasp::PlanRequest request;
  request.threads = 1;
  primgrasp::PlanResult result;
  for (auto _ : state) {
    result = primgrasp::plan(scene, hand, request);
    benchmark::DoNotOptimize(result);
  }
  const primgrasp::ObjectPlan& object = result.objects.front();
  state.counters["candidates"] = static_cast<double>(object.candidates);
  state.counters["force_closure"] = static_cast<double>(object.force_closure);
  state.counters["best_epsilon"] =
      object.grasps.empty() ? 0.0 : object.grasps.front().quality.epsilon;
}

void BM_LoadHand(benchmark::State& state, const std::string& name,
                 const primgrasp::HandLoadOptions& options) {
  for (auto _ : state) benchmark::DoNotOptimize(primgrasp::HandModel::find(name, options));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::pair<std::string, primgrasp::Scene>> scenes;
  scenes.emplace_back("can", primgrasp::load_scene(fs::path(PRIMGRASP_BENCH_SOURCE_DIR) /
                                                   "examples/scenes/can.json"));
  // Hands are immutable and shared: the registered benchmarks keep them alive here.
  static std::vector<std::pair<std::string, primgrasp::HandModel>> hands;
  hands.emplace_back("barrett", primgrasp::HandModel::barrett());
  hands.emplace_back("gripper", primgrasp::HandModel::find("gripper"));  // two-jaw, bundled
  const char* data = std::getenv("PRIMGRASP_DATA");
  primgrasp::HandLoadOptions options;
  if (data != nullptr) {
    options.package_path = {fs::path(data) / "hands"};
    hands.emplace_back("panda", primgrasp::HandModel::find("panda", options));
    hands.emplace_back("allegro", primgrasp::HandModel::find("allegro", options));
    const fs::path mug = fs::path(data) / "graspit_mug" / "mug_scene.json";
    if (fs::exists(mug)) scenes.emplace_back("graspit_mug", primgrasp::load_scene(mug));
    for (const char* name : {"panda", "allegro"})
      benchmark::RegisterBenchmark((std::string("BM_LoadHand/") + name).c_str(), BM_LoadHand,
                                   std::string(name), options)
          ->Unit(benchmark::kMillisecond);
  } else {
    std::cerr << "PRIMGRASP_DATA is not set: only the Barrett is benchmarked\n";
  }
  for (const auto& [scene_name, scene] : scenes)
    for (const auto& [hand_name, hand] : hands)
      benchmark::RegisterBenchmark(("BM_PlanWithHand/" + scene_name + "/" + hand_name).c_str(),
                                   BM_PlanWithHand, scene, hand)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
