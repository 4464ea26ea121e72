// Robot code as it would call primgrasp: load the hand once, then per camera frame plan the
// grasps of what is on the table and take the best one.
//
//   robot_loop SCENE.json [SCENE.json ...] [--frames N]
//
// Each scene file stands for one perceived frame (a real robot would get the scene from
// perception::extract on its depth cloud); with one scene and --frames N the same scene is
// planned N times, as a loop over a static table would.
#include <cstdlib>
#include <iostream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

namespace {

/// The grasp the robot would execute: the best-ranked one over every object of the frame.
const primgrasp::PlannedGrasp* best_grasp(const primgrasp::PlanResult& result,
                                          std::string& object_name) {
  const primgrasp::PlannedGrasp* best = nullptr;
  for (const primgrasp::ObjectPlan& object : result.objects) {
    if (object.grasps.empty()) continue;
    if (best == nullptr || primgrasp::ranks_before(object.grasps.front(), *best)) {
      best = &object.grasps.front();
      object_name = object.name;
    }
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenes;
  int frames = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else {
      scenes.push_back(arg);
    }
  }
  if (scenes.empty() || frames < 1) {
    std::cerr << "usage: robot_loop SCENE.json [SCENE.json ...] [--frames N]\n";
    return 2;
  }
  try {
    // Loaded once: the hand model is immutable and may be shared by planning threads.
    const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
    primgrasp::PlanRequest request;  // density 2, top 10, the material table's friction
    request.top_k = 1;               // the robot executes one grasp per frame
    request.threads = 0;             // all cores

    const int total = scenes.size() == 1 ? frames : static_cast<int>(scenes.size());
    for (int frame = 0; frame < total; ++frame) {
      const std::string& file = scenes[scenes.size() == 1 ? 0 : static_cast<std::size_t>(frame)];
      const primgrasp::Scene scene = primgrasp::load_scene(file);
      const primgrasp::PlanResult result = primgrasp::plan(scene, hand, request);
      std::string object;
      const primgrasp::PlannedGrasp* grasp = best_grasp(result, object);
      std::cout << "frame " << frame << " (" << file << "): ";
      if (grasp == nullptr) {
        std::cout << "no force-closure grasp, " << result.planning_ms << " ms\n";
        continue;
      }
      const Eigen::Vector3d p = grasp->pose.translation();
      const Eigen::Quaterniond q(grasp->pose.linear());
      std::cout << object << ", " << primgrasp::pregrasp_name(grasp->pregrasp) << " grasp, epsilon "
                << grasp->quality.epsilon << ", palm at [" << p.x() << ", " << p.y() << ", "
                << p.z() << "] orientation [" << q.x() << ", " << q.y() << ", " << q.z() << ", "
                << q.w() << "], " << result.planning_ms << " ms\n";
    }
  } catch (const primgrasp::InputError& e) {
    std::cerr << "robot_loop: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
