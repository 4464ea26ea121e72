// Speed of the objects module: tessellation, mass properties (exact and integrated), mesh
// loading.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <primgrasp/objects/coaxial_union.hpp>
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

// Overlapping primitives: mass_properties(object) takes the exact coaxial path for these; the
// overlap integrator (the general path, and the one before) for comparison.
Object object_of(std::vector<Primitive> primitives) {
  Object o;
  o.primitives = std::move(primitives);
  return o;
}

const Object kBottle = object_of({kCylinder, Sphere{{0, 0, 0.17}, 0.03}});
const Object kCuddlyToy =
    object_of({Cone{{0, 0, 0.14}, {0, 0, -1}, 0.4, 0.03, 0.11}, Sphere{{0, 0, 0.15}, 0.045}});
const Object kCremeTube = object_of({Cylinder{{0, 0, 0.02}, {1, 0, 0}, 0.02, 0.12},
                                     Cone{{0.1, 0, 0.02}, {-1, 0, 0}, 0.4636, 0.02, 0.02}});
// Not coaxial: a box through a ball, integrated either way.
const Object kBoxThroughBall =
    object_of({Sphere{{0, 0, 0}, 0.05}, Box{{0.05, 0, 0}, {0.06, 0.02, 0.02}, {1, 0, 0, 0}}});

void BM_ObjectMassProperties(benchmark::State& state, const Object* object) {
  for (auto _ : state) benchmark::DoNotOptimize(mass_properties(*object));
}
BENCHMARK_CAPTURE(BM_ObjectMassProperties, bottle, &kBottle)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ObjectMassProperties, cuddly_toy, &kCuddlyToy)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ObjectMassProperties, creme_tube, &kCremeTube)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ObjectMassProperties, box_through_ball, &kBoxThroughBall)
    ->Unit(benchmark::kMicrosecond);

void BM_ObjectMassPropertiesIntegrated(benchmark::State& state, const Object* object) {
  for (auto _ : state) benchmark::DoNotOptimize(mass_properties_by_overlap_integration(*object));
}
BENCHMARK_CAPTURE(BM_ObjectMassPropertiesIntegrated, bottle, &kBottle)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ObjectMassPropertiesIntegrated, cuddly_toy, &kCuddlyToy)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ObjectMassPropertiesIntegrated, creme_tube, &kCremeTube)
    ->Unit(benchmark::kMicrosecond);

void BM_CoaxialUnionMoments(benchmark::State& state, const Object* object) {
  for (auto _ : state) benchmark::DoNotOptimize(coaxial_union_moments(object->primitives));
}
BENCHMARK_CAPTURE(BM_CoaxialUnionMoments, bottle, &kBottle)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CoaxialUnionMoments, cuddly_toy, &kCuddlyToy)->Unit(benchmark::kMicrosecond);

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
