#pragma once
/// Multi-view input of `primgrasp extract --views MANIFEST` and `primgrasp plan --views
/// MANIFEST`: the particle filter (perception/primitive_tracker.hpp) over a manifest of clouds
/// with camera poses, results in the manifest's world frame. The subcommands call these.
#include <nlohmann/json.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/primitive_tracker.hpp>
#include <primgrasp/perception/view_manifest.hpp>
#include <string>
#include <vector>

namespace primgrasp::cli {

/// Tracks the manifest's views and returns the JSON of `extract --views --json`:
///   { "frame": <manifest frame>, "units": "SI", "seed": <request.seed>, "views": N,
///     "timing_ms": { "tracking": total, "per_view": [ { "detection", "normals",
///                    "sensor_model", "resampling", "total" }, ... ] },
///     "table": { "normal": [..], "offset": d } (absent when none was found),
///     "objects": [ { "name": "object_<id>", "centroid": [..], "first_view": k,
///                    "primitives": [ { <scene-file primitive fields>, "weight": w,
///                                      "support": points, "views_seen": n }, ... ] } ] }
/// Primitives heaviest first (the first is the object's estimate); weights of an object sum
/// to 1. Throws InputError for a bad manifest or request (the CLI's exit status 2).
nlohmann::json tracked_views_json(const std::string& manifest,
                                  const perception::TrackerRequest& request = {});

/// The same tracking as a JSON object from a result already computed.
nlohmann::json tracking_result_json(const perception::TrackingResult& result,
                                    const perception::TrackerRequest& request);

/// The tracked objects of a manifest's views, for `plan --views`.
struct TrackedScene {
  /// In the manifest's world frame: each object with its hypotheses of weight >= min_weight
  /// (perception::to_scene).
  Scene scene;
  /// Per scene object, its estimate's particles as displacements of the estimate
  /// (perception::estimate_particle_displacements): the robust scoring's perturbed models.
  std::vector<std::vector<Eigen::Isometry3d>> particles;
};

/// Tracks the views of a manifest (load_view_sequence) into a TrackedScene.
TrackedScene tracked_views_scene(const perception::ViewSequence& sequence,
                                 const perception::TrackerRequest& request = {},
                                 double min_weight = 0.1);

/// One human-readable line per tracked primitive (object, type, weight, support, centre,
/// radius) for the aligned-table output of `extract --views` without --json.
std::string tracking_result_table(const perception::TrackingResult& result);

}  // namespace primgrasp::cli
