// Grasp wrench space: the 6-D hull of 3-6 contacts with 8-edge cones, as a Barrett grasp on
// an upright cylinder (r 35 mm, h 150 mm) makes them. GraspIt! spends 11.9 ms per hull on
// this kind of machine. BM_HullOnly: qhull with volume (fast options, default fallback);
// BM_HullDefaultOptions: qhull's merged 6-D defaults only; BM_EpsilonWithoutVolume: the same
// epsilon from the expanding polytope; BM_OriginOutsideCheck: the certain no-force-closure
// test alone; BM_ForceClosureOnly: the force-closure decision alone (compute_epsilon = false);
// BM_ContactWrenches: building the wrenches alone.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/planner/wrench_space.hpp>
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

void BM_HullOnly(benchmark::State& state) {
  const Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches = primgrasp::contact_wrenches(
      cylinder_contacts(static_cast<int>(state.range(0))), cylinder_request());
  for (auto _ : state) {
    benchmark::DoNotOptimize(primgrasp::wrench_hull_quality(wrenches));
  }
}
BENCHMARK(BM_HullOnly)->Arg(3)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_HullDefaultOptions(benchmark::State& state) {
  const Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches = primgrasp::contact_wrenches(
      cylinder_contacts(static_cast<int>(state.range(0))), cylinder_request());
  primgrasp::WrenchSpaceRequest request;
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

}  // namespace

BENCHMARK_MAIN();
