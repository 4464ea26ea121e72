// The virtual depth camera: a 640x480 view of the bottle scene (examples/scenes/bottle.json),
// noise on, whole render() (tessellation + BVH build + 307,200 ray casts), 1 and 2 threads.
#include <benchmark/benchmark.h>

#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/objects/scene.hpp>

namespace {

void BM_RenderBottleVga(benchmark::State& state) {
  const primgrasp::Scene scene =
      primgrasp::load_scene(PRIMGRASP_BENCH_SOURCE_DIR "/examples/scenes/bottle.json");
  primgrasp::RenderRequest request;
  request.T_scene_camera = primgrasp::look_at({0.6, -0.6, 0.5}, {0, 0, 0.1});
  request.threads = static_cast<int>(state.range(0));
  std::size_t points = 0;
  for (auto _ : state) {
    const primgrasp::RenderedCloud rendered = primgrasp::render(scene, request);
    points = rendered.cloud.size();
    benchmark::DoNotOptimize(rendered.cloud.points.data());
  }
  state.counters["rays/s"] =
      benchmark::Counter(double(points) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderBottleVga)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The fixed cost of a render without its rays: checks, tessellation, BVH build (one pixel).
void BM_RenderBottleSetup(benchmark::State& state) {
  const primgrasp::Scene scene =
      primgrasp::load_scene(PRIMGRASP_BENCH_SOURCE_DIR "/examples/scenes/bottle.json");
  primgrasp::RenderRequest request;
  request.T_scene_camera = primgrasp::look_at({0.6, -0.6, 0.5}, {0, 0, 0.1});
  request.intrinsics.width = request.intrinsics.height = 1;
  request.threads = 1;
  for (auto _ : state) {
    const primgrasp::RenderedCloud rendered = primgrasp::render(scene, request);
    benchmark::DoNotOptimize(rendered.cloud.points.data());
  }
}
BENCHMARK(BM_RenderBottleSetup)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
