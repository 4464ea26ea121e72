// What the observed-points obstacle (issue 22) costs: plan() of every object of a cloud, with
// the obstacle (the points each object's primitives do not explain and the other objects'
// points, as an octree FCL measures) and without it (the primitives and the table alone, as
// --no-cloud-obstacles), on one and on two threads. Clouds: the real stereo mug
// ($PRIMGRASP_DATA/real/table_scene_mug_stereo_textured.pcd, skipped without it) and the
// rendered two-object cloud examples/clouds/two_objects.pcd. Perception runs once, outside
// the timing. Target: the obstacle costs at most 30 % more.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/io/plan_input.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace {

const primgrasp::HandModel& barrett() {
  static const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  return hand;
}

/// A cloud perceived: its scene and its observed points.
struct PerceivedCloud {
  primgrasp::Scene scene;
  std::shared_ptr<const primgrasp::ObservedPoints> observed;
};

PerceivedCloud perceive(const std::filesystem::path& file) {
  primgrasp::PlanInput input =
      primgrasp::plan_input_from_cloud(primgrasp::perception::load_cloud(file), 1, 1);
  return {std::move(input.scene), input.observed};
}

void BM_PlanCloud(benchmark::State& state, const PerceivedCloud& cloud, bool obstacle,
                  int threads) {
  primgrasp::PlanRequest request;
  request.threads = threads;
  if (obstacle)
    request.observed = cloud.observed;
  else
    request.neighbours_as_obstacles = false;
  primgrasp::PlanResult result;
  for (auto _ : state) {
    result = primgrasp::plan(cloud.scene, barrett(), request);
    benchmark::DoNotOptimize(result);
  }
  std::size_t candidates = 0, force_closure = 0;
  for (const primgrasp::ObjectPlan& object : result.objects) {
    candidates += object.candidates;
    force_closure += object.force_closure;
  }
  state.counters["objects"] = static_cast<double>(result.objects.size());
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["force_closure"] = static_cast<double>(force_closure);
  state.counters["observed_points"] = static_cast<double>(cloud.observed->points.size());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::vector<std::pair<std::string, PerceivedCloud>> clouds;
  if (const char* data = std::getenv("PRIMGRASP_DATA"))
    clouds.emplace_back("real_mug", perceive(std::filesystem::path(data) / "real" /
                                             "table_scene_mug_stereo_textured.pcd"));
  else
    std::cerr << "PRIMGRASP_DATA is not set: the real mug cloud is not benchmarked\n";
  clouds.emplace_back("two_objects", perceive(std::filesystem::path(PRIMGRASP_BENCH_SOURCE_DIR) /
                                              "examples" / "clouds" / "two_objects.pcd"));
  for (const auto& [name, cloud] : clouds)
    for (const bool obstacle : {false, true})
      for (const int threads : {1, 2})
        benchmark::RegisterBenchmark(
            ("BM_PlanCloud/" + name + "/" + (obstacle ? "obstacle" : "no_obstacle") +
             "/threads:" + std::to_string(threads))
                .c_str(),
            BM_PlanCloud, cloud, obstacle, threads)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MinTime(2.0);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
