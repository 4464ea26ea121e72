// Grasp execution in the contact simulator (approach + close + quality, with back-offs) of the
// Barrett hand on a cylinder, a sphere, a box and GraspIt!'s mug, single thread, and its parts
// alone. GraspIt! spends 17.3 ms per closing (autoGrasp) on this kind of machine; the target is
// 5,000 executions per second per core.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <primgrasp/planner/close_fingers.hpp>
#include <primgrasp/planner/execute_grasp.hpp>
#include <string>

#include "approach_to_contact.hpp"

// The objects, poses and requests of the simulator tests (no include path needed: relative).
#include "support/grasp_fixtures.hpp"

namespace {

using namespace primgrasp;

/// An object, its prebuilt model and a grasp request 80 mm off its surface.
struct Case {
  std::unique_ptr<GraspObject> object;
  GraspRequest request;
};

const HandModel& hand() { return testing::barrett(); }

const HandCollisionModel& hand_collision() {
  static const HandCollisionModel model(hand());
  return model;
}

/// 0 cylinder r 35 h 150 from the side; 1 sphere r 40 from the top; 2 box 60 x 80 x 100 on its
/// 80 x 100 face; 3 GraspIt!'s mug from the side opposite its handle (needs PRIMGRASP_DATA).
const Case* grasp_case(int which) {
  static std::unique_ptr<Case> cases[4];
  if (cases[which]) return cases[which].get();
  auto c = std::make_unique<Case>();
  switch (which) {
    case 0:
      c->object = std::make_unique<GraspObject>(testing::upright_cylinder());
      c->request = testing::cylinder_side_request();
      break;
    case 1:
      c->object = std::make_unique<GraspObject>(testing::ball());
      c->request = testing::ball_top_request();
      break;
    case 2:
      c->object = std::make_unique<GraspObject>(testing::standing_box());
      c->request = testing::box_side_request();
      break;
    case 3: {
      const char* data = std::getenv("PRIMGRASP_DATA");
      if (data == nullptr || *data == '\0') return nullptr;
      c->object = std::make_unique<GraspObject>(testing::graspit_mug(data));
      c->request = testing::mug_side_request();
      break;
    }
  }
  cases[which] = std::move(c);
  return cases[which].get();
}

const char* kNames[] = {"cylinder", "sphere", "box", "graspit_mug"};

void BM_ExecuteGrasp(benchmark::State& state) {
  const Case* c = grasp_case(static_cast<int>(state.range(0)));
  if (c == nullptr) {
    state.SkipWithError("PRIMGRASP_DATA is not set: the mug is skipped");
    return;
  }
  state.SetLabel(kNames[state.range(0)]);
  int closings = 0;
  bool force_closure = false;
  for (auto _ : state) {
    const GraspOutcome outcome = execute_grasp(*c->object, hand_collision(), c->request);
    closings = outcome.closings;
    force_closure = outcome.quality.force_closure;
    benchmark::DoNotOptimize(outcome.quality.epsilon);
  }
  state.counters["closings"] = closings;
  state.counters["force_closure"] = force_closure;
  state.counters["executions_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ExecuteGrasp)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

/// The same with epsilon alone (no hull volume): the planner's ranking needs epsilon first.
void BM_ExecuteGraspEpsilonOnly(benchmark::State& state) {
  const Case* c = grasp_case(static_cast<int>(state.range(0)));
  if (c == nullptr) return state.SkipWithError("PRIMGRASP_DATA is not set");
  state.SetLabel(kNames[state.range(0)]);
  GraspRequest request = c->request;
  request.compute_volume = false;
  for (auto _ : state)
    benchmark::DoNotOptimize(execute_grasp(*c->object, hand_collision(), request).quality.epsilon);
  state.counters["executions_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ExecuteGraspEpsilonOnly)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_Approach(benchmark::State& state) {
  const Case* c = grasp_case(static_cast<int>(state.range(0)));
  if (c == nullptr) return state.SkipWithError("PRIMGRASP_DATA is not set");
  state.SetLabel(kNames[state.range(0)]);
  const HandState open = hand().state_at(hand().pregrasp(c->request.pregrasp).dofs);
  ContactWorld world(*c->object, hand_collision(), c->request.table);
  int steps = 0, queries = 0;
  for (auto _ : state) {
    const ApproachResult r = approach_to_contact(world, open, c->request.start_pose);
    steps = r.steps;
    queries = r.distance_queries;
    benchmark::DoNotOptimize(r.travel);
  }
  state.counters["steps"] = steps;
  state.counters["queries"] = queries;
}
BENCHMARK(BM_Approach)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_CloseFingers(benchmark::State& state) {
  const Case* c = grasp_case(static_cast<int>(state.range(0)));
  if (c == nullptr) return state.SkipWithError("PRIMGRASP_DATA is not set");
  state.SetLabel(kNames[state.range(0)]);
  const HandState open = hand().state_at(hand().pregrasp(c->request.pregrasp).dofs);
  ContactWorld world(*c->object, hand_collision(), c->request.table);
  const ApproachResult r = approach_to_contact(world, open, c->request.start_pose);
  int steps = 0, queries = 0;
  for (auto _ : state) {
    world.set_configuration(r.palm_pose, open);
    const CloseResult closed = close_fingers(world, open);
    steps = closed.steps;
    queries = closed.distance_queries;
    benchmark::DoNotOptimize(closed.contacts.data());
  }
  state.counters["steps"] = steps;
  state.counters["queries"] = queries;  // link-object distance queries per closing
}
BENCHMARK(BM_CloseFingers)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_Quality(benchmark::State& state) {
  const Case* c = grasp_case(static_cast<int>(state.range(0)));
  if (c == nullptr) return state.SkipWithError("PRIMGRASP_DATA is not set");
  state.SetLabel(kNames[state.range(0)]);
  GraspRequest once = c->request;
  once.max_backoffs = 0;
  const GraspOutcome outcome = execute_grasp(*c->object, hand_collision(), once);
  WrenchSpaceRequest request;
  request.center_of_mass = c->object->mass_properties().center_of_mass;
  request.max_radius = c->object->mass_properties().max_radius;
  request.compute_volume = state.range(1) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(grasp_quality(outcome.contacts, request).epsilon);
  state.counters["contacts"] = static_cast<double>(outcome.contacts.size());
}
BENCHMARK(BM_Quality)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 0}})  // second argument: with the hull volume
    ->Unit(benchmark::kMicrosecond);

/// Link geometry as FCL primitives (default) against BVH meshes of the link meshes, on the
/// cylinder (exact FCL shape) and the mug (mesh hierarchy).
void BM_CloseFingersLinkGeometry(benchmark::State& state) {
  const Case* c = grasp_case(static_cast<int>(state.range(0)));
  if (c == nullptr) return state.SkipWithError("PRIMGRASP_DATA is not set");
  const HandCollisionModel model(hand(),
                                 state.range(1) ? LinkGeometry::Meshes : LinkGeometry::Primitives);
  state.SetLabel(std::string(kNames[state.range(0)]) +
                 (state.range(1) ? " meshes" : " primitives"));
  const HandState open = hand().state_at(hand().pregrasp(c->request.pregrasp).dofs);
  ContactWorld world(*c->object, model, c->request.table);
  const ApproachResult r = approach_to_contact(world, open, c->request.start_pose);
  for (auto _ : state) {
    world.set_configuration(r.palm_pose, open);
    benchmark::DoNotOptimize(close_fingers(world, open).steps);
  }
}
BENCHMARK(BM_CloseFingersLinkGeometry)
    ->ArgsProduct({{0, 3}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
