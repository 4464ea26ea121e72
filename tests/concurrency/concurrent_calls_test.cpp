// plan(), extract() and HandModel::load() from several threads at once give what one thread
// gives, bit for bit: models are immutable and shared, caches are locked. Each call runs at one
// thread inside (request.threads = 1; OMP_NUM_THREADS=1 under ThreadSanitizer), so a race
// reported here is between the calls, in primgrasp's code.
#include <gtest/gtest.h>

#include <functional>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/planner/plan.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

constexpr int kThreads = 6;

/// Runs make(i) for i in [0, kThreads) on kThreads threads started together.
std::vector<std::string> on_threads(const std::function<std::string(int)>& make) {
  std::vector<std::string> out(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) threads.emplace_back([&, i] { out[i] = make(i); });
  for (std::thread& t : threads) t.join();
  return out;
}

void put(std::ostream& out, const Eigen::MatrixXd& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) out << m.data()[i] << ' ';
}

/// Every number of a plan in hexadecimal floating point (exact), wall-clock times left out.
std::string fingerprint(const PlanResult& result) {
  std::ostringstream out;
  out << std::hexfloat;
  for (const ObjectPlan& o : result.objects) {
    out << o.name << ' ' << o.candidates << ' ' << o.executed << ' ' << o.closings << ' '
        << o.force_closure << ' ' << o.planner_kept << '\n';
    for (const PlannedGrasp& g : o.grasps) {
      out << g.label << ' ' << g.candidate << ' ' << g.closings << ' ' << g.backoffs << ' '
          << g.quality.force_closure << ' ' << g.quality.epsilon << ' ' << g.quality.volume << ' ';
      put(out, g.pose.matrix());
      for (const auto& [name, value] : g.joints) out << name << '=' << value << ' ';
      for (const Contact& c : g.contacts) {
        out << c.link << ' ';
        put(out, c.position);
        put(out, c.normal);
      }
      out << '\n';
    }
  }
  return out.str();
}

Scene example(const std::string& file) {
  return load_scene(testing::source_dir() / "examples" / "scenes" / file);
}

/// A scene whose one object is a mesh alone (a tessellated can): plans of it share the mesh's
/// collision trees through the planner's cache.
Scene mesh_scene() {
  Scene scene = example("can.json");
  Object& can = scene.objects.at(0);
  MeshBody body;
  body.mesh = collision_mesh(can);
  can.mesh = body;
  can.primitives.clear();
  return scene;
}

PlanRequest small_request() {
  PlanRequest request;
  request.density = 1;
  request.top_k = 3;
  request.threads = 1;
  return request;
}

TEST(Concurrency, PlansFromSixThreadsEqualTheSerialPlansBitForBit) {
  const std::vector<Scene> scenes = {example("box.json"), example("can.json"), mesh_scene()};
  const HandModel hand = HandModel::barrett();
  std::vector<std::string> serial;
  for (const Scene& scene : scenes) {
    const PlanResult result = plan(scene, hand, small_request());
    ASSERT_FALSE(result.objects.at(0).grasps.empty()) << "a plan with nothing to compare";
    serial.push_back(fingerprint(result));
  }
  const std::vector<std::string> parallel = on_threads(
      [&](int i) { return fingerprint(plan(scenes[i % scenes.size()], hand, small_request())); });
  for (int i = 0; i < kThreads; ++i)
    EXPECT_EQ(parallel[i], serial[i % serial.size()]) << "thread " << i;
}

std::string fingerprint(const perception::PerceptionResult& result) {
  return scene_to_json(perception::to_scene(result).scene).dump() + " " + result.reason;
}

TEST(Concurrency, ExtractFromSixThreadsEqualsTheSerialExtractBitForBit) {
  const std::vector<perception::Cloud> clouds = {
      perception::load_cloud(testing::source_dir() / "examples" / "clouds" / "bottle.pcd"),
      perception::load_cloud(testing::source_dir() / "examples" / "clouds" / "two_objects.pcd")};
  perception::PerceptionRequest request;
  request.threads = 1;
  std::vector<std::string> serial;
  for (const perception::Cloud& cloud : clouds)
    serial.push_back(fingerprint(perception::extract(cloud, request)));
  for (const std::string& s : serial)
    ASSERT_NE(s.find("primitives"), std::string::npos) << "an extract with no object: " << s;
  const std::vector<std::string> parallel = on_threads(
      [&](int i) { return fingerprint(perception::extract(clouds[i % clouds.size()], request)); });
  for (int i = 0; i < kThreads; ++i)
    EXPECT_EQ(parallel[i], serial[i % serial.size()]) << "thread " << i;
}

std::string fingerprint(const HandModel& hand) {
  std::ostringstream out;
  out << std::hexfloat << hand.name() << '\n';
  for (const HandJoint& j : hand.joints()) {
    out << j.name << ' ' << j.parent_link << ' ' << j.child_link << ' ' << j.lower << ' ' << j.upper
        << ' ';
    put(out, j.origin.matrix());
    put(out, j.axis);
    out << '\n';
  }
  for (const HandDof& d : hand.dofs()) out << d.name << ' ' << d.lower << ' ' << d.upper << '\n';
  return out.str();
}

TEST(Concurrency, HandsLoadedFromSixThreadsEqualTheSerialLoadBitForBit) {
  const std::vector<std::filesystem::path> files = {
      testing::source_dir() / "hands" / "barrett" / "bh8_282.hand.json",
      testing::source_dir() / "hands" / "gripper" / "parallel_jaw.hand.json"};
  std::vector<std::string> serial;
  for (const auto& file : files) serial.push_back(fingerprint(HandModel::load(file)));
  ASSERT_NE(serial[0], serial[1]);
  const std::vector<std::string> parallel =
      on_threads([&](int i) { return fingerprint(HandModel::load(files[i % files.size()])); });
  for (int i = 0; i < kThreads; ++i)
    EXPECT_EQ(parallel[i], serial[i % serial.size()]) << "thread " << i;
}

}  // namespace
}  // namespace primgrasp
