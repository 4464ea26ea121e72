#include "plan_lift.hpp"

#include <limits>
#include <primgrasp/io/plan_json.hpp>
#include <primgrasp/objects/error.hpp>

namespace primgrasp::cli {

Scene lift_truth(const PlanInput& input, const std::string& truth_file, bool millimetres) {
  if (truth_file.empty()) {
    if (input.kind == InputKind::Cloud)
      throw InputError(
          "--lift: a cloud has no true objects to lift: give --truth SCENE_OR_MESH (in the "
          "cloud's frame)");
    return input.scene;
  }
  if (!std::filesystem::exists(truth_file))
    throw InputError("--truth: " + truth_file + ": no such file");
  PlanInput truth = load_plan_input(truth_file, millimetres, 1, 1);
  if (truth.kind == InputKind::Cloud)
    throw InputError("--truth: " + truth_file + ": must be a scene or a mesh, not a cloud");
  return truth.scene;
}

namespace {

std::size_t nearest_truth_object(const Scene& truth, const Object& planned) {
  const Eigen::Vector3d c = mass_properties(planned).center_of_mass;
  std::size_t best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < truth.objects.size(); ++i) {
    const double d = (mass_properties(truth.objects[i]).center_of_mass - c).norm();
    if (d < best_distance) {
      best_distance = d;
      best = i;
    }
  }
  return best;
}

nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return nlohmann::json::array({json_number(v.x()), json_number(v.y()), json_number(v.z())});
}

}  // namespace

LiftResults lift_checks(const Scene& truth, bool truth_is_input, const PlanInput& input,
                        const PlanResult& result, const HandModel& hand, const LiftRequest& lift,
                        int threads) {
  if (truth.objects.empty()) throw InputError("--truth: the true scene has no object");
  LiftResults lifts;
  for (std::size_t o = 0; o < result.objects.size(); ++o) {
    LiftRequest request = lift;
    request.object = truth_is_input ? o : nearest_truth_object(truth, input.scene.objects[o]);
    lifts.push_back(check_grasps(truth, hand, result.objects[o].grasps, request, threads));
  }
  return lifts;
}

nlohmann::json lift_json(const LiftResult& lift) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const LiftContact& c : lift.final_contacts)
    contacts.push_back({{"link", c.link},
                        {"position", vector_json(c.position)},
                        {"normal", vector_json(c.normal)},
                        {"force", c.force}});
  return {
      {"held", lift.held},         {"stage", lift_stage_name(lift.stage)},  {"slip_m", lift.slip_m},
      {"slip_rad", lift.slip_rad}, {"simulated_time", lift.simulated_time}, {"contacts", contacts}};
}

}  // namespace primgrasp::cli
