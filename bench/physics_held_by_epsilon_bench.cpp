// How far the analytic score can be trusted (issue 16): every returned grasp of the example
// scenes (examples/scenes/*.json, Barrett, default plan: force-closure grasps only, top 10 per
// object) checked in physics, and the share held per epsilon band. One iteration; the table
// goes to stdout, the time is that of all the checks on `threads` workers (the argument).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/planner/plan.hpp>
#include <vector>

namespace {

struct Band {
  const char* name;
  double lower, upper;
  int grasps = 0, held = 0;
};

void BM_HeldByEpsilonBand(benchmark::State& state) {
  const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(
           std::filesystem::path(PRIMGRASP_BENCH_SOURCE_DIR) / "examples" / "scenes"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::array<Band, 4> bands{{{"< 0.05", 0.0, 0.05},
                             {"0.05-0.1", 0.05, 0.1},
                             {"0.1-0.2", 0.1, 0.2},
                             {">= 0.2", 0.2, 1e9}}};
  for (auto _ : state) {
    for (Band& b : bands) b.grasps = b.held = 0;
    for (const auto& file : files) {
      const primgrasp::Scene scene = primgrasp::load_scene(file);
      const primgrasp::PlanResult plan = primgrasp::plan(scene, hand);
      for (std::size_t o = 0; o < plan.objects.size(); ++o) {
        primgrasp::LiftRequest request;
        request.object = o;
        const auto& grasps = plan.objects[o].grasps;
        const auto lifts =
            primgrasp::check_grasps(scene, hand, grasps, request, int(state.range(0)));
        int held = 0;
        for (std::size_t g = 0; g < grasps.size(); ++g) {
          held += lifts[g].held;
          for (Band& b : bands)
            if (grasps[g].quality.force_closure && grasps[g].quality.epsilon >= b.lower &&
                grasps[g].quality.epsilon < b.upper) {
              ++b.grasps;
              b.held += lifts[g].held;
            }
        }
        std::printf("%-22s %2d of %2zu held (best grasp: %s)\n", file.filename().string().c_str(),
                    held, grasps.size(),
                    grasps.empty() ? "none" : primgrasp::lift_stage_name(lifts[0].stage).c_str());
      }
    }
  }
  std::printf("\n%-10s %7s %5s %6s\n", "epsilon", "grasps", "held", "share");
  int all = 0, all_held = 0;
  for (const Band& b : bands) {
    std::printf("%-10s %7d %5d %5.0f%%\n", b.name, b.grasps, b.held,
                b.grasps ? 100.0 * b.held / b.grasps : 0.0);
    all += b.grasps;
    all_held += b.held;
    state.counters[std::string("held_") + b.name] = b.grasps ? double(b.held) / b.grasps : 0.0;
  }
  std::printf("%-10s %7d %5d %5.0f%%\n", "all", all, all_held, all ? 100.0 * all_held / all : 0.0);
}
BENCHMARK(BM_HeldByEpsilonBand)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
