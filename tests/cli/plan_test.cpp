// primgrasp plan and compare end to end: the result JSON of docs/design.md section 2 on every
// example scene, the tables, determinism over thread counts, and one line with exit status 2
// on bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/plan.hpp>
#include <string>
#include <vector>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace {

using primgrasp::InputError;
using primgrasp::PlanRequest;
using primgrasp::testing::run_cli;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kSource = PRIMGRASP_TEST_SOURCE_DIR;
const std::string kBottle = kSource + "/examples/scenes/bottle.json";

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

std::vector<std::string> example_scenes() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/examples/scenes"))
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

void expect_vector(const nlohmann::json& v, std::size_t size, const std::string& what) {
  ASSERT_TRUE(v.is_array()) << what;
  ASSERT_EQ(v.size(), size) << what;
  for (const auto& x : v) EXPECT_TRUE(x.is_number()) << what;
}

TEST(CliPlan, JsonHasEveryFieldOfTheDesignOnEveryExampleScene) {
  for (const std::string& scene : example_scenes()) {
    const auto run = run_cli("plan '" + scene + "' --json --method both");
    ASSERT_EQ(run.status, 0) << scene << ": " << run.err;
    const auto json = nlohmann::json::parse(run.out);
    EXPECT_EQ(json["hand"], "barrett_bh8_282");
    EXPECT_EQ(json["seed"], 1);
    EXPECT_EQ(json["units"], "SI");
    EXPECT_TRUE(json["timing_ms"]["perception"].is_number());
    EXPECT_TRUE(json["timing_ms"]["planning"].is_number());
    EXPECT_TRUE(json["table"].is_object() || json["table"].is_null());
    ASSERT_FALSE(json["objects"].empty()) << scene;
    for (const auto& object : json["objects"]) {
      EXPECT_TRUE(object["name"].is_string());
      EXPECT_FALSE(object["primitives"].empty());
      for (const auto& p : object["primitives"]) EXPECT_TRUE(p["type"].is_string());
      ASSERT_FALSE(object["grasps"].empty()) << scene << ": " << object["name"];
      bool planner_force_closure = false;
      int rank = 0;
      for (const auto& g : object["grasps"]) {
        EXPECT_EQ(g["rank"], ++rank);
        EXPECT_TRUE(g["method"] == "planner" || g["method"] == "heuristic");
        EXPECT_TRUE(g["pregrasp"].is_string());
        expect_vector(g["pose"]["position"], 3, "position");
        expect_vector(g["pose"]["orientation"], 4, "orientation");
        double q2 = 0.0;
        for (const auto& x : g["pose"]["orientation"]) q2 += x.get<double>() * x.get<double>();
        EXPECT_NEAR(q2, 1.0, 1e-9);
        expect_vector(g["approach"], 3, "approach");
        for (const char* dof : {"spread", "f1", "f2", "f3"})
          EXPECT_TRUE(g["dofs"][dof].is_number()) << dof;
        EXPECT_EQ(g["joints"].size(), 8u);  // the Barrett hand's movable joints
        EXPECT_TRUE(g["quality"]["epsilon"].is_number());
        EXPECT_TRUE(g["quality"]["volume"].is_number());
        EXPECT_TRUE(g["quality"]["force_closure"].is_boolean());
        if (g["method"] == "planner" && g["quality"]["force_closure"] == true)
          planner_force_closure = true;
        ASSERT_FALSE(g["contacts"].empty());
        for (const auto& c : g["contacts"]) {
          EXPECT_TRUE(c["link"].is_string());
          expect_vector(c["position"], 3, "contact position");
          expect_vector(c["normal"], 3, "contact normal");
        }
      }
      EXPECT_TRUE(planner_force_closure) << scene << ": " << object["name"];
    }
  }
}

TEST(CliPlan, TableForPeople) {
  const auto run = run_cli("plan '" + kBottle + "' --top-k 3");
  ASSERT_EQ(run.status, 0) << run.err;
  for (const char* word : {"rank", "method", "pregrasp", "epsilon", "volume", "approach",
                           "position", "bottle", "candidates", "planner"})
    EXPECT_THAT(run.out, HasSubstr(word));
  EXPECT_EQ(run.err, "");  // nothing to report for a scene file
}

TEST(CliPlan, AnotherHandPlansWithItsOwnPregrasp) {
  // The parallel-jaw gripper has one pre-grasp, pinch: every grasp uses it, its one DOF
  // ("opening") closed below the 85 mm it opens to, and the JSON names the hand.
  const auto run = run_cli("plan '" + kBottle + "' --json --method both --hand '" + kSource +
                           "/hands/gripper/parallel_jaw.hand.json'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["hand"], "parallel_jaw");
  const auto& grasps = json["objects"][0]["grasps"];
  ASSERT_FALSE(grasps.empty());
  for (const auto& grasp : grasps) {
    EXPECT_EQ(grasp["pregrasp"], "pinch");
    EXPECT_LT(grasp["dofs"]["opening"].get<double>(), 0.085);
  }
}

TEST(CliPlan, OutputFileGetsTheJson) {
  const std::string file = (primgrasp::testing::scratch_dir("cli") / "plan_output.json").string();
  std::remove(file.c_str());
  const auto run = run_cli("plan '" + kBottle + "' --top-k 2 -o '" + file + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  std::ifstream in(file);
  ASSERT_TRUE(in.good());
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["objects"][0]["grasps"].size(), 2u);
  std::remove(file.c_str());
}

TEST(CliPlan, NoVolumeKeepsTheEpsilonsAndReportsNoVolume) {
  const auto with = run_cli("plan '" + kBottle + "' --json");
  const auto without = run_cli("plan '" + kBottle + "' --json --no-volume");
  ASSERT_EQ(with.status, 0) << with.err;
  ASSERT_EQ(without.status, 0) << without.err;
  const auto a = nlohmann::json::parse(with.out)["objects"][0]["grasps"];
  const auto b = nlohmann::json::parse(without.out)["objects"][0]["grasps"];
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  // The same epsilons in the same order (volume only breaks ties); no hull volume. With the
  // volume the epsilon comes from the whole hull, without it from the expanding polytope's
  // search for the nearest facet (or qhull, where either falls back): equal within 1e-9.
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double epsilon = a[i]["quality"]["epsilon"].get<double>();
    EXPECT_NEAR(b[i]["quality"]["epsilon"].get<double>(), epsilon, 1e-9 * epsilon) << i;
    EXPECT_GT(a[i]["quality"]["volume"].get<double>(), 0.0) << i;
    EXPECT_EQ(b[i]["quality"]["volume"].get<double>(), 0.0) << i;
  }
}

TEST(CliPlan, FewerBackoffsFindFewerForceClosureGrasps) {
  // The bottle needs back-offs on many candidates (GraspIt!'s default: up to 20): closing
  // each candidate once keeps only those that hold at first contact.
  auto force_closure = [](const std::string& extra) {
    const auto r = run_cli("plan '" + kBottle + "' --json --no-volume --top-k 1000" + extra);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out)["objects"][0]["grasps"].size() : 0u;
  };
  const std::size_t all = force_closure(""), twenty = force_closure(" --backoffs 20"),
                    none = force_closure(" --backoffs 0");
  EXPECT_EQ(twenty, all);  // 20 is the default
  EXPECT_GT(none, 0u);
  EXPECT_LT(none, all);
}

TEST(CliPlan, OneAndTwoThreadsGiveTheSameJson) {
  // The bottle with every grasp; the cracker box (flipped box thumbs, many equal epsilons) and
  // the spectacle case (raised variants) with their top 10; bottle and spectacle case ranked
  // robustly (their perturbed executions spread over the threads).
  const std::string spectacle = "'" + kSource + "/examples/scenes/spectacle_case.json'";
  for (const std::string& args :
       {"'" + kBottle + "' --all", "'" + kSource + "/examples/scenes/cracker_box.json'", spectacle,
        "'" + kBottle + "' --robust 8 --top-k 5", spectacle + " --robust 8"}) {
    const auto one = run_cli("plan " + args + " --json --method both --threads 1");
    const auto two = run_cli("plan " + args + " --json --method both --threads 2");
    ASSERT_EQ(one.status, 0) << one.err;
    ASSERT_EQ(two.status, 0) << two.err;
    auto a = nlohmann::json::parse(one.out);
    auto b = nlohmann::json::parse(two.out);
    a.erase("timing_ms");
    b.erase("timing_ms");
    EXPECT_EQ(a.dump(), b.dump()) << args;
  }
}

TEST(CliPlan, MillimetreInputGivesTheSameGraspsInMetres) {
  // The bottle written in millimetres.
  const std::string file = (primgrasp::testing::scratch_dir("cli") / "bottle_mm.json").string();
  {
    std::ofstream out(file);
    out << R"({"frame": "table", "table": {"normal": [0, 0, 1], "offset": 0.0},
      "objects": [{"name": "bottle", "mass": 0.4, "material": "plastic", "primitives": [
        {"type": "cylinder", "center": [0, 0, 75], "axis": [0, 0, 1], "radius": 35,
         "height": 150},
        {"type": "sphere", "center": [0, 0, 170], "radius": 30}]}]})";
  }
  const auto mm = run_cli("plan '" + file + "' --units mm --json --top-k 3");
  const auto m = run_cli("plan '" + kBottle + "' --json --top-k 3");
  ASSERT_EQ(mm.status, 0) << mm.err;
  ASSERT_EQ(m.status, 0) << m.err;
  const auto a = nlohmann::json::parse(mm.out)["objects"][0]["grasps"];
  const auto b = nlohmann::json::parse(m.out)["objects"][0]["grasps"];
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(a[i]["pose"]["position"][k].get<double>(),
                  b[i]["pose"]["position"][k].get<double>(), 1e-6);
  std::remove(file.c_str());
}

TEST(CliCompare, PrintsHeuristicBesidePlannerBest) {
  const auto run = run_cli("compare '" + kBottle + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  for (const char* word : {"object", "heuristic", "planner", "epsilon", "planner grasps better",
                           "bottle", "cylindrical"})
    EXPECT_THAT(run.out, HasSubstr(word));
}

TEST(CliCompare, JsonPlannerBestAtLeastTheHeuristicOnEveryExample) {
  for (const std::string& scene : example_scenes()) {
    const auto run = run_cli("compare '" + scene + "' --json");
    ASSERT_EQ(run.status, 0) << scene << ": " << run.err;
    const auto json = nlohmann::json::parse(run.out);
    for (const auto& object : json["objects"]) {
      ASSERT_TRUE(object["planner_best"].is_object()) << scene << ": " << object["name"];
      const double planner = object["planner_best"]["quality"]["epsilon"];
      const double heuristic = object["heuristic"].is_object()
                                   ? object["heuristic"]["quality"]["epsilon"].get<double>()
                                   : 0.0;
      // Up to 1e-12 relative: the same pose reached by the planner and the heuristic differs
      // in the last bits (see Plan.PlannerBestIsAtLeastTheHeuristic).
      EXPECT_GE(planner, heuristic * (1.0 - 1e-12)) << scene << ": " << object["name"];
      EXPECT_LE(object["beat_heuristic"].get<int>(), object["planner_grasps"].get<int>());
    }
  }
}

void expect_one_line_error(const std::string& args, const std::string& what) {
  const auto run = run_cli(args);
  EXPECT_EQ(run.status, 2) << args;
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, StartsWith("primgrasp: "));
  EXPECT_THAT(run.err, HasSubstr(what)) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(CliPlanErrors, MissingScene) {
  expect_one_line_error("plan /nonexistent/scene.json", "/nonexistent/scene.json: no such file");
}

TEST(CliPlanErrors, UnknownMethod) {
  expect_one_line_error("plan '" + kBottle + "' --method random",
                        "--method: must be planner, heuristic or both, got 'random'");
}

TEST(CliPlanErrors, TopKZero) {
  expect_one_line_error("plan '" + kBottle + "' --top-k 0", "--top-k: must be >= 1, got 0");
}

TEST(CliPlanErrors, NegativeMu) {
  expect_one_line_error("plan '" + kBottle + "' --mu -1",
                        "--mu: must be finite and positive, got -1");
}

// The message of the API's own validate() for a request with one field edited.
std::string api_message(const std::function<void(PlanRequest&)>& edit) {
  PlanRequest request;
  edit(request);
  try {
    primgrasp::validate(request);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CliPlanErrors, FlagErrorsAreTheApisRulesNamedByTheFlag) {
  // The CLI checks its flags with validate(PlanRequest): the same rule and value, the field's
  // name replaced by the flag's.
  const struct {
    const char* args;
    const char* field;
    const char* flag;
    std::function<void(PlanRequest&)> edit;
  } cases[] = {
      {" --top-k 0", "PlanRequest.top_k", "--top-k", [](PlanRequest& r) { r.top_k = 0; }},
      {" --density 5", "PlanRequest.density", "--density", [](PlanRequest& r) { r.density = 5; }},
      {" --mu -0.5", "PlanRequest.mu", "--mu", [](PlanRequest& r) { r.mu = -0.5; }},
      {" --threads -3", "PlanRequest.threads", "--threads", [](PlanRequest& r) { r.threads = -3; }},
      {" --backoffs -2", "PlanRequest.grasp.max_backoffs", "--backoffs",
       [](PlanRequest& r) { r.grasp.max_backoffs = -2; }},
  };
  for (const auto& c : cases) {
    const std::string api = api_message(c.edit);
    ASSERT_EQ(api.rfind(std::string(c.field) + ": ", 0), 0u) << api;
    const std::string expected =
        "primgrasp: " + std::string(c.flag) + api.substr(std::string(c.field).size()) + "\n";
    const auto run = run_cli("plan '" + kBottle + "'" + c.args);
    EXPECT_EQ(run.status, 2) << c.args;
    EXPECT_EQ(run.err, expected) << c.args;
  }
}

TEST(CliPlanErrors, NegativeBackoffs) {
  expect_one_line_error("plan '" + kBottle + "' --backoffs -1", "--backoffs: must be >= 0, got -1");
}

TEST(CliPlanErrors, UnreadableHand) {
  expect_one_line_error("plan '" + kBottle + "' --hand /nonexistent/hand.hand.json",
                        "/nonexistent/hand.hand.json");
}

TEST(CliPlanErrors, CompareChecksItsFlagsToo) {
  expect_one_line_error("compare '" + kBottle + "' --density 4",
                        "--density: must be 1, 2 or 3, got 4");
  expect_one_line_error("compare '" + kBottle + "' --threads -2",
                        "--threads: must be within [0, 256] (0 = all cores), got -2");
}

TEST(CliPlanErrors, UnknownInputType) {
  const std::string file = (primgrasp::testing::scratch_dir("cli") / "plan_input.txt").string();
  { std::ofstream(file) << "hello\n"; }
  expect_one_line_error("plan '" + file + "'", "unknown input type");
  std::remove(file.c_str());
}

}  // namespace
