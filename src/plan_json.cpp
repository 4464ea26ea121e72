#include "plan_json.hpp"

#include <cmath>
#include <primgrasp/objects/scene.hpp>

namespace primgrasp::cli {

double clean(double value) { return std::abs(value) < 1e-12 ? 0.0 : value; }

namespace {

nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return nlohmann::json::array({clean(v.x()), clean(v.y()), clean(v.z())});
}

nlohmann::json table_json(const std::optional<Table>& table) {
  if (!table) return nullptr;
  return {{"normal", vector_json(table->normal)}, {"offset", clean(table->offset)}};
}

nlohmann::json header_json(const PlanInput& input, const HandModel& hand, std::uint64_t seed,
                           double planning_ms) {
  nlohmann::json out;
  out["hand"] = hand.name();
  out["seed"] = seed;
  out["units"] = "SI";
  out["timing_ms"] = {{"perception", input.perception_ms}, {"planning", planning_ms}};
  out["table"] = table_json(input.scene.table);
  return out;
}

}  // namespace

nlohmann::json grasp_json(const PlannedGrasp& grasp, int rank) {
  nlohmann::json out;
  out["rank"] = rank;
  out["method"] = grasp_method_name(grasp.method);
  out["pregrasp"] = pregrasp_name(grasp.pregrasp);
  const Eigen::Quaterniond q(grasp.pose.linear());
  out["pose"] = {{"position", vector_json(grasp.pose.translation())},
                 {"orientation", {clean(q.x()), clean(q.y()), clean(q.z()), clean(q.w())}}};
  out["approach"] = vector_json(grasp.approach);
  nlohmann::json dofs = nlohmann::json::object();
  for (const auto& [name, value] : grasp.dofs) dofs[name] = clean(value);
  out["dofs"] = dofs;
  nlohmann::json joints = nlohmann::json::object();
  for (const auto& [name, value] : grasp.joints) joints[name] = clean(value);
  out["joints"] = joints;
  out["quality"] = {{"epsilon", grasp.quality.epsilon},
                    {"volume", grasp.quality.volume},
                    {"force_closure", grasp.quality.force_closure}};
  nlohmann::json contacts = nlohmann::json::array();
  for (const Contact& c : grasp.contacts)
    contacts.push_back({{"link", c.link},
                        {"position", vector_json(c.position)},
                        {"normal", vector_json(c.normal)}});
  out["contacts"] = contacts;
  return out;
}

nlohmann::json plan_json(const PlanInput& input, const PlanResult& result, const HandModel& hand,
                         std::uint64_t seed,
                         const std::vector<std::vector<nlohmann::json>>* lifts) {
  nlohmann::json out = header_json(input, hand, seed, result.planning_ms);
  out["objects"] = nlohmann::json::array();
  for (std::size_t o = 0; o < result.objects.size(); ++o) {
    const ObjectPlan& plan = result.objects[o];
    const Object& object = input.scene.objects[o];
    nlohmann::json primitives = nlohmann::json::array();
    for (std::size_t p = 0; p < object.primitives.size(); ++p) {
      nlohmann::json primitive = primitive_to_json(object.primitives[p]);
      if (o < input.inliers.size() && p < input.inliers[o].size())
        primitive["inliers"] = input.inliers[o][p];
      primitives.push_back(primitive);
    }
    nlohmann::json grasps = nlohmann::json::array();
    for (std::size_t g = 0; g < plan.grasps.size(); ++g) {
      grasps.push_back(grasp_json(plan.grasps[g], static_cast<int>(g) + 1));
      if (lifts) grasps.back()["lift"] = (*lifts)[o][g];
    }
    out["objects"].push_back({{"name", plan.name}, {"primitives", primitives}, {"grasps", grasps}});
  }
  return out;
}

nlohmann::json compare_json(const PlanInput& input, const Comparison& comparison,
                            const HandModel& hand, std::uint64_t seed) {
  nlohmann::json out = header_json(input, hand, seed, comparison.planning_ms);
  out["objects"] = nlohmann::json::array();
  for (const ObjectComparison& row : comparison.objects) {
    nlohmann::json object;
    object["name"] = row.name;
    object["heuristic"] = row.heuristic
                              ? grasp_json(*row.heuristic, static_cast<int>(row.beat_heuristic) + 1)
                              : nlohmann::json(nullptr);
    object["heuristic_failure"] = row.heuristic_failure;
    object["planner_best"] =
        row.planner_best ? grasp_json(*row.planner_best, 1) : nlohmann::json(nullptr);
    object["planner_grasps"] = row.planner_grasps;
    object["beat_heuristic"] = row.beat_heuristic;
    out["objects"].push_back(object);
  }
  return out;
}

}  // namespace primgrasp::cli
