#pragma once
// The trial's executed grasps (tests/physics/data/trial_grasps.json: every grasp the trial of
// examples/trials/thesis_objects.json executed in physics, positioning error included) and the
// scenes they were executed on: the physics convergence test and bench replay them. Users link
// TBB (the replay runs in parallel).
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/pregrasp.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/physics/check_grasp.hpp>
#include <primgrasp/planner/plan.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_data.hpp"

namespace primgrasp::testing {

struct TrialGrasp {
  std::string label;          ///< "bottle/2/planner": object, trial, method
  Scene scene;                ///< the trial's world: the table and the true object alone
  PlannedGrasp grasp;         ///< as executed, truth frame
  std::string stage_at_main;  ///< the outcome the trial recorded (lift_stage_name)
};

/// Every executed grasp of the trial fixture, in its order.
inline std::vector<TrialGrasp> trial_grasps() {
  const std::filesystem::path dir = source_dir() / "examples" / "trials";
  const Scene truth = load_scene(dir / "thesis_objects.json");
  std::ifstream in(source_dir() / "tests" / "physics" / "data" / "trial_grasps.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  std::vector<TrialGrasp> grasps;
  for (const nlohmann::json& g : doc.at("grasps")) {
    TrialGrasp t;
    const std::string object = g.at("object");
    t.label = object + "/" + std::to_string(g.at("trial").get<int>()) + "/" +
              g.at("method").get<std::string>();
    t.scene.frame = truth.frame;
    t.scene.table = truth.table;
    for (const Object& o : truth.objects)
      if (o.name == object) t.scene.objects.push_back(o);
    if (t.scene.objects.size() != 1) throw std::runtime_error("trial_grasps: no " + object);
    const auto& p = g.at("pose").at("position");
    const auto& q = g.at("pose").at("orientation");  // x, y, z, w
    t.grasp.pose = Eigen::Isometry3d::Identity();
    t.grasp.pose.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(),
                                               q[1].get<double>(), q[2].get<double>())
                                .normalized()
                                .toRotationMatrix();
    t.grasp.pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    t.grasp.approach = t.grasp.pose.linear().col(2);
    t.grasp.pregrasp = *parse_pregrasp(g.at("pregrasp").get<std::string>());
    for (const auto& [name, value] : g.at("dofs").items())
      t.grasp.dofs.emplace_back(name, value.get<double>());
    t.stage_at_main = g.at("stage_at_main");
    grasps.push_back(std::move(t));
  }
  return grasps;
}

/// Every grasp checked on its own scene with `request`, on `threads` workers; in input order
/// (each check is deterministic, so the order of work does not matter).
inline std::vector<LiftResult> replay_trial_grasps(const std::vector<TrialGrasp>& grasps,
                                                   const HandModel& hand,
                                                   const LiftRequest& request, int threads) {
  std::vector<LiftResult> results(grasps.size());
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), grasps.size(), [&](std::size_t i) {
      results[i] = check_grasp(grasps[i].scene, hand, grasps[i].grasp, request);
    });
  });
  return results;
}

}  // namespace primgrasp::testing
