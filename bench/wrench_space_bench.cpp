// Grasp wrench space: the 6-D hull of 3-6 contacts with 8-edge cones, as a Barrett grasp on
// an upright cylinder (r 35 mm, h 150 mm) makes them. GraspIt! spends 11.9 ms per hull on
// this kind of machine. BM_HullOnly: the hull with volume as by default (the expanding
// polytope grown to the whole hull); BM_HullVolumePolytope / BM_HullVolumeQhull: the same
// by each method (qhull: fast options, default fallback); BM_HullDefaultOptions: qhull's
// merged 6-D defaults only; BM_EpsilonWithoutVolume: the same
// epsilon from the expanding polytope; BM_OriginOutsideCheck: the certain no-force-closure
// test alone; BM_ForceClosureOnly: the force-closure decision alone (compute_epsilon = false);
// BM_ContactWrenches: building the wrenches alone.
//
// BM_Real*/<object>: the same on real contact sets, every grasp plan() keeps for an example
// object (examples/scenes/*.json, each object alone; GraspIt!'s mug from $PRIMGRASP_DATA
// when set), force closure or not: time per grasp (the whole set per iteration / its size).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <primgrasp/planner/plan.hpp>
#include <primgrasp/planner/wrench_space.hpp>
#include <string>
#include <utility>
#include <vector>

namespace {

using primgrasp::Contact;

Contact on_cylinder(double azimuth_deg, double z) {
  const double a = azimuth_deg * M_PI / 180.0;
  Contact contact;
  contact.normal = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  contact.position = 0.035 * contact.normal + Eigen::Vector3d(0.0, 0.0, z);
  contact.mu = 0.4;
  return contact;
}

/// Thumb at 180 deg, fingertips at +-60 deg and heights +-20 mm (3 contacts); plus the palm
/// side at 90 deg (4); plus one (5) or two (6) inner links.
std::vector<Contact> cylinder_contacts(int count) {
  const std::vector<Contact> all = {on_cylinder(180.0, 0.0),   on_cylinder(60.0, 0.02),
                                    on_cylinder(-60.0, -0.02), on_cylinder(90.0, 0.0),
                                    on_cylinder(120.0, 0.01),  on_cylinder(-120.0, -0.01)};
  return std::vector<Contact>(all.begin(), all.begin() + count);
}

primgrasp::WrenchSpaceRequest cylinder_request() {
  primgrasp::WrenchSpaceRequest request;
  request.max_radius = std::hypot(0.035, 0.075);  // centre to the cap rim
  return request;
}

/// grasp_quality() on range(0) cylinder contacts, with or without the hull volume.
void run_grasp_quality(benchmark::State& state, bool compute_volume, bool compute_epsilon = true) {
  const std::vector<Contact> contacts = cylinder_contacts(static_cast<int>(state.range(0)));
  primgrasp::WrenchSpaceRequest request = cylinder_request();
  request.compute_volume = compute_volume;
  request.compute_epsilon = compute_epsilon;
  primgrasp::GraspQuality quality;
  for (auto _ : state) {
    quality = primgrasp::grasp_quality(contacts, request);
    benchmark::DoNotOptimize(quality);
  }
  state.counters["epsilon"] = quality.epsilon;
  state.counters["force_closure"] = quality.force_closure;
}

void BM_GraspQuality(benchmark::State& state) { run_grasp_quality(state, true); }
BENCHMARK(BM_GraspQuality)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMillisecond);

/// wrench_hull_quality() with the volume by `method` (qhull: fast options, fallback).
void run_hull_volume(benchmark::State& state, primgrasp::HullVolumeMethod method) {
  const Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches = primgrasp::contact_wrenches(
      cylinder_contacts(static_cast<int>(state.range(0))), cylinder_request());
  primgrasp::WrenchSpaceRequest request;
  request.volume_method = method;
  primgrasp::GraspQuality quality;
  for (auto _ : state) {
    quality = primgrasp::wrench_hull_quality(wrenches, request);
    benchmark::DoNotOptimize(quality);
  }
  state.counters["volume"] = quality.volume;
  state.counters["epsilon"] = quality.epsilon;
}

void BM_HullOnly(benchmark::State& state) {
  run_hull_volume(state, primgrasp::WrenchSpaceRequest{}.volume_method);  // the default
}
BENCHMARK(BM_HullOnly)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_HullVolumePolytope(benchmark::State& state) {
  run_hull_volume(state, primgrasp::HullVolumeMethod::polytope);
}
BENCHMARK(BM_HullVolumePolytope)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMicrosecond);

void BM_HullVolumeQhull(benchmark::State& state) {
  run_hull_volume(state, primgrasp::HullVolumeMethod::qhull);
}
BENCHMARK(BM_HullVolumeQhull)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMicrosecond);

void BM_HullDefaultOptions(benchmark::State& state) {
  const Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches = primgrasp::contact_wrenches(
      cylinder_contacts(static_cast<int>(state.range(0))), cylinder_request());
  primgrasp::WrenchSpaceRequest request;
  request.volume_method = primgrasp::HullVolumeMethod::qhull;
  request.fast_qhull = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(primgrasp::wrench_hull_quality(wrenches, request));
  }
}
BENCHMARK(BM_HullDefaultOptions)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_ContactWrenches(benchmark::State& state) {
  const std::vector<Contact> contacts = cylinder_contacts(static_cast<int>(state.range(0)));
  const primgrasp::WrenchSpaceRequest request = cylinder_request();
  for (auto _ : state) {
    benchmark::DoNotOptimize(primgrasp::contact_wrenches(contacts, request));
  }
}
BENCHMARK(BM_ContactWrenches)->Arg(3)->Arg(6)->Unit(benchmark::kMicrosecond);

void BM_OriginOutsideCheck(benchmark::State& state) {
  const std::vector<Contact> contacts = cylinder_contacts(static_cast<int>(state.range(0)));
  const primgrasp::WrenchSpaceRequest request = cylinder_request();
  bool outside = false;
  for (auto _ : state) {
    outside = primgrasp::origin_outside_wrench_hull(contacts, request);
    benchmark::DoNotOptimize(outside);
  }
  state.counters["outside"] = outside;
}
BENCHMARK(BM_OriginOutsideCheck)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMicrosecond);

void BM_EpsilonWithoutVolume(benchmark::State& state) { run_grasp_quality(state, false); }
BENCHMARK(BM_EpsilonWithoutVolume)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMicrosecond);

void BM_ForceClosureOnly(benchmark::State& state) { run_grasp_quality(state, false, false); }
BENCHMARK(BM_ForceClosureOnly)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMicrosecond);

/// One real grasp: its contacts and the quality request plan() scores them with.
struct RealGrasp {
  std::vector<Contact> contacts;
  primgrasp::WrenchSpaceRequest request;
};

/// Every grasp plan() keeps (all of them, with or without force closure) of the first object
/// of `scene`, planned alone at density 2.
std::vector<RealGrasp> real_grasps(const primgrasp::Scene& scene) {
  primgrasp::PlanRequest request;
  request.top_k = 100000;
  request.include_without_force_closure = true;
  request.grasp.compute_volume = false;
  static const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  const primgrasp::PlanResult result = primgrasp::plan(scene, hand, request);
  primgrasp::Object object = scene.objects.front();
  const primgrasp::GraspObject grasp_object(object);
  std::vector<RealGrasp> out;
  for (const primgrasp::PlannedGrasp& grasp : result.objects.front().grasps) {
    RealGrasp real;
    real.contacts = grasp.contacts;
    real.request.cone_edges = request.grasp.cone_edges;
    real.request.center_of_mass = grasp_object.mass_properties().center_of_mass;
    real.request.max_radius = grasp_object.mass_properties().max_radius;
    out.push_back(std::move(real));
  }
  return out;
}

/// `quality` on every grasp of the set, per grasp.
template <typename Quality>
void run_real(benchmark::State& state, const std::vector<RealGrasp>& grasps, Quality quality) {
  double epsilon = 0.0;
  double volume = 0.0;
  for (auto _ : state) {
    epsilon = volume = 0.0;
    for (const RealGrasp& grasp : grasps) {
      const primgrasp::GraspQuality q = quality(grasp);
      epsilon += q.epsilon;
      volume += q.volume;
    }
    benchmark::DoNotOptimize(epsilon);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grasps.size()));
  state.counters["per_grasp_us"] = benchmark::Counter(
      static_cast<double>(grasps.size()) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["grasps"] = static_cast<double>(grasps.size());
  state.counters["sum_epsilon"] = epsilon;
  state.counters["sum_volume"] = volume;
}

void register_real(const std::string& name, const primgrasp::Scene& scene) {
  static std::map<std::string, std::vector<RealGrasp>> sets;
  std::vector<RealGrasp>& grasps = sets[name] = real_grasps(scene);
  std::map<std::size_t, int> histogram;
  for (const RealGrasp& grasp : grasps) ++histogram[grasp.contacts.size()];
  std::cerr << name << ": " << grasps.size() << " grasps; contacts:";
  for (const auto& [contacts, count] : histogram) std::cerr << " " << contacts << "x" << count;
  std::cerr << "\n";
  benchmark::RegisterBenchmark(("BM_RealEpsilon/" + name).c_str(), [&grasps](
                                                                       benchmark::State& state) {
    run_real(state, grasps, [](const RealGrasp& g) {
      primgrasp::WrenchSpaceRequest r = g.request;
      r.compute_volume = false;
      return primgrasp::grasp_quality(g.contacts, r);
    });
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_RealVolume/" + name).c_str(), [&grasps](
                                                                      benchmark::State& state) {
    run_real(state, grasps,
             [](const RealGrasp& g) { return primgrasp::grasp_quality(g.contacts, g.request); });
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_RealVolumeQhull/" + name).c_str(),
                               [&grasps](benchmark::State& state) {
                                 run_real(state, grasps, [](const RealGrasp& g) {
                                   primgrasp::WrenchSpaceRequest r = g.request;
                                   r.volume_method = primgrasp::HullVolumeMethod::qhull;
                                   return primgrasp::grasp_quality(g.contacts, r);
                                 });
                               })
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path scenes =
      std::filesystem::path(PRIMGRASP_BENCH_SOURCE_DIR) / "examples" / "scenes";
  for (const char* name : {"box", "bottle", "cracker_box", "cuddly_toy"}) {
    const primgrasp::Scene scene = primgrasp::load_scene(scenes / (std::string(name) + ".json"));
    for (const primgrasp::Object& object : scene.objects) {
      primgrasp::Scene single = scene;
      single.objects = {object};
      register_real(std::string(name) + "/" + object.name, single);
    }
  }
  if (const char* data = std::getenv("PRIMGRASP_DATA")) {
    const std::filesystem::path mug =
        std::filesystem::path(data) / "graspit_mug" / "mug_scene.json";
    if (std::filesystem::exists(mug)) register_real("graspit_mug", primgrasp::load_scene(mug));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
