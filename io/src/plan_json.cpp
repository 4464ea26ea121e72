#include <cmath>
#include <primgrasp/io/plan_json.hpp>
#include <primgrasp/objects/scene.hpp>

namespace primgrasp {

double json_number(double value) { return std::abs(value) < 1e-12 ? 0.0 : value; }

std::string grasp_id(const std::string& object_name, int rank) {
  return object_name + "/" + std::to_string(rank);
}

std::string no_grasp_reason(const ObjectPlan& plan) {
  if (!plan.grasps.empty()) return "";
  if (plan.heuristic_failure.empty()) return plan.planner_failure;
  if (plan.planner_failure.empty()) return plan.heuristic_failure;
  return "planner: " + plan.planner_failure + "; heuristic: " + plan.heuristic_failure;
}

namespace {

nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return nlohmann::json::array({json_number(v.x()), json_number(v.y()), json_number(v.z())});
}

nlohmann::json pose_json(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  return {{"position", vector_json(pose.translation())},
          {"orientation",
           {json_number(q.x()), json_number(q.y()), json_number(q.z()), json_number(q.w())}}};
}

nlohmann::json table_json(const std::optional<Table>& table) {
  if (!table) return nullptr;
  return {{"normal", vector_json(table->normal)}, {"offset", json_number(table->offset)}};
}

nlohmann::json header_json(const PlanInput& input, const HandModel& hand, std::uint64_t seed,
                           double planning_ms) {
  nlohmann::json out;
  out["hand"] = hand.name();
  out["flange_link"] = hand.flange_link();
  out["seed"] = seed;
  out["units"] = "SI";
  if (!input.file.empty()) {
    static const char* kinds[] = {"scene", "mesh", "cloud"};
    out["input"] = {{"file", input.file.string()},
                    {"kind", kinds[static_cast<int>(input.kind)]},
                    {"units", input.millimetres ? "mm" : "m"}};
  }
  out["frame"] = input.scene.frame;
  out["timing_ms"] = {{"perception", input.perception_ms}, {"planning", planning_ms}};
  out["table"] = table_json(input.scene.table);
  return out;
}

}  // namespace

nlohmann::json grasp_json(const PlannedGrasp& grasp, const std::string& object_name, int rank,
                          const HandModel& hand) {
  nlohmann::json out;
  out["id"] = grasp_id(object_name, rank);
  out["rank"] = rank;
  out["method"] = grasp_method_name(grasp.method);
  out["pregrasp"] = pregrasp_name(grasp.pregrasp);
  out["pose"] = pose_json(grasp.pose);
  out["tcp_pose"] = pose_json(grasp.pose * hand.T_palm_tcp());
  out["flange_pose"] = pose_json(grasp.pose * hand.T_palm_flange());
  out["approach"] = vector_json(grasp.approach);
  out["approach_travel"] = json_number(grasp.approach_travel);
  nlohmann::json dofs = nlohmann::json::object();
  for (const auto& [name, value] : grasp.dofs) dofs[name] = json_number(value);
  out["dofs"] = dofs;
  nlohmann::json joints = nlohmann::json::object();
  for (const auto& [name, value] : grasp.joints) joints[name] = json_number(value);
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
  // Only with an obstacle: a plan with nothing to avoid keeps its JSON.
  if (std::isfinite(grasp.clearance)) out["clearance_m"] = json_number(grasp.clearance);
  // Only with robust ranking (PlanRequest::robustness): a nominal plan keeps its JSON.
  if (grasp.robustness) {
    out["p_force_closure"] = grasp.robustness->p_force_closure;
    out["epsilon_q25"] = grasp.robustness->epsilon_q25;
    out["robust_samples"] = grasp.robustness->samples;
    out["robust_failed"] = grasp.robustness->failed;
    out["robust_shortlisted"] = grasp.robustness->shortlisted;
  }
  return out;
}

namespace {

/// Only with robust ranking: where an object's perturbed models came from, and the spread
/// they were drawn with (robust_spread: metres and radians) unless they are particles.
void add_robust_source(nlohmann::json& object, const std::string& source,
                       const std::optional<RobustSpread>& spread) {
  if (source.empty()) return;
  object["robust_source"] = source;
  if (!spread) return;
  const Eigen::Vector3d& p = spread->position_sigma;
  object["robust_spread"] = {{"position_sigma", {p.x(), p.y(), p.z()}},
                             {"angle_sigma", spread->angle_sigma},
                             {"size_sigma", spread->size_sigma}};
}

}  // namespace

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
      grasps.push_back(grasp_json(plan.grasps[g], plan.name, static_cast<int>(g) + 1, hand));
      if (lifts) grasps.back()["lift"] = (*lifts)[o][g];
    }
    out["objects"].push_back({{"name", plan.name},
                              {"primitives", primitives},
                              {"grasps", grasps},
                              {"no_grasp_reason", no_grasp_reason(plan)}});
    add_robust_source(out["objects"].back(), plan.robustness_source, plan.robustness_spread);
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
    object["heuristic"] = row.heuristic ? grasp_json(*row.heuristic, row.name,
                                                     static_cast<int>(row.beat_heuristic) + 1, hand)
                                        : nlohmann::json(nullptr);
    object["heuristic_failure"] = row.heuristic_failure;
    object["planner_failure"] = row.planner_failure;
    object["planner_best"] = row.planner_best ? grasp_json(*row.planner_best, row.name, 1, hand)
                                              : nlohmann::json(nullptr);
    object["planner_grasps"] = row.planner_grasps;
    object["beat_heuristic"] = row.beat_heuristic;
    add_robust_source(object, row.robustness_source, row.robustness_spread);
    out["objects"].push_back(object);
  }
  return out;
}

}  // namespace primgrasp
