#include <pcl/common/point_tests.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/limits.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/perception/primitive_tracker.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "normals.hpp"
#include "organized_normals.hpp"

namespace primgrasp::perception {

namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) throw InputError(field + ": " + rule + ", got " + format_number(value));
}

void validate_noise(const ParticleNoise& noise, const std::string& where) {
  for (const auto& [name, value] : {std::pair<const char*, double>{"position", noise.position},
                                    {"angle", noise.angle},
                                    {"radius", noise.radius},
                                    {"half_angle", noise.half_angle}}) {
    require(std::isfinite(value) && value >= 0.0, where + "." + name, "must be finite and >= 0",
            value);
  }
}

// Seed of the RANSAC of one view: the perception seed mixed with the view's number, so each
// view's hypotheses do not depend on the others.
unsigned long long view_seed(unsigned long long seed, int view) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(view) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Table table_in(const Table& table, const Eigen::Isometry3d& T_new_old) {
  Table out;
  out.normal = T_new_old.linear() * table.normal;
  out.offset = table.offset - out.normal.dot(T_new_old.translation());
  return out;
}

Eigen::AlignedBox3d grown(Eigen::AlignedBox3d box, double margin) {
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

// Runs task(k) for k in [0, count) on `threads` threads; each k on exactly one of them.
template <typename Task>
void parallel_for(std::size_t count, int threads, Task&& task) {
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t k = next++; k < count; k = next++) task(k);
  };
  const int workers = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(count, 1)));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
}

}  // namespace

void validate(const TrackerRequest& r) {
  require(r.particles_per_group >= 1, "particles_per_group", "must be >= 1", r.particles_per_group);
  validate_noise(r.initial_noise, "initial_noise");
  validate_noise(r.motion_noise, "motion_noise");
  require(std::isfinite(r.support.inlier_distance) && r.support.inlier_distance > 0.0,
          "support.inlier_distance", "must be positive", r.support.inlier_distance);
  require(std::isfinite(r.support.alpha) && r.support.alpha > 0.0 && r.support.alpha < M_PI / 2,
          "support.alpha", "must be in (0, pi/2)", r.support.alpha);
  require(std::isfinite(r.selectivity) && r.selectivity >= 0.0, "selectivity", "must be >= 0",
          r.selectivity);
  require(std::isfinite(r.extent_margin) && r.extent_margin >= 0.0, "extent_margin", "must be >= 0",
          r.extent_margin);
  require(std::isfinite(r.standing_angle) && r.standing_angle >= 0.0, "standing_angle",
          "must be >= 0", r.standing_angle);
  require(std::isfinite(r.table_gap) && r.table_gap >= 0.0, "table_gap", "must be >= 0",
          r.table_gap);
  require(r.min_support >= 1, "min_support", "must be >= 1", r.min_support);
  require(r.exclusive_min >= 0.0 && r.exclusive_min < r.exclusive_full, "exclusive_min",
          "must be in [0, exclusive_full)", r.exclusive_min);
  require(r.exclusive_full <= 1.0, "exclusive_full", "must be <= 1", r.exclusive_full);
  require(r.drop_weight >= 0.0 && r.drop_weight < 1.0, "drop_weight", "must be in [0, 1)",
          r.drop_weight);
  require(r.drop_after >= 1, "drop_after", "must be >= 1", r.drop_after);
  require(r.normal_neighbours >= 3, "normal_neighbours", "must be >= 3", r.normal_neighbours);
  require(std::isfinite(r.normal_margin) && r.normal_margin >= 0.0, "normal_margin", "must be >= 0",
          r.normal_margin);
  require(r.detect_every >= 0, "detect_every", "must be >= 0", r.detect_every);
  require(std::isfinite(r.match_distance) && r.match_distance > 0.0, "match_distance",
          "must be positive", r.match_distance);
  require(r.threads >= 0 && r.threads <= kMaxThreads, "threads", "must be within [0, 256]",
          r.threads);
  validate(r.perception);
}

/// The tracker's state: per object its groups of particles, in the frame of the last camera.
struct PrimitiveTracker::State {
  struct Group {
    int id = 0;
    std::vector<Primitive> particles;  ///< frame of the last camera
    Primitive best;                    ///< best particle of the last view in which it was seen
    double raw_weight = 1.0;           ///< before the per-object normalisation
    double weight = 0.0;               ///< share of the object
    int support = 0;
    int views_seen = 0;
    int low_views = 0;
    bool from_ransac = true;
  };
  struct ObjectState {
    int id = 0;
    int first_view = 0;
    std::vector<Group> groups;
  };
  /// One group of particles as a view sees it: where its particles can find support.
  struct GroupView {
    std::size_t object = 0, group = 0;  ///< indices into the tracker's objects and their groups
    Eigen::AlignedBox3d bounds;         ///< holds every point that can support one of its particles
    std::vector<int> candidates;        ///< the view's points inside bounds (indices)
  };

  explicit State(TrackerRequest request);
  void update(const Cloud& cloud, const Eigen::Isometry3d& T_world_camera);
  int add_hypothesis(const Primitive& primitive_in_world, std::optional<int> object_id);
  std::vector<TrackedObject> estimates() const;
  std::vector<Primitive> particles(int group_id) const;

  Group new_group(const Primitive& primitive_in_camera, bool from_ransac);
  void update_extent(Group& group, const OrientedPoints& view, const std::vector<int>& candidates);
  // The steps of update(), in order.
  void apply_motion_model(const Eigen::Isometry3d& T_world_camera);
  bool detection_due() const;
  std::vector<GroupView> group_views() const;
  OrientedPoints points_near_particles(const Cloud& cloud, std::vector<GroupView>& groups);
  std::vector<std::vector<double>> particle_support(const std::vector<GroupView>& groups,
                                                    const OrientedPoints& view) const;
  void reweigh_and_resample(ObjectState& object, const std::vector<std::vector<double>>& support,
                            const std::vector<GroupView>& groups, std::size_t first,
                            const OrientedPoints& view, std::vector<int>& claimed);
  void drop_rejected_groups(ObjectState& object) const;
  void detect_new_objects(const Cloud& cloud);
  Eigen::Vector3d centroid_in_camera(const ObjectState& object) const;

  TrackerRequest request_;
  std::mt19937_64 rng_;
  std::vector<ObjectState> objects_;
  Eigen::Isometry3d T_world_camera_ = Eigen::Isometry3d::Identity();  ///< of the last view
  std::optional<Table> table_world_;
  int views_ = 0;
  int next_object_ = 0;
  int next_group_ = 0;
  TrackerTimes times_;
};

PrimitiveTracker::PrimitiveTracker(TrackerRequest request)
    : state_(std::make_unique<State>(std::move(request))) {}
PrimitiveTracker::PrimitiveTracker(const PrimitiveTracker& other)
    : state_(std::make_unique<State>(*other.state_)) {}
PrimitiveTracker::PrimitiveTracker(PrimitiveTracker&& other) noexcept = default;
PrimitiveTracker& PrimitiveTracker::operator=(const PrimitiveTracker& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}
PrimitiveTracker& PrimitiveTracker::operator=(PrimitiveTracker&& other) noexcept = default;
PrimitiveTracker::~PrimitiveTracker() = default;

void PrimitiveTracker::update(const Cloud& cloud_in_camera,
                              const Eigen::Isometry3d& T_world_camera) {
  state_->update(cloud_in_camera, T_world_camera);
}
int PrimitiveTracker::add_hypothesis(const Primitive& primitive_in_world,
                                     std::optional<int> object_id) {
  return state_->add_hypothesis(primitive_in_world, object_id);
}
std::vector<TrackedObject> PrimitiveTracker::estimates() const { return state_->estimates(); }
std::optional<Table> PrimitiveTracker::table() const { return state_->table_world_; }
int PrimitiveTracker::views() const { return state_->views_; }
const TrackerTimes& PrimitiveTracker::last_times() const { return state_->times_; }
std::vector<Primitive> PrimitiveTracker::particles(int group_id) const {
  return state_->particles(group_id);
}

PrimitiveTracker::State::State(TrackerRequest request)
    : request_(std::move(request)), rng_(request_.seed) {
  validate(request_);
  if (request_.threads == 0) {
    request_.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
}

PrimitiveTracker::State::Group PrimitiveTracker::State::new_group(
    const Primitive& primitive_in_camera, bool from_ransac) {
  Group group;
  group.id = next_group_++;
  group.best = primitive_in_camera;
  group.from_ransac = from_ransac;
  const auto count = static_cast<std::size_t>(request_.particles_per_group);
  group.particles.reserve(count);
  group.particles.push_back(primitive_in_camera);  // the hypothesis itself stays in the group
  while (group.particles.size() < count) {
    group.particles.push_back(perturbed(primitive_in_camera, request_.initial_noise, rng_));
  }
  return group;
}

int PrimitiveTracker::State::add_hypothesis(const Primitive& primitive_in_world,
                                            std::optional<int> object_id) {
  Primitive primitive = primitive_in_world;
  validate(primitive, "hypothesis", true);
  // Particles live in the frame of the last camera (identity before the first view: the
  // first update's motion model then carries them from the world into that camera).
  const Primitive in_camera = transformed(primitive, T_world_camera_.inverse());
  if (!object_id) {
    ObjectState object;
    object.id = next_object_++;
    object.first_view = views_;
    object.groups.push_back(new_group(in_camera, false));
    objects_.push_back(std::move(object));
    return objects_.back().id;
  }
  for (auto& object : objects_) {
    if (object.id == *object_id) {
      object.groups.push_back(new_group(in_camera, false));
      return object.id;
    }
  }
  throw InputError("add_hypothesis: object_id: no tracked object has id " +
                   std::to_string(*object_id));
}

Eigen::Vector3d PrimitiveTracker::State::centroid_in_camera(const ObjectState& object) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (const auto& group : object.groups) total += group.weight;
  for (const auto& group : object.groups) {
    const double w = total > 0.0 ? group.weight : 1.0;
    sum += w * centroid(group.best);
  }
  const double norm = total > 0.0 ? total : static_cast<double>(object.groups.size());
  return norm > 0.0 ? Eigen::Vector3d(sum / norm) : sum;
}

void PrimitiveTracker::State::detect_new_objects(const Cloud& cloud) {
  PerceptionRequest perception = request_.perception;
  perception.seed = view_seed(perception.seed, views_);
  perception.threads = request_.threads;
  const PerceptionResult found = extract(cloud, perception);
  if (found.table) table_world_ = table_in(*found.table, T_world_camera_);
  std::vector<Eigen::Vector3d> held;
  for (const auto& object : objects_) held.push_back(centroid_in_camera(object));
  for (const auto& detected : found.objects) {
    std::vector<const DetectedPrimitive*> usable;
    for (const auto& primitive : detected.primitives) {
      if (!request_.track_boxes && std::holds_alternative<Box>(primitive.primitive)) continue;
      usable.push_back(&primitive);
    }
    if (usable.empty()) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double inliers = 0.0;
    for (const auto* primitive : usable) {
      const double w = std::max(1, primitive->inliers);
      sum += w * centroid(primitive->primitive);
      inliers += w;
    }
    const Eigen::Vector3d center = sum / inliers;
    const bool known = std::any_of(held.begin(), held.end(), [&](const Eigen::Vector3d& c) {
      return (c - center).norm() <= request_.match_distance;
    });
    if (known) continue;
    ObjectState object;
    object.id = next_object_++;
    object.first_view = views_;
    for (const auto* primitive : usable) {
      object.groups.push_back(new_group(primitive->primitive, true));
    }
    held.push_back(center);
    objects_.push_back(std::move(object));
  }
}

void PrimitiveTracker::State::update(const Cloud& cloud, const Eigen::Isometry3d& T_world_camera) {
  validate_pose(T_world_camera, "T_world_camera");
  const auto start = Clock::now();
  times_ = TrackerTimes{};

  auto stage = Clock::now();
  apply_motion_model(T_world_camera);
  times_.resampling += elapsed_ms(stage);

  if (detection_due()) {
    stage = Clock::now();
    detect_new_objects(cloud);
    times_.detection = elapsed_ms(stage);
  }

  stage = Clock::now();
  std::vector<GroupView> groups = group_views();
  const OrientedPoints view = points_near_particles(cloud, groups);
  times_.normals = elapsed_ms(stage);

  stage = Clock::now();
  const std::vector<std::vector<double>> support = particle_support(groups, view);
  times_.sensor_model = elapsed_ms(stage);

  stage = Clock::now();
  std::vector<int> claimed(view.points.size(), -1);  // object that explains the point
  std::size_t first = 0;                             // the object's first group in `groups`
  for (ObjectState& object : objects_) {
    const std::size_t count = object.groups.size();
    reweigh_and_resample(object, support, groups, first, view, claimed);
    first += count;
    drop_rejected_groups(object);
  }
  times_.resampling += elapsed_ms(stage);
  ++views_;
  times_.total = elapsed_ms(start);
}

/// Motion model (thesis 4.3.1): every particle into the new camera frame, plus noise after
/// the first view.
void PrimitiveTracker::State::apply_motion_model(const Eigen::Isometry3d& T_world_camera) {
  const Eigen::Isometry3d M = sensor_motion(T_world_camera_, T_world_camera);
  for (auto& object : objects_) {
    for (auto& group : object.groups) {
      group.best = predicted(group.best, M);
      for (auto& particle : group.particles) {
        particle = predicted(particle, M);
        if (views_ > 0) particle = perturbed(particle, request_.motion_noise, rng_);
      }
    }
  }
  T_world_camera_ = T_world_camera;
}

/// Whether this view runs RANSAC for new hypotheses of objects not yet held.
bool PrimitiveTracker::State::detection_due() const {
  return views_ == 0 || (request_.detect_every > 0 && views_ % request_.detect_every == 0);
}

/// Every group with the bounds of its particles' support; candidates still empty.
std::vector<PrimitiveTracker::State::GroupView> PrimitiveTracker::State::group_views() const {
  const double inlier_distance = request_.support.inlier_distance;
  std::vector<GroupView> groups;
  for (std::size_t o = 0; o < objects_.size(); ++o) {
    for (std::size_t g = 0; g < objects_[o].groups.size(); ++g) {
      Eigen::AlignedBox3d bounds;
      for (const auto& particle : objects_[o].groups[g].particles) {
        bounds.extend(support_bounds(particle, inlier_distance));
      }
      groups.push_back({o, g, bounds, {}});
    }
  }
  return groups;
}

/// The view's points near some group (within normal_margin of its bounds), with normals
/// (computed once per view); sets each group's candidates among them.
OrientedPoints PrimitiveTracker::State::points_near_particles(const Cloud& cloud,
                                                              std::vector<GroupView>& groups) {
  std::vector<Eigen::AlignedBox3d> neighbourhoods;
  for (const auto& group : groups)
    neighbourhoods.push_back(grown(group.bounds, request_.normal_margin));
  std::vector<int> near_pixels;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& point = cloud.points[i];
    if (!pcl::isFinite(point)) continue;
    const Eigen::Vector3d p = point.getVector3fMap().cast<double>();
    for (const auto& box : neighbourhoods) {
      if (box.contains(p)) {
        near_pixels.push_back(static_cast<int>(i));
        break;
      }
    }
  }
  times_.near_points = static_cast<int>(near_pixels.size());
  OrientedPoints view;
  view.points.reserve(near_pixels.size());
  for (int i : near_pixels) {
    view.points.push_back(
        cloud.points[static_cast<std::size_t>(i)].getVector3fMap().cast<double>());
  }
  const Eigen::Vector3d viewpoint = cloud.sensor_origin_.head<3>().cast<double>();
  if (request_.organized_normals && cloud.height > 1) {
    view.normals = perception::organized_normals(cloud, near_pixels, viewpoint);
  } else {
    Cloud near_points;
    for (int i : near_pixels) near_points.push_back(cloud.points[static_cast<std::size_t>(i)]);
    const auto normals =
        estimate_normals(near_points, request_.normal_neighbours, viewpoint, request_.threads);
    view.normals.reserve(normals.size());
    for (const auto& normal : normals.points) {
      const Eigen::Vector3d n = normal.getNormalVector3fMap().cast<double>();
      const double length = n.norm();
      view.normals.push_back(std::isfinite(length) && length > 0.0
                                 ? Eigen::Vector3d(n / length)
                                 : Eigen::Vector3d::Constant(std::nan("")));
    }
  }
  for (auto& group : groups) {
    for (std::size_t i = 0; i < view.points.size(); ++i) {
      if (group.bounds.contains(view.points[i])) group.candidates.push_back(static_cast<int>(i));
    }
  }
  return view;
}

/// Sensor model (thesis 4.3.2): each particle's support, per group, in parallel over particles.
std::vector<std::vector<double>> PrimitiveTracker::State::particle_support(
    const std::vector<GroupView>& groups, const OrientedPoints& view) const {
  std::vector<std::vector<double>> support(groups.size());
  std::vector<std::pair<std::size_t, std::size_t>> tasks;
  for (std::size_t r = 0; r < groups.size(); ++r) {
    const auto& group = objects_[groups[r].object].groups[groups[r].group];
    support[r].assign(group.particles.size(), 0.0);
    for (std::size_t i = 0; i < group.particles.size(); ++i) tasks.emplace_back(r, i);
  }
  parallel_for(tasks.size(), request_.threads, [&](std::size_t k) {
    const auto [r, i] = tasks[k];
    const auto& group = objects_[groups[r].object].groups[groups[r].group];
    support[r][i] = support_score(group.particles[i], view, groups[r].candidates, request_.support,
                                  request_.kernel);
  });
  return support;
}

/// Normalisation (thesis 4.3.3) and resampling (4.3.4) of one object's groups, whose support
/// is support[first + g]. A seen group (best particle with min_support points) weighs its
/// tempered weights' mean times the ramp of its exclusive support (what it explains that a
/// better group of the object does not); shares are normalised over the object; seen groups
/// are resampled and their extents follow the view. `claimed`: scratch, one per view point.
void PrimitiveTracker::State::reweigh_and_resample(ObjectState& object,
                                                   const std::vector<std::vector<double>>& support,
                                                   const std::vector<GroupView>& groups,
                                                   std::size_t first, const OrientedPoints& view,
                                                   std::vector<int>& claimed) {
  const std::size_t count = object.groups.size();
  std::vector<std::vector<double>> weights(count);
  std::vector<std::size_t> best(count, 0);
  std::vector<std::size_t> order;  // seen groups, most support first
  for (std::size_t g = 0; g < count; ++g) {
    const auto& s = support[first + g];
    best[g] = static_cast<std::size_t>(std::max_element(s.begin(), s.end()) - s.begin());
    const int points = count_support(object.groups[g].particles[best[g]], view,
                                     groups[first + g].candidates, request_.support);
    if (points >= request_.min_support) {
      object.groups[g].support = points;
      order.push_back(g);
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return support[first + a][best[a]] > support[first + b][best[b]];
  });
  std::fill(claimed.begin(), claimed.end(), -1);
  for (std::size_t g : order) {
    auto& group = object.groups[g];
    const auto& s = support[first + g];
    group.best = group.particles[best[g]];
    ++group.views_seen;
    const auto indices =
        supporting_indices(group.best, view, groups[first + g].candidates, request_.support);
    int exclusive = 0;
    for (int index : indices) {
      if (claimed[static_cast<std::size_t>(index)] < 0) ++exclusive;
    }
    for (int index : indices) claimed[static_cast<std::size_t>(index)] = static_cast<int>(g);
    const double q = indices.empty() ? 0.0 : static_cast<double>(exclusive) / indices.size();
    const double ramp = std::clamp(
        (q - request_.exclusive_min) / (request_.exclusive_full - request_.exclusive_min), 0.0,
        1.0);
    weights[g] = group_weights(s, request_.selectivity);
    const double mean =
        std::accumulate(weights[g].begin(), weights[g].end(), 0.0) / weights[g].size();
    group.raw_weight = ramp * mean;
  }
  double total = 0.0;
  for (const auto& group : object.groups) total += group.raw_weight;
  for (auto& group : object.groups) {
    group.weight = total > 0.0 ? group.raw_weight / total : 1.0 / count;
  }
  for (std::size_t g : order) {
    auto& group = object.groups[g];
    group.low_views = group.weight < request_.drop_weight ? group.low_views + 1 : 0;
    const double sum = std::accumulate(weights[g].begin(), weights[g].end(), 0.0);
    if (!(sum > 0.0)) continue;
    const auto chosen = systematic_resample(weights[g], group.particles.size(), rng_);
    std::vector<Primitive> resampled;
    resampled.reserve(chosen.size());
    for (std::size_t i : chosen) resampled.push_back(group.particles[i]);
    group.particles = std::move(resampled);
    update_extent(group, view, groups[first + g].candidates);
  }
}

/// Drops the groups rejected for drop_after views, never the object's last one (the heaviest
/// stays), and renormalises the shares of the rest.
void PrimitiveTracker::State::drop_rejected_groups(ObjectState& object) const {
  std::vector<Group> kept;
  for (auto& group : object.groups) {
    if (group.low_views < request_.drop_after) kept.push_back(std::move(group));
  }
  if (kept.empty()) {
    auto heaviest =
        std::max_element(object.groups.begin(), object.groups.end(),
                         [](const Group& a, const Group& b) { return a.weight < b.weight; });
    kept.push_back(std::move(*heaviest));
  }
  if (kept.size() != object.groups.size()) {
    double total = 0.0;
    for (const auto& group : kept) total += group.raw_weight;
    for (auto& group : kept) {
      group.weight = total > 0.0 ? group.raw_weight / total : 1.0 / kept.size();
    }
  }
  object.groups = std::move(kept);
}

void PrimitiveTracker::State::update_extent(Group& group, const OrientedPoints& view,
                                            const std::vector<int>& candidates) {
  if (!(request_.extent_margin > 0.0)) return;
  const double margin = request_.extent_margin;
  // The table in the current camera frame, for extending standing shapes down to it.
  std::optional<Table> table;
  if (table_world_) table = table_in(*table_world_, T_world_camera_.inverse());
  // Extent [lo, hi] along `axis` from `origin` of the points supporting `lengthened`.
  auto extent = [&](const Primitive& lengthened, const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& axis, double& lo, double& hi) {
    const auto indices = supporting_indices(lengthened, view, candidates, request_.support);
    if (static_cast<int>(indices.size()) < request_.min_support) return false;
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (int index : indices) {
      const double t = (view.points[static_cast<std::size_t>(index)] - origin).dot(axis);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    if (table && std::abs(axis.dot(table->normal)) >= std::cos(request_.standing_angle)) {
      // The end nearer the table reaches it when within table_gap (the axis meets the plane
      // at t_table).
      const double t_table = -(table->normal.dot(origin) + table->offset) / axis.dot(table->normal);
      if (t_table < lo && lo - t_table <= request_.table_gap) lo = t_table;
      if (t_table > hi && t_table - hi <= request_.table_gap) hi = t_table;
    }
    return hi - lo > request_.support.inlier_distance;
  };
  if (auto* c = std::get_if<Cylinder>(&group.best)) {
    Cylinder lengthened = *c;
    lengthened.height += 2.0 * margin;
    double lo = 0.0, hi = 0.0;
    if (!extent(lengthened, c->center, c->axis, lo, hi)) return;
    const double shift = 0.5 * (lo + hi), height = hi - lo;
    c->center += shift * c->axis;
    c->height = height;
    for (auto& particle : group.particles) {
      auto& p = std::get<Cylinder>(particle);
      p.center += shift * p.axis;
      p.height = height;
    }
  } else if (auto* k = std::get_if<Cone>(&group.best)) {
    Cone lengthened = *k;
    lengthened.offset = std::max(0.0, k->offset - margin);
    lengthened.height = k->offset + k->height + margin - lengthened.offset;
    double lo = 0.0, hi = 0.0;
    if (!extent(lengthened, k->apex, k->axis, lo, hi)) return;
    lo = std::max(0.0, lo);
    if (!(hi > lo)) return;
    k->offset = lo;
    k->height = hi - lo;
    for (auto& particle : group.particles) {
      auto& p = std::get<Cone>(particle);
      p.offset = lo;
      p.height = hi - lo;
    }
  }
}

std::vector<TrackedObject> PrimitiveTracker::State::estimates() const {
  std::vector<TrackedObject> out;
  for (const auto& object : objects_) {
    TrackedObject tracked;
    tracked.id = object.id;
    tracked.first_view = object.first_view;
    tracked.centroid = T_world_camera_ * centroid_in_camera(object);
    for (const auto& group : object.groups) {
      TrackedPrimitive primitive;
      primitive.primitive = transformed(group.best, T_world_camera_);
      primitive.weight = group.weight;
      primitive.support = group.support;
      primitive.views_seen = group.views_seen;
      primitive.group = group.id;
      primitive.from_ransac = group.from_ransac;
      tracked.primitives.push_back(std::move(primitive));
    }
    std::stable_sort(
        tracked.primitives.begin(), tracked.primitives.end(),
        [](const TrackedPrimitive& a, const TrackedPrimitive& b) { return a.weight > b.weight; });
    out.push_back(std::move(tracked));
  }
  return out;
}

std::vector<Primitive> PrimitiveTracker::State::particles(int group_id) const {
  std::vector<Primitive> out;
  for (const auto& object : objects_) {
    for (const auto& group : object.groups) {
      if (group.id != group_id) continue;
      for (const auto& particle : group.particles) {
        out.push_back(transformed(particle, T_world_camera_));
      }
    }
  }
  return out;
}

TrackingResult track_views(const std::vector<View>& views, const TrackerRequest& request) {
  PrimitiveTracker tracker(request);
  return track_views(views, tracker);
}

TrackingResult track_views(const std::vector<View>& views, PrimitiveTracker& tracker) {
  TrackingResult result;
  for (std::size_t i = 0; i < views.size(); ++i) {
    try {
      tracker.update(views[i].cloud, views[i].T_world_camera);
    } catch (const InputError& e) {
      const std::string name =
          views[i].file.empty() ? "view " + std::to_string(i) : views[i].file.string();
      throw InputError(name + ": " + e.what());
    }
    result.times.push_back(tracker.last_times());
  }
  result.objects = tracker.estimates();
  result.table = tracker.table();
  return result;
}

TrackingResult track_views(const std::filesystem::path& manifest, const TrackerRequest& request) {
  const ViewSequence sequence = load_view_sequence(manifest);
  TrackingResult result = track_views(sequence.views, request);
  result.frame = sequence.frame;
  return result;
}

Scene to_scene(const TrackingResult& result, double min_weight) {
  Scene scene;
  scene.frame = is_scene_frame(result.frame) ? result.frame : "world";
  scene.table = result.table;
  for (const auto& tracked : result.objects) {
    Object object;
    object.name = "object_" + std::to_string(tracked.id);
    for (std::size_t k = 0; k < tracked.primitives.size(); ++k) {
      if (k == 0 || tracked.primitives[k].weight >= min_weight) {
        object.primitives.push_back(tracked.primitives[k].primitive);
      }
    }
    if (object.primitives.empty()) continue;
    scene.objects.push_back(std::move(object));
  }
  return scene;
}

}  // namespace primgrasp::perception
