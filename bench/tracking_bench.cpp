// Time of one view update of the particle filter (docs/design.md 3.7) on a 640 x 480 cloud: the
// bottle-and-ball scene of the tracking tests, 500 particles per group (2 groups: the
// bottle's cylinder and the ball), the view after the first one (motion model, normals near
// the particles, sensor model, normalisation, resampling), without and with the RANSAC for
// new objects.
#include <benchmark/benchmark.h>

#include <primgrasp/perception/primitive_tracker.hpp>

#include "support/tracking_scenes.hpp"

namespace {

using namespace primgrasp;
using namespace primgrasp::perception;

const std::vector<View>& vga_views() {
  static const std::vector<View> views = [] {
    testing::SequenceOptions options;
    options.views = 6;
    options.scale = 1.0;  // 640 x 480
    return testing::render_sequence(testing::bottle_and_ball(), options);
  }();
  return views;
}

void update_after_first_view(benchmark::State& state, bool detect) {
  const auto& views = vga_views();
  TrackerRequest request;
  request.particles_per_group = 500;
  request.threads = static_cast<int>(state.range(0));
  request.detect_every = detect ? 1 : 0;
  PrimitiveTracker first(request);
  first.update(views[0].cloud, views[0].T_world_camera);
  std::size_t groups = 0;
  for (const auto& object : first.estimates()) groups += object.primitives.size();
  TrackerTimes sum;
  for (auto _ : state) {
    state.PauseTiming();
    PrimitiveTracker tracker = first;
    state.ResumeTiming();
    tracker.update(views[1].cloud, views[1].T_world_camera);
    const auto& t = tracker.last_times();
    sum.detection += t.detection;
    sum.normals += t.normals;
    sum.sensor_model += t.sensor_model;
    sum.resampling += t.resampling;
    sum.near_points = t.near_points;
    benchmark::DoNotOptimize(tracker.estimates());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(views[1].cloud.size());
  state.counters["particles"] = static_cast<double>(groups * 500);
  state.counters["detection_ms"] = sum.detection / n;
  state.counters["normals_ms"] = sum.normals / n;
  state.counters["sensor_model_ms"] = sum.sensor_model / n;
  state.counters["resampling_ms"] = sum.resampling / n;
  state.counters["near_points"] = sum.near_points;
}

void BM_TrackerUpdateVga(benchmark::State& state) { update_after_first_view(state, false); }
void BM_TrackerUpdateVgaWithRansac(benchmark::State& state) {
  update_after_first_view(state, true);
}

BENCHMARK(BM_TrackerUpdateVga)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TrackerUpdateVgaWithRansac)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
