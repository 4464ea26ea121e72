// Speed of the objects module: tessellation, mass properties, mesh loading.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <primgrasp/objects/mass_properties.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/tessellate.hpp>

namespace {

using namespace primgrasp;

const Sphere kSphere{{0, 0, 0.11}, 0.11};                         // the soccer ball
const Cylinder kCylinder{{0, 0, 0.075}, {0, 0, 1}, 0.035, 0.15};  // the bottle's body

void BM_TessellateSphere(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(tessellate(kSphere));
  state.counters["triangles"] = static_cast<double>(tessellate(kSphere).triangles.size());
}
BENCHMARK(BM_TessellateSphere)->Unit(benchmark::kMicrosecond);

void BM_TessellateCylinder(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(tessellate(kCylinder));
  state.counters["triangles"] = static_cast<double>(tessellate(kCylinder).triangles.size());
}
BENCHMARK(BM_TessellateCylinder)->Unit(benchmark::kMicrosecond);

void BM_MeshMassPropertiesSphere(benchmark::State& state) {
  const TriangleMesh mesh = tessellate(kSphere);
  for (auto _ : state) benchmark::DoNotOptimize(mass_properties(mesh));
}
BENCHMARK(BM_MeshMassPropertiesSphere)->Unit(benchmark::kMicrosecond);

void BM_MeshMassPropertiesCylinder(benchmark::State& state) {
  const TriangleMesh mesh = tessellate(kCylinder);
  for (auto _ : state) benchmark::DoNotOptimize(mass_properties(mesh));
}
BENCHMARK(BM_MeshMassPropertiesCylinder)->Unit(benchmark::kMicrosecond);

// Overlapping primitives: the overlap is integrated on a grid.
void BM_ObjectMassPropertiesBottle(benchmark::State& state) {
  Object bottle;
  bottle.primitives = {kCylinder, Sphere{{0, 0, 0.17}, 0.03}};
  for (auto _ : state) benchmark::DoNotOptimize(mass_properties(bottle));
}
BENCHMARK(BM_ObjectMassPropertiesBottle)->Unit(benchmark::kMillisecond);

void BM_ObjectMassPropertiesCuddlyToy(benchmark::State& state) {
  Object toy;
  toy.primitives = {Cone{{0, 0, 0.14}, {0, 0, -1}, 0.4, 0.03, 0.11}, Sphere{{0, 0, 0.15}, 0.045}};
  for (auto _ : state) benchmark::DoNotOptimize(mass_properties(toy));
}
BENCHMARK(BM_ObjectMassPropertiesCuddlyToy)->Unit(benchmark::kMillisecond);

void BM_LoadMesh(benchmark::State& state, const char* format, const char* extension) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("primgrasp_bench_" + std::to_string(getpid()) + extension);
  save_mesh(tessellate(kSphere), file, format);
  for (auto _ : state) benchmark::DoNotOptimize(load_mesh(file));
  std::filesystem::remove(file);
}
BENCHMARK_CAPTURE(BM_LoadMesh, stl_binary, "stlb", ".stl")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadMesh, ply_ascii, "ply", ".ply")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadMesh, obj, "obj", ".obj")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
