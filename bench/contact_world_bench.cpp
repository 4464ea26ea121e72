// One link's distance query against the object (ContactWorld::distance_to_object), its cheap
// lower bound and the collision test: the Barrett hand's links (FCL primitives) posed near
// GraspIt!'s mug (OBBRSS mesh, needs PRIMGRASP_DATA) and near exact primitive objects, at set
// gaps from 0.1 mm to 30 mm. Each iteration is one query; the poses cycle.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace primgrasp;

const HandModel& hand() {
  static const HandModel barrett = HandModel::barrett();
  return barrett;
}

const HandCollisionModel& hand_collision() {
  static const HandCollisionModel model(hand());
  return model;
}

Object object_of(const Primitive& primitive) {
  Object o;
  o.name = type_name(primitive);
  o.primitives.push_back(primitive);
  return o;
}

/// 0 GraspIt!'s mug (mesh), 1 cylinder r 35 h 150, 2 sphere r 40, 3 box 60 x 80 x 100.
const GraspObject* grasp_object(int which) {
  static std::unique_ptr<GraspObject> objects[4];
  if (objects[which]) return objects[which].get();
  switch (which) {
    case 0: {
      const char* data = std::getenv("PRIMGRASP_DATA");
      if (data == nullptr || *data == '\0') return nullptr;
      Object mug;
      mug.name = "graspit_mug";
      const std::filesystem::path file =
          std::filesystem::path(data) / "graspit_mug" / "graspit_mug.ply";
      mug.mesh = MeshBody{file, Eigen::Isometry3d::Identity(), 1.0, load_mesh(file)};
      mug.material = Material::Glass;
      objects[which] = std::make_unique<GraspObject>(mug);
      break;
    }
    case 1:
      objects[which] =
          std::make_unique<GraspObject>(object_of(Cylinder{{0, 0, 0.075}, {0, 0, 1}, 0.035, 0.15}));
      break;
    case 2:
      objects[which] = std::make_unique<GraspObject>(object_of(Sphere{{0, 0, 0.04}, 0.04}));
      break;
    case 3:
      objects[which] =
          std::make_unique<GraspObject>(object_of(Box{{0, 0, 0.05}, {0.06, 0.08, 0.1}}));
      break;
  }
  return objects[which].get();
}

const char* kObjects[] = {"mug", "cylinder", "sphere", "box"};

/// One link posed at a gap from the object.
struct Query {
  std::unique_ptr<ContactWorld> world;
  int link = -1;
};

/// Seeded random palm poses around the object; each link in turn is moved (with the whole
/// hand) along its nearest-point direction until its gap is `gap` within 2%.
std::vector<Query> queries(const GraspObject& object, double gap, int count) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::AlignedBox3d& box = object.bounds();
  std::uniform_real_distribution<double> ux(box.min().x() - 0.05, box.max().x() + 0.05);
  std::uniform_real_distribution<double> uy(box.min().y() - 0.05, box.max().y() + 0.05);
  std::uniform_real_distribution<double> uz(box.min().z() - 0.05, box.max().z() + 0.05);
  const HandState state = hand().state_at(hand().pregrasp(Pregrasp::Cylindrical).dofs);
  const int links = static_cast<int>(hand().links().size());
  std::vector<Query> out;
  for (int attempt = 0; attempt < 50 * count && static_cast<int>(out.size()) < count; ++attempt) {
    const int link = attempt % links;
    if (!hand_collision().has_geometry(link)) continue;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
    auto world = std::make_unique<ContactWorld>(object, hand_collision());
    world->set_configuration(T, state);
    bool ok = false;
    for (int it = 0; it < 8; ++it) {
      const LinkObjectDistance d = world->distance_to_object(link);
      if (d.distance <= 0.0 || !std::isfinite(d.distance)) break;
      if (std::abs(d.distance - gap) < 0.02 * gap) {
        ok = true;
        break;
      }
      const Eigen::Vector3d u = (d.p_link - d.p_object).normalized();
      T.translation() += (gap - d.distance) * u;
      world->set_palm_pose(T);
    }
    if (!ok) continue;
    // Other links must not intersect (a realistic scene): skip poses where they do.
    bool clear = true;
    for (int l = 0; l < links && clear; ++l)
      if (l != link && hand_collision().has_geometry(l) && world->collides_with_object(l))
        clear = false;
    if (clear) out.push_back({std::move(world), link});
  }
  return out;
}

const std::vector<Query>& cached_queries(int object, int gap_um) {
  static std::map<std::pair<int, int>, std::vector<Query>> cache;
  auto it = cache.find({object, gap_um});
  if (it != cache.end()) return it->second;
  return cache[{object, gap_um}] = queries(*grasp_object(object), gap_um * 1e-6, 64);
}

/// The cached poses of `object` at `gap_um`, or null after marking the benchmark skipped
/// (the mug without PRIMGRASP_DATA, or no pose found).
const std::vector<Query>* queries_or_skip(benchmark::State& state, int object, int gap_um) {
  if (grasp_object(object) == nullptr) {
    state.SkipWithError("PRIMGRASP_DATA is not set: the mug is skipped");
    return nullptr;
  }
  const std::vector<Query>& q = cached_queries(object, gap_um);
  if (q.empty()) {
    state.SkipWithError("no pose found at this gap");
    return nullptr;
  }
  return &q;
}

/// Times `measure(query)` (a distance or a bound, in m) on the poses of object range(0) at a
/// gap of range(1) um, taken in turn; returns the mean measure, or NaN when skipped.
template <typename Measure>
double time_at_gap(benchmark::State& state, Measure measure) {
  const int object = static_cast<int>(state.range(0));
  const int gap_um = static_cast<int>(state.range(1));
  const std::vector<Query>* found = queries_or_skip(state, object, gap_um);
  if (found == nullptr) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<Query>& q = *found;
  state.SetLabel(std::string(kObjects[object]) + " gap " + std::to_string(gap_um) + " um");
  size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const double value = measure(q[i++ % q.size()]);
    sum += value;
    benchmark::DoNotOptimize(value);
  }
  state.counters["poses"] = static_cast<double>(q.size());
  return sum / static_cast<double>(state.iterations());
}

void BM_DistanceToObject(benchmark::State& state) {
  time_at_gap(state, [](const Query& query) {
    return query.world->distance_to_object(query.link).distance;
  });
}
BENCHMARK(BM_DistanceToObject)
    ->ArgsProduct({{0, 1, 2, 3}, {100, 1000, 5000, 30000}})
    ->Unit(benchmark::kMicrosecond);

/// The same queries with the closing's tolerance (CloseRequest::distance_tolerance 0.2, exact
/// below the 0.2 mm band): the lower bound sizing a closing step.
void BM_DistanceToObjectTolerated(benchmark::State& state) {
  const DistanceTolerance tolerance{0.2, 2e-4};
  time_at_gap(state, [&](const Query& query) {
    return query.world->distance_to_object(query.link, tolerance).lower;
  });
}
BENCHMARK(BM_DistanceToObjectTolerated)
    ->ArgsProduct({{0}, {100, 1000, 5000, 30000}})
    ->Unit(benchmark::kMicrosecond);

/// The same queries restricted to the box links (the fingers: most of a plan's queries on a
/// mesh, each a descent of the object's hierarchy with exact box-triangle leaves; the palm's
/// cylinder goes through GJK), exact and with the closing's tolerance.
const std::vector<const Query*>& box_link_queries(int object, int gap_um) {
  static std::map<std::pair<int, int>, std::vector<const Query*>> cache;
  auto it = cache.find({object, gap_um});
  if (it != cache.end()) return it->second;
  std::vector<const Query*>& out = cache[{object, gap_um}];
  for (const Query& q : cached_queries(object, gap_um)) {
    const std::vector<LinkShape>& shapes = hand().links()[q.link].shapes;
    if (shapes.size() == 1 && shapes[0].type == LinkShape::Type::Box) out.push_back(&q);
  }
  return out;
}

void BM_BoxLinkDistanceToObject(benchmark::State& state) {
  const int gap_um = static_cast<int>(state.range(0));
  const DistanceTolerance tolerance =
      state.range(1) != 0 ? DistanceTolerance{0.2, 2e-4} : DistanceTolerance{};
  if (queries_or_skip(state, 0, gap_um) == nullptr) return;
  const std::vector<const Query*>& q = box_link_queries(0, gap_um);
  if (q.empty()) {
    state.SkipWithError("no box link pose found at this gap");
    return;
  }
  state.SetLabel(std::string("mug gap ") + std::to_string(gap_um) + " um" +
                 (state.range(1) != 0 ? " tolerated" : " exact"));
  size_t i = 0;
  for (auto _ : state) {
    const Query& query = *q[i++ % q.size()];
    benchmark::DoNotOptimize(query.world->distance_to_object(query.link, tolerance).lower);
  }
  state.counters["poses"] = static_cast<double>(q.size());
}
BENCHMARK(BM_BoxLinkDistanceToObject)
    ->ArgsProduct({{100, 1000, 5000, 30000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

/// Conservative advancement of one link from a 30 mm gap: the hand moves towards the centre
/// of the object's bounds by the distance less 0.1 mm until the link is within 0.2 mm, one
/// query per step on the same world (as the approach and the closing query). Time per
/// iteration is one whole advance; the counter gives the time per query.
void BM_DistanceAlongAdvance(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const std::vector<Query>* found = queries_or_skip(state, object, 30000);
  if (found == nullptr) return;
  const std::vector<Query>& q = *found;
  state.SetLabel(kObjects[object]);
  std::vector<Eigen::Isometry3d> start(q.size());
  std::vector<Eigen::Vector3d> direction(q.size());
  for (size_t i = 0; i < q.size(); ++i) {
    start[i] = q[i].world->palm_pose();
    direction[i] =
        (grasp_object(object)->bounds().center() - q[i].world->link_pose(q[i].link).translation())
            .normalized();
  }
  size_t i = 0;
  long queries = 0;
  for (auto _ : state) {
    const size_t k = i++ % q.size();
    ContactWorld& world = *q[k].world;
    Eigen::Isometry3d T = start[k];
    world.set_palm_pose(T);
    for (int step = 0; step < 100; ++step) {
      const double d = world.distance_to_object(q[k].link).distance;
      ++queries;
      if (d < 2e-4) break;
      T.translation() += (d - 1e-4) * direction[k];
      world.set_palm_pose(T);
    }
    world.set_palm_pose(start[k]);  // as found: the other benchmarks share the worlds
  }
  state.counters["queries"] = static_cast<double>(queries) / state.iterations();
  state.counters["us_per_query"] =
      benchmark::Counter(static_cast<double>(queries) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DistanceAlongAdvance)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_ObjectDistanceLowerBound(benchmark::State& state) {
  const double mean = time_at_gap(state, [](const Query& query) {
    return query.world->object_distance_lower_bound(query.link);
  });
  // Mean bound over the poses, in um: how much of the gap the bound sees.
  if (!std::isnan(mean)) state.counters["mean_bound_um"] = 1e6 * mean;
}
BENCHMARK(BM_ObjectDistanceLowerBound)
    ->ArgsProduct({{0, 1, 2, 3}, {1000, 5000, 30000}})
    ->Unit(benchmark::kMicrosecond);

void BM_CollidesWithObject(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const std::vector<Query>* found = queries_or_skip(state, object, 1000);
  if (found == nullptr) return;
  const std::vector<Query>& q = *found;
  state.SetLabel(kObjects[object]);
  size_t i = 0;
  for (auto _ : state) {
    const Query& query = q[i++ % q.size()];
    benchmark::DoNotOptimize(query.world->collides_with_object(query.link));
  }
}
BENCHMARK(BM_CollidesWithObject)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
