// Objects per second of `primgrasp batch` into a fresh grasp database: the nine YCB meshes of
// $PRIMGRASP_DATA/objects and the example scenes, at 1 and 2 threads. The program is run as a
// user runs it (a child process per batch), so the figure includes loading, hashing, planning
// and storing; one process start (~10 ms) is part of each iteration.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

void run_batch(benchmark::State& state, const fs::path& objects, int inputs) {
  const fs::path db = fs::temp_directory_path() / "primgrasp_batch_bench.sqlite";
  const std::string command = std::string("'") + PRIMGRASP_CLI + "' batch '" + objects.string() +
                              "' --quiet --db '" + db.string() + "' --threads " +
                              std::to_string(state.range(0)) + " >/dev/null";
  for (auto _ : state) {
    state.PauseTiming();
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db.string() + suffix);
    state.ResumeTiming();
    if (std::system(command.c_str()) != 0) {
      state.SkipWithError("primgrasp batch failed");
      return;
    }
  }
  state.SetItemsProcessed(state.iterations() * inputs);
}

void BM_BatchYcbMeshes(benchmark::State& state) {
  const char* data = std::getenv("PRIMGRASP_DATA");
  if (data == nullptr) {
    state.SkipWithError("PRIMGRASP_DATA is not set: the YCB meshes are third-party data");
    return;
  }
  run_batch(state, fs::path(data) / "objects", 9);
}
BENCHMARK(BM_BatchYcbMeshes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BatchExampleScenes(benchmark::State& state) {
  const fs::path list = fs::temp_directory_path() / "primgrasp_batch_bench_scenes.txt";
  int scenes = 0;
  {
    std::ofstream out(list);
    for (const auto& entry :
         fs::directory_iterator(fs::path(PRIMGRASP_BENCH_SOURCE_DIR) / "examples/scenes"))
      if (entry.path().extension() == ".json") out << entry.path().string() << '\n', ++scenes;
  }
  run_batch(state, list, scenes);
}
BENCHMARK(BM_BatchExampleScenes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
