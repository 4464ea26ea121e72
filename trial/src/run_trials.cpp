#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/seed_mix.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/physics/settle_scene.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <primgrasp/trial/run_trials.hpp>
#include <random>
#include <sstream>
#include <utility>

namespace primgrasp::trial {

namespace {

using Eigen::Vector3d;

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok)
    throw InputError("TrialRequest." + field + ": must be " + rule + ", got " + number(value));
}

/// The seed of one step (`purpose`) of one trial.
std::uint64_t trial_seed(std::uint64_t seed, std::size_t object, int trial, std::uint64_t purpose) {
  return mix_seed(mix_seed(mix_seed(seed) ^ object) ^ static_cast<std::uint64_t>(trial)) ^
         mix_seed(purpose);
}

/// Uniform in [0, 1) from the generator's raw bits (the standard distributions' algorithms
/// differ between libraries; this keeps the trials the same everywhere).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform_pm(std::mt19937_64& rng, double bound) {
  return bound * (2.0 * uniform01(rng) - 1.0);
}

enum Purpose : std::uint64_t {
  kCamera = 1,
  kNoise,
  kPerception,
  kPlan,
  kHeuristicError,
  kPlannerError,
  kVerify
};

/// The truth scene reduced to its table and one object: what the camera sees and the physics
/// simulates in one trial.
Scene alone(const Scene& truth, std::size_t object) {
  Scene scene;
  scene.frame = truth.frame;
  scene.table = truth.table;
  scene.objects = {truth.objects[object]};
  return scene;
}

/// Two unit vectors spanning the table plane.
std::pair<Vector3d, Vector3d> table_axes(const Vector3d& up) {
  Vector3d x = Vector3d::UnitX() - Vector3d::UnitX().dot(up) * up;
  if (x.norm() < 1e-6) x = Vector3d::UnitY() - Vector3d::UnitY().dot(up) * up;
  x.normalize();
  return {x, up.cross(x)};
}

Eigen::Isometry3d camera_pose(const Vector3d& center, const Vector3d& up,
                              const ViewpointRequest& view, std::mt19937_64& rng) {
  const auto [x, y] = table_axes(up);
  const double azimuth = view.azimuth + uniform_pm(rng, view.azimuth_jitter);
  const double distance = view.distance + uniform_pm(rng, view.distance_jitter);
  const double height = view.height + uniform_pm(rng, view.height_jitter);
  const Vector3d target =
      center + uniform_pm(rng, view.target_jitter) * x + uniform_pm(rng, view.target_jitter) * y;
  const Vector3d position =
      target + distance * (std::cos(azimuth) * x + std::sin(azimuth) * y) + height * up;
  return look_at(position, target, up);
}

/// The perceived objects whose points' centroid lies within request.match_distance of the
/// true body's centre, horizontally in the truth frame: the pieces perception made of the true
/// object (the trial renders it alone on the table).
std::vector<int> matching_objects(const perception::PerceptionResult& perceived,
                                  const perception::Cloud& cloud,
                                  const Eigen::Isometry3d& T_truth_camera,
                                  const Vector3d& true_center, const Vector3d& up,
                                  double match_distance) {
  std::vector<int> matches;
  for (std::size_t i = 0; i < perceived.objects.size(); ++i) {
    if (perceived.objects[i].indices.empty()) continue;
    Vector3d centroid = Vector3d::Zero();
    for (const int k : perceived.objects[i].indices)
      centroid += cloud.points[static_cast<std::size_t>(k)].getVector3fMap().cast<double>();
    centroid =
        T_truth_camera * (centroid / static_cast<double>(perceived.objects[i].indices.size()));
    Vector3d offset = centroid - true_center;
    offset -= offset.dot(up) * up;
    if (offset.norm() < match_distance) matches.push_back(static_cast<int>(i));
  }
  return matches;
}

/// Of the matching pieces with primitives, the one with the most points: the robot grasps the
/// body of the object, not a bottle's neck that segmentation cut off at the shoulder. -1 when
/// none has primitives.
int largest_object(const perception::PerceptionResult& perceived, const std::vector<int>& matches) {
  int best = -1;
  std::size_t most = 0;
  for (const int i : matches) {
    const perception::DetectedObject& piece = perceived.objects[static_cast<std::size_t>(i)];
    if (!piece.primitives.empty() && (best < 0 || piece.indices.size() > most)) {
      best = i;
      most = piece.indices.size();
    }
  }
  return best;
}

/// Every point perception put in an object (camera frame), owned by the planned target (0)
/// when its piece is one of the true object's `parts`, else by no planned object (-1): the
/// planner avoids the parts' points the target's primitives do not explain (a bottle's neck
/// beside its body's cylinder) and everything else seen, as `primgrasp plan CLOUD` does with
/// the cloud it perceives.
std::shared_ptr<const ObservedPoints> observed_points(const perception::PerceptionResult& perceived,
                                                      const perception::Cloud& cloud,
                                                      const std::vector<int>& parts) {
  auto observed = std::make_shared<ObservedPoints>();
  for (std::size_t c = 0; c < perceived.objects.size(); ++c) {
    const bool part = std::find(parts.begin(), parts.end(), static_cast<int>(c)) != parts.end();
    for (const int i : perceived.objects[c].indices) {
      const pcl::PointXYZ& p = cloud.points[static_cast<std::size_t>(i)];
      observed->points.emplace_back(p.x, p.y, p.z);
      observed->owner.push_back(part ? 0 : -1);
    }
  }
  return observed;
}

LiftRequest trial_lift(const TrialRequest& request) {
  LiftRequest lift = request.lift;
  lift.object = 0;
  if (request.plan.mu) lift.mu = request.plan.mu;
  return lift;
}

/// Executes one method's planned grasp (truth frame) with its positioning error in physics.
TrialGrasp execute(std::optional<PlannedGrasp> planned, const std::string& failure,
                   const Scene& world, const HandModel& hand, const TrialRequest& request,
                   std::uint64_t error_seed) {
  TrialGrasp out;
  if (!planned) {
    out.failure = failure;
    return out;
  }
  out.executed = with_sampled_positioning_error(*planned, request.positioning_error, error_seed);
  out.planned = std::move(planned);
  out.lift = check_grasp(world, hand, *out.executed, trial_lift(request));
  return out;
}

/// Verified selection on the perceived scene `seen` (camera frame, the target alone with the
/// table): the robot checks the planner's grasps on what it believes, never on the truth.
/// Returns the chosen grasp (camera frame) and fills the run's verification fields.
std::optional<PlannedGrasp> verified_choice(const Scene& seen,
                                            const std::vector<PlannedGrasp>& ranked,
                                            const HandModel& hand, const TrialRequest& request,
                                            std::size_t object, TrialRun& run) {
  if (ranked.empty()) return std::nullopt;
  VerifyRequest verify = *request.verify;
  verify.seed = trial_seed(request.seed, object, run.trial, kVerify);
  verify.lift = trial_lift(request);
  verify.threads = 1;  // trials are the parallel unit
  const VerifiedSelection selection = select_verified(seen, hand, ranked, verify);
  for (const VerifiedCandidate& c : selection.candidates) run.verified_held.push_back(c.held);
  run.verified_rank = selection.chosen;
  return ranked[selection.chosen];
}

std::vector<std::string> union_of_types(const std::vector<TrialRun>& runs) {
  std::vector<std::string> types;
  for (const TrialRun& run : runs)
    for (const Primitive& p : run.primitives) {
      const std::string type = type_name(p);
      if (std::find(types.begin(), types.end(), type) == types.end()) types.push_back(type);
    }
  return types;
}

void check_truth(const Scene& truth) {
  if (!truth.table)
    throw InputError("truth scene: needs a table (the camera sees it, the object rests on it)");
  if (truth.objects.empty()) throw InputError("truth scene: has no objects");
  for (const Object& o : truth.objects)
    if (o.primitives.empty() && !o.mesh)
      throw InputError("truth scene: object '" + o.name + "' has neither primitives nor a mesh");
}

}  // namespace

void validate(const TrialRequest& r) {
  require(r.trials >= 1, "trials", ">= 1", r.trials);
  require(r.threads >= 0, "threads", ">= 0 (0: all cores)", r.threads);
  require(std::isfinite(r.match_distance) && r.match_distance > 0, "match_distance", "positive",
          r.match_distance);
  const ViewpointRequest& v = r.viewpoint;
  require(std::isfinite(v.height) && v.height > 0, "viewpoint.height", "positive", v.height);
  require(std::isfinite(v.distance) && v.distance > 0, "viewpoint.distance", "positive",
          v.distance);
  require(std::isfinite(v.azimuth), "viewpoint.azimuth", "finite", v.azimuth);
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"viewpoint.height_jitter", v.height_jitter},
        {"viewpoint.distance_jitter", v.distance_jitter},
        {"viewpoint.azimuth_jitter", v.azimuth_jitter},
        {"viewpoint.target_jitter", v.target_jitter},
        {"positioning_error.distance", r.positioning_error.distance},
        {"positioning_error.angle", r.positioning_error.angle}})
    require(std::isfinite(value) && value >= 0, name, ">= 0", value);
  validate(r.intrinsics, "TrialRequest.intrinsics");
  validate(r.noise, "TrialRequest.noise");
  validate(r.plan);
  validate(r.lift);
  if (r.verify) validate(*r.verify);
  validate(r.settling);
}

PlannedGrasp transformed(const PlannedGrasp& grasp, const Eigen::Isometry3d& T) {
  PlannedGrasp out = grasp;
  out.pose = T * grasp.pose;
  out.approach = T.linear() * grasp.approach;
  for (Contact& c : out.contacts) {
    c.position = T * c.position;
    c.normal = T.linear() * c.normal;
    c.tangent = T.linear() * c.tangent;
  }
  return out;
}

namespace {

/// The hand-mounted camera's noisy view of `world` for one trial: the camera pose and cloud
/// seed into `run`, with the count of points it returned.
RenderedCloud render_trial_view(const Scene& world, const Vector3d& center, const Vector3d& up,
                                std::size_t object, int trial, const TrialRequest& request,
                                TrialRun& run) {
  std::mt19937_64 camera_rng(trial_seed(request.seed, object, trial, kCamera));
  run.T_truth_camera = camera_pose(center, up, request.viewpoint, camera_rng);
  RenderRequest render_request;
  render_request.intrinsics = request.intrinsics;
  render_request.noise_model = request.noise;
  render_request.T_scene_camera = run.T_truth_camera;
  render_request.seed = run.cloud_seed = trial_seed(request.seed, object, trial, kNoise);
  render_request.threads = 1;  // trials are the parallel unit
  RenderedCloud rendered = render(world, render_request);
  for (const pcl::PointXYZ& p : rendered.cloud.points)
    if (std::isfinite(p.z)) ++run.cloud_points;
  return rendered;
}

/// Records that perception gave nothing to plan for, and why, as both methods' failure.
void fail_perception(const std::string& why, TrialRun& run) {
  run.perception_failure = why;
  // The verified column too: its row would otherwise say nothing (it is written only when
  // TrialRequest::verify is set).
  run.heuristic.failure = run.planner.failure = run.verified.failure = "perception: " + why;
}

/// What the robot believes: the scene of the perceived object `match` alone (with the table),
/// named as the true object; nullopt when to_scene left it out (it has no primitive).
std::optional<Scene> believed_scene(const perception::PerceptionResult& perceived, int match,
                                    const std::string& name) {
  const perception::PerceivedScene seen_objects = perception::to_scene(perceived);
  Scene seen = seen_objects.scene;
  const auto found = std::find(seen_objects.detected_object.begin(),
                               seen_objects.detected_object.end(), static_cast<std::size_t>(match));
  if (found == seen_objects.detected_object.end()) return std::nullopt;
  Object target =
      seen.objects[static_cast<std::size_t>(found - seen_objects.detected_object.begin())];
  target.name = name;
  seen.objects = {std::move(target)};
  return seen;
}

/// Each method's best grasp (and the verified choice) executed with the robot's positioning
/// error on the true `world`, into `run`.
void execute_methods(const Scene& seen, const ObjectPlan& planned, const Scene& world,
                     std::size_t object, int trial, const HandModel& hand,
                     const TrialRequest& request, TrialRun& run) {
  std::optional<PlannedGrasp> heuristic, planner;
  if (planned.heuristic) heuristic = transformed(*planned.heuristic, run.T_truth_camera);
  std::vector<PlannedGrasp> ranked;  // the planner's grasps, best first, camera frame
  for (const PlannedGrasp& g : planned.grasps)
    if (g.method == GraspMethod::Planner) ranked.push_back(g);
  if (!ranked.empty()) planner = transformed(ranked.front(), run.T_truth_camera);
  run.heuristic = execute(heuristic, "heuristic: " + planned.heuristic_failure, world, hand,
                          request, trial_seed(request.seed, object, trial, kHeuristicError));
  run.planner = execute(planner, "planner: no force-closure grasp", world, hand, request,
                        trial_seed(request.seed, object, trial, kPlannerError));
  if (!request.verify) return;
  std::optional<PlannedGrasp> chosen = verified_choice(seen, ranked, hand, request, object, run);
  // The planner's error seed: the two columns differ only by the choice, and where the
  // choice is the planner's best the outcome is the planner's (check_grasp is deterministic).
  if (chosen && run.verified_rank == 0)
    run.verified = run.planner;
  else
    run.verified =
        execute(chosen ? std::optional<PlannedGrasp>(transformed(*chosen, run.T_truth_camera))
                       : std::nullopt,
                "planner: no force-closure grasp", world, hand, request,
                trial_seed(request.seed, object, trial, kPlannerError));
}

}  // namespace

TrialRun run_trial(const Scene& truth, std::size_t object, int trial, const HandModel& hand,
                   const TrialRequest& request) {
  validate(request);
  check_truth(truth);
  if (object >= truth.objects.size())
    throw InputError("run_trial: object " + std::to_string(object) + " is out of range (" +
                     std::to_string(truth.objects.size()) + " objects)");
  const Vector3d up = truth.table->normal;

  TrialRun run;
  run.trial = trial;
  // The camera must see the object where physics has it: a true scene need not give it in a
  // pose it rests in (the cuddly toy rocks), so it first comes to rest on the table alone.
  Scene world = alone(truth, object);
  if (request.settle) {
    const SettleResult settled = settle_scene(world, request.settling);
    world = settled.scene;
    run.settle_moved = settled.objects.front().moved;
    run.settle_turned = settled.objects.front().turned;
  }
  const Vector3d center = bounds(collision_mesh(world.objects.front())).center();
  const RenderedCloud rendered = render_trial_view(world, center, up, object, trial, request, run);

  perception::PerceptionRequest perception_request = request.perception;
  perception_request.seed = run.perception_seed =
      trial_seed(request.seed, object, trial, kPerception);
  perception_request.threads = 1;
  const perception::PerceptionResult perceived =
      perception::extract(rendered.cloud, perception_request);
  const std::vector<int> matches = matching_objects(perceived, rendered.cloud, run.T_truth_camera,
                                                    center, up, request.match_distance);
  run.perceived_parts = static_cast<int>(matches.size());
  const int match = largest_object(perceived, matches);
  if (match < 0) {
    fail_perception(
        !perceived.reason.empty()
            ? perceived.reason
            : "no perceived object within " + number(request.match_distance) + " m of the true one",
        run);
    return run;
  }
  for (const perception::DetectedPrimitive& p :
       perceived.objects[static_cast<std::size_t>(match)].primitives) {
    run.primitives.push_back(primgrasp::transformed(p.primitive, run.T_truth_camera));
    run.inliers.push_back(p.inliers);
  }
  const std::optional<Scene> seen = believed_scene(perceived, match, truth.objects[object].name);
  if (!seen) {
    fail_perception("the matched object has no primitive", run);
    return run;
  }

  PlanRequest plan_request = request.plan;
  if (request.verify) plan_request.top_k = std::max(plan_request.top_k, request.verify->candidates);
  plan_request.method = PlanMethod::Both;
  plan_request.threads = 1;
  if (request.observed_obstacles)
    plan_request.observed = observed_points(perceived, rendered.cloud, matches);
  const ObjectPlan planned = plan(*seen, hand, plan_request).objects.front();
  execute_methods(*seen, planned, world, object, trial, hand, request, run);
  return run;
}

TrialResult run_trials(const Scene& truth, const HandModel& hand, const TrialRequest& request) {
  validate(request);
  check_truth(truth);
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n_objects = truth.objects.size();
  const std::size_t n_trials = static_cast<std::size_t>(request.trials);
  std::vector<TrialRun> runs(n_objects * n_trials);
  tbb::task_arena arena(request.threads > 0 ? request.threads : tbb::task_arena::automatic);
  // Each object comes to rest once, not once per trial (run_trial's settle, the same result:
  // settle_scene is deterministic), then the trials run on the settled truth.
  Scene settled = truth;
  std::vector<SettledObject> motions(n_objects);
  TrialRequest trial_request = request;
  if (request.settle) {
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, n_objects, [&](std::size_t i) {
        const SettleResult rest = settle_scene(alone(truth, i), request.settling);
        settled.objects[i] = rest.scene.objects.front();
        motions[i] = rest.objects.front();
      });
    });
    trial_request.settle = false;
  }
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t j = range.begin(); j != range.end(); ++j) {
                          runs[j] = run_trial(settled, j / n_trials, static_cast<int>(j % n_trials),
                                              hand, trial_request);
                          runs[j].settle_moved = motions[j / n_trials].moved;
                          runs[j].settle_turned = motions[j / n_trials].turned;
                        }
                      });
  });
  TrialResult result;
  for (std::size_t i = 0; i < n_objects; ++i) {
    ObjectTrials trials;
    trials.name = truth.objects[i].name;
    trials.object = i;
    trials.runs.assign(
        std::make_move_iterator(runs.begin() + static_cast<long>(i * n_trials)),
        std::make_move_iterator(runs.begin() + static_cast<long>((i + 1) * n_trials)));
    for (const TrialRun& run : trials.runs) {
      trials.held_heuristic += run.heuristic.held() ? 1 : 0;
      trials.held_planner += run.planner.held() ? 1 : 0;
      trials.held_verified += run.verified.held() ? 1 : 0;
    }
    trials.primitives_found = union_of_types(trials.runs);
    result.objects.push_back(std::move(trials));
  }
  result.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace primgrasp::trial
