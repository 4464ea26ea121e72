#pragma once
/// Tracking and validating primitives over several views with known camera poses
/// (docs/design.md 3.7, thesis 4.3): a particle filter with one group of particles per primitive
/// hypothesis, new hypotheses from RANSAC (extract()) for objects not yet held.
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/particle_filter.hpp>
#include <primgrasp/perception/perception_request.hpp>
#include <primgrasp/perception/sensor_model.hpp>
#include <primgrasp/perception/view_manifest.hpp>
#include <string>
#include <vector>

namespace primgrasp::perception {

/// Options of the tracker. Lengths in metres, angles in radians.
struct TrackerRequest {
  /// Particles per group (per primitive hypothesis), >= 1. Each group keeps this many: groups
  /// of one object compete through their weights, not by taking each other's particles.
  int particles_per_group = 500;
  /// Spread of a new group around the RANSAC primitive (particle 0 is the primitive itself).
  ParticleNoise initial_noise{2e-3, 0.03, 1e-3, 0.01};
  /// Motion-model noise added to every particle at each new view (the pose is not exact).
  /// Small: it also sets how finely the particles sample the optimum, and so the estimate's
  /// accuracy (0.5 mm, 0.3 deg, 0.2 mm, 0.17 deg).
  ParticleNoise motion_noise{5e-4, 5e-3, 2e-4, 3e-3};
  /// The sensor model's support test (thesis 4.3.2). inlier_distance is below perception's 5 mm:
  /// the views' noise (about 1-2 mm at 1 m) fits within 3 mm, and a tighter band keeps a
  /// neighbouring surface (the bottle's shoulder) out of a cylinder's support.
  SupportThresholds support{0.003, 0.44};
  /// How supporting points score (Quadratic: closer points count more; Count: the thesis).
  SupportKernel kernel = SupportKernel::Quadratic;
  /// Extents (docs/design.md 3.6) follow the views: after each view in which a cylinder or cone
  /// group is seen, its height (cone: offset and height) becomes the extent along the axis of
  /// the points that support its best particle lengthened by this much at both ends (m, >= 0),
  /// so an extent can grow as well as shrink; 0 keeps the extents of RANSAC.
  double extent_margin = 0.02;
  /// A cylinder or cone whose axis is within this angle of the table normal (rad) and whose
  /// lower end is within table_gap (m) of the table is extended down to it, as extract() does.
  double standing_angle = 0.26;
  double table_gap = 0.02;
  /// Exponent scale of the tempered normalisation (group_weights()): 0 weighs every supported
  /// particle alike, 1 gives a particle sqrt(best) points short 1/e of the best's weight, the
  /// default 2 half that shortfall (a sharper posterior, measured more accurate on rendered
  /// sequences). >= 0.
  double selectivity = 2.0;
  /// A group with fewer supporting points than this (best particle) counts as not seen in the
  /// view (out of view or occluded): its particles and weight are kept as they were. >= 1.
  int min_support = 15;
  /// Exclusive support: the fraction of a group's points (its best particle's) that no group
  /// of the same object with more support explains too. A group below exclusive_min weighs 0
  /// in the view (it explains nothing another hypothesis does not: a plane patch on a
  /// cylinder, a duplicate); from exclusive_min to exclusive_full its weight rises linearly to
  /// full. 0 <= exclusive_min < exclusive_full <= 1.
  double exclusive_min = 0.25;
  double exclusive_full = 0.6;
  /// A group whose share of its object's weight stays below drop_weight for drop_after views
  /// in which it was seen is removed. drop_weight in [0, 1), drop_after >= 1.
  double drop_weight = 0.05;
  int drop_after = 2;
  /// Normals of the view's points near the particles. An organized cloud: PCA over the pixel
  /// window of organized_normals() (half_window = 2: 25 neighbours); else (or when
  /// organized_normals is false) k-nearest-neighbour PCA (estimate_normals()) over this many
  /// neighbours (>= 3).
  bool organized_normals = true;
  int normal_neighbours = 25;
  /// Points this far outside a group's bounding box still enter its normals' neighbourhoods
  /// (m, >= 0): normals at the region's edge are then as good as inside.
  double normal_margin = 0.02;
  /// RANSAC (extract()) for new objects runs on view 0 and then on every k-th view (k >= 1);
  /// 0 runs it on the first view only.
  int detect_every = 1;
  /// A detected object is new when the centroid of its primitives (inlier-weighted, world
  /// frame) is farther than this from every tracked object's centroid (m, > 0).
  double match_distance = 0.05;
  /// Whether RANSAC boxes become box groups; false drops them (their faces then come as
  /// planes when request.perception.fit_boxes is false).
  bool track_boxes = true;
  /// The RANSAC of new hypotheses (its seed is mixed with the view's number).
  PerceptionRequest perception;
  /// Seeds the filter's one std::mt19937_64 (noise, resampling): same views + seed -> same
  /// estimates, at any thread count.
  unsigned long long seed = 1;
  /// Threads for the normals and the sensor model; 0 = all hardware threads.
  int threads = 0;
};

/// Throws InputError naming the first field that breaks its rule.
void validate(const TrackerRequest& request);

/// One hypothesis of an object: its group's best particle.
struct TrackedPrimitive {
  Primitive primitive;  ///< world frame
  /// Share of the object's weight (the group's normalised particle weights summed); the
  /// shares of one object sum to 1.
  double weight = 0.0;
  int support = 0;          ///< points of the last view in which it was seen that support it
  int views_seen = 0;       ///< views in which it was seen (best support >= min_support)
  int group = 0;            ///< the group's id, unique within the tracker
  bool from_ransac = true;  ///< false when added with add_hypothesis()
};

struct TrackedObject {
  int id = 0;  ///< unique within the tracker, in order of appearance
  /// Heaviest first: primitives[0] is the estimate of the object (its best particle).
  std::vector<TrackedPrimitive> primitives;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< world frame, weight-averaged
  int first_view = 0;                                  ///< the view that created it
};

/// Wall-clock milliseconds of one update (for logs and benchmarks; never asserted).
struct TrackerTimes {
  double detection = 0.0;  ///< extract() for new objects (0 when not run)
  double normals = 0.0;
  double sensor_model = 0.0;
  double resampling = 0.0;  ///< normalisation, resampling and the motion model's noise
  double total = 0.0;
  int near_points = 0;  ///< points of the view near some particle (normals, sensor model)
};

/// The tracker of a sequence of views. Holds per-call state only; the request is copied.
/// Not thread-safe (one tracker per sequence); the work inside an update uses request.threads.
/// Its groups of particles and the filter's random state live in a private implementation.
class PrimitiveTracker {
 public:
  /// Throws InputError when the request breaks a rule.
  explicit PrimitiveTracker(TrackerRequest request = {});
  PrimitiveTracker(const PrimitiveTracker& other);  ///< a copy continues the same sequence
  PrimitiveTracker(PrimitiveTracker&& other) noexcept;
  PrimitiveTracker& operator=(const PrimitiveTracker& other);
  PrimitiveTracker& operator=(PrimitiveTracker&& other) noexcept;
  ~PrimitiveTracker();

  /// One view as robot code gets it: the cloud in the camera frame and the camera pose in the
  /// world. Runs the motion model (from the previous pose), RANSAC for new objects when due,
  /// the sensor model, normalisation and resampling. Throws InputError on a non-finite or
  /// non-rigid pose.
  void update(const Cloud& cloud_in_camera, const Eigen::Isometry3d& T_world_camera);

  /// Adds a hypothesis (world frame) to an object (by id), as a new group of particles spread
  /// by initial_noise around it, or to a new object when object_id is absent; weighed from the
  /// next update on. Returns the object's id. Throws InputError for an unknown id or an
  /// invalid primitive. For tests (an injected false hypothesis) and for callers with a prior.
  int add_hypothesis(const Primitive& primitive_in_world, std::optional<int> object_id = {});

  /// Per object its hypotheses' best particles in the world frame with their weights; objects
  /// in order of appearance. Empty before the first update.
  std::vector<TrackedObject> estimates() const;

  /// The table of the last view in which RANSAC found one, world frame.
  std::optional<Table> table() const;

  int views() const;
  const TrackerTimes& last_times() const;

  /// All particles of a group (world frame), for inspection; empty for an unknown id.
  std::vector<Primitive> particles(int group) const;

 private:
  struct State;
  std::unique_ptr<State> state_;  ///< never null, except in a moved-from tracker
};

/// The tracker's outcome over a sequence, world frame.
struct TrackingResult {
  std::string frame = "world";  ///< the world frame's name (the manifest's "frame")
  std::optional<Table> table;   ///< the table of the last view in which it was found
  std::vector<TrackedObject> objects;
  std::vector<TrackerTimes> times;  ///< per view
};

/// Feeds the views in order to one PrimitiveTracker.
TrackingResult track_views(const std::vector<View>& views, const TrackerRequest& request = {});

/// The same with the caller's tracker, left after the last view so that its particles()
/// can be read (plan --views: the robust scoring's perturbed models).
TrackingResult track_views(const std::vector<View>& views, PrimitiveTracker& tracker);

/// load_view_sequence() then track_views(); the result carries the manifest's frame name.
TrackingResult track_views(const std::filesystem::path& manifest,
                           const TrackerRequest& request = {});

/// The tracked objects as a Scene in the world frame ("object_0", ... by id), with the table.
/// Its frame is the result's when that is a scene frame (kSceneFrames: "world", "table", ...),
/// else "world", so that save_scene() writes a file load_scene() reads back. Each object
/// holds its hypotheses of weight >= min_weight (the estimate always), so a
/// planner does not grasp a rejected one. Objects without primitives are left out.
Scene to_scene(const TrackingResult& result, double min_weight = 0.1);

}  // namespace primgrasp::perception
