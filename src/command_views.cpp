#include "command_views.hpp"

#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/particle_displacements.hpp>

#include "output.hpp"

namespace primgrasp::cli {

namespace {

std::vector<double> vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json times_json(const perception::TrackerTimes& t) {
  return {{"detection", t.detection},
          {"normals", t.normals},
          {"sensor_model", t.sensor_model},
          {"resampling", t.resampling},
          {"total", t.total}};
}

// The point a person looks for first: centre (or apex) and the size that matters.
std::pair<Eigen::Vector3d, double> centre_and_size(const Primitive& primitive) {
  if (const auto* s = std::get_if<Sphere>(&primitive)) return {s->center, s->radius};
  if (const auto* c = std::get_if<Cylinder>(&primitive)) return {c->center, c->radius};
  if (const auto* c = std::get_if<Cone>(&primitive)) return {c->apex, c->half_angle};
  if (const auto* b = std::get_if<Box>(&primitive)) return {b->center, b->size.maxCoeff()};
  const auto& p = std::get<PlanePatch>(primitive);
  return {p.center, std::max(p.width, p.height)};
}

}  // namespace

nlohmann::json tracking_result_json(const perception::TrackingResult& result,
                                    const perception::TrackerRequest& request) {
  nlohmann::json json;
  json["frame"] = result.frame;
  json["units"] = "SI";
  json["seed"] = request.seed;
  json["views"] = result.times.size();
  double total = 0.0;
  nlohmann::json per_view = nlohmann::json::array();
  for (const auto& t : result.times) {
    total += t.total;
    per_view.push_back(times_json(t));
  }
  json["timing_ms"] = {{"tracking", total}, {"per_view", per_view}};
  if (result.table) {
    json["table"] = {{"normal", vec(result.table->normal)}, {"offset", result.table->offset}};
  }
  json["objects"] = nlohmann::json::array();
  for (const auto& object : result.objects) {
    nlohmann::json entry;
    entry["name"] = "object_" + std::to_string(object.id);
    entry["centroid"] = vec(object.centroid);
    entry["first_view"] = object.first_view;
    entry["primitives"] = nlohmann::json::array();
    for (const auto& tracked : object.primitives) {
      nlohmann::json primitive = primitive_to_json(tracked.primitive);
      primitive["weight"] = tracked.weight;
      primitive["support"] = tracked.support;
      primitive["views_seen"] = tracked.views_seen;
      entry["primitives"].push_back(std::move(primitive));
    }
    json["objects"].push_back(std::move(entry));
  }
  return json;
}

nlohmann::json tracked_views_json(const std::string& manifest,
                                  const perception::TrackerRequest& request) {
  return tracking_result_json(perception::track_views(manifest, request), request);
}

TrackedScene tracked_views_scene(const perception::ViewSequence& sequence,
                                 const perception::TrackerRequest& request, double min_weight) {
  perception::PrimitiveTracker tracker(request);
  perception::TrackingResult result = perception::track_views(sequence.views, tracker);
  result.frame = sequence.frame;
  return {perception::to_scene(result, min_weight),
          perception::estimate_particle_displacements(result, tracker)};
}

std::string tracking_result_table(const perception::TrackingResult& result) {
  Table table({"object", "primitive", "weight", "support", "views",
               "centre/apex (" + result.frame + ")", "radius/size"});
  for (const auto& object : result.objects) {
    for (const auto& tracked : object.primitives) {
      const auto [centre, size] = centre_and_size(tracked.primitive);
      table.add_row({"object_" + std::to_string(object.id), type_name(tracked.primitive),
                     fixed(tracked.weight, 3), std::to_string(tracked.support),
                     std::to_string(tracked.views_seen), fixed(vec(centre)), fixed(size)});
    }
  }
  return table.str();
}

}  // namespace primgrasp::cli
