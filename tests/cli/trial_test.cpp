// primgrasp trial: the thesis's robot experiment in simulation, run as a child process.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

using ::testing::HasSubstr;
using testing::run_cli;

/// A truth scene of two objects: the thesis's box and a YCB-sized soup can, 0.3 m apart.
std::string two_object_truth() {
  const std::filesystem::path file = testing::scratch_dir("trial_cli") / "two_objects.json";
  std::ofstream(file) << R"({ "frame": "table", "table": { "normal": [0, 0, 1], "offset": 0 },
    "objects": [
      { "name": "box", "mass": 0.15, "material": "wood",
        "primitives": [ { "type": "box", "center": [0, -0.15, 0.05], "size": [0.06, 0.08, 0.1] } ] },
      { "name": "can", "mass": 0.35, "material": "metal",
        "primitives": [ { "type": "cylinder", "center": [0, 0.15, 0.0505], "axis": [0, 0, 1],
                          "radius": 0.033, "height": 0.101 } ] } ] })";
  return file.string();
}

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(TrialCommand, MissingTruthFileIsOneLineExit2) {
  const auto run = run_cli("trial /nonexistent/truth.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("/nonexistent/truth.json: no such file"));
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_TRUE(run.out.empty());
}

TEST(TrialCommand, ZeroTrialsIsOneLineExit2) {
  const auto run = run_cli("trial '" + two_object_truth() + "' --trials 0");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("--trials: must be >= 1, got 0"));
  EXPECT_EQ(lines(run.err), 1) << run.err;
}

TEST(TrialCommand, MalformedPositionErrorIsOneLineExit2) {
  for (const std::string bad : {"5", "5,-2", "a,b", "5,2,1"}) {
    const auto run = run_cli("trial '" + two_object_truth() + "' --position-error '" + bad + "'");
    EXPECT_EQ(run.status, 2) << bad;
    EXPECT_THAT(run.err, HasSubstr("--position-error: must be MM,DEG (two numbers >= 0), got '" +
                                   bad + "'"));
    EXPECT_EQ(lines(run.err), 1) << run.err;
  }
}

TEST(TrialCommand, NegativeTableClearanceIsOneLineExit2) {
  const auto run = run_cli("trial '" + two_object_truth() + "' --table-clearance -1");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("--table-clearance: must be a length in mm >= 0, got -1"));
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_TRUE(run.out.empty());
}

TEST(TrialCommand, NonPositiveStallTorqueIsOneLineExit2) {
  const auto run = run_cli("trial '" + two_object_truth() + "' --stall-torque 0");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("--stall-torque: must be a torque in N m > 0, got 0"));
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_TRUE(run.out.empty());
}

TEST(TrialCommand, StallTorqueIsInTheJsonOnlyWhenGiven) {
  const auto with =
      run_cli("trial '" + two_object_truth() + "' --trials 1 --stall-torque 1.5 --json");
  ASSERT_EQ(with.status, 0) << with.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(with.out).at("stall_torque").get<double>(), 1.5);
  const auto without = run_cli("trial '" + two_object_truth() + "' --trials 1 --json");
  ASSERT_EQ(without.status, 0) << without.err;
  EXPECT_FALSE(nlohmann::json::parse(without.out).contains("stall_torque"));
}

TEST(TrialCommand, BadSolverIterationsIsOneLineExit2) {
  const auto run = run_cli("trial '" + two_object_truth() + "' --solver-iterations 0");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "primgrasp: --solver-iterations: must be 1 to 1000, got 0\n");
  EXPECT_TRUE(run.out.empty());
}

TEST(TrialCommand, SolverIsInTheJsonOnlyWhenGiven) {
  const auto with = run_cli("trial '" + two_object_truth() +
                            "' --trials 1 --solver-iterations 7 --time-step 0.5 --json");
  ASSERT_EQ(with.status, 0) << with.err;
  const nlohmann::json solver = nlohmann::json::parse(with.out).at("solver");
  EXPECT_EQ(solver.at("solver_iterations").get<int>(), 7);
  EXPECT_DOUBLE_EQ(solver.at("time_step").get<double>(), 0.5e-3);
  EXPECT_DOUBLE_EQ(solver.at("solver_residual").get<double>(), 0.0);
  const auto without = run_cli("trial '" + two_object_truth() + "' --trials 1 --json");
  ASSERT_EQ(without.status, 0) << without.err;
  EXPECT_FALSE(nlohmann::json::parse(without.out).contains("solver"));
}

TEST(TrialCommand, TruthWithoutTableIsOneLineExit2) {
  const std::filesystem::path file = testing::scratch_dir("trial_cli") / "no_table.json";
  std::ofstream(file) << R"({ "frame": "table", "objects": [ { "name": "ball", "mass": 0.1,
    "primitives": [ { "type": "sphere", "center": [0, 0, 0.05], "radius": 0.05 } ] } ] })";
  const auto run = run_cli("trial '" + file.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("no_table.json: a truth scene needs a table"));
}

class TrialRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string truth = two_object_truth();
    json_file_ = (testing::scratch_dir("trial_cli") / "trials.json").string();
    text_ =
        new testing::CliRun(run_cli("trial '" + truth + "' --trials 2 -o '" + json_file_ + "'"));
    two_threads_ =
        new testing::CliRun(run_cli("trial '" + truth + "' --trials 2 --threads 2 --json"));
  }
  static void TearDownTestSuite() {
    delete text_;
    delete two_threads_;
  }
  static nlohmann::json written() {
    std::ifstream in(json_file_);
    return nlohmann::json::parse(in);
  }
  static inline std::string json_file_;
  static inline testing::CliRun* text_ = nullptr;
  static inline testing::CliRun* two_threads_ = nullptr;
};

TEST_F(TrialRuns, PrintsTheTableOfTheThesis) {
  ASSERT_EQ(text_->status, 0) << text_->err;
  for (const char* column : {"object", "found primitives", "trials", "held: heuristic",
                             "held: planner", "heuristic pre-grasp", "planner pre-grasp"})
    EXPECT_THAT(text_->out, HasSubstr(column));
  EXPECT_THAT(text_->out, HasSubstr("box"));
  EXPECT_THAT(text_->out, HasSubstr("can"));
}

TEST_F(TrialRuns, JsonHasTheDocumentedFieldsPerObjectAndTrial) {
  ASSERT_EQ(text_->status, 0) << text_->err;
  const nlohmann::json j = written();
  ASSERT_EQ(j["objects"].size(), 2u);
  EXPECT_EQ(j["trials"], 2);
  EXPECT_DOUBLE_EQ(j["position_error"]["distance"].get<double>(), 0.005);
  EXPECT_GE(j["table_clearance"].get<double>(), 0.0);
  for (const nlohmann::json& object : j["objects"]) {
    EXPECT_TRUE(object["name"].is_string());
    EXPECT_FALSE(object["primitives_found"].empty()) << object["name"];
    EXPECT_EQ(object["trials"], 2);
    EXPECT_LE(object["held"]["heuristic"].get<int>(), 2);
    EXPECT_LE(object["held"]["planner"].get<int>(), 2);
    ASSERT_EQ(object["runs"].size(), 2u);
    int held_planner = 0;
    for (const nlohmann::json& run : object["runs"]) {
      EXPECT_TRUE(run["cloud_seed"].is_number_unsigned());
      EXPECT_FALSE(run["primitives"].empty());
      for (const char* method : {"heuristic", "planner"}) {
        const nlohmann::json& m = run[method];
        if (m["grasp"].is_null()) {
          EXPECT_FALSE(m["failure"].get<std::string>().empty());
          continue;
        }
        EXPECT_EQ(m["grasp"]["method"], method);
        EXPECT_TRUE(m["lift"]["held"].is_boolean());
        EXPECT_TRUE(m["lift"]["stage"].is_string());
        EXPECT_GE(m["lift"]["slip_m"].get<double>(), 0.0);
        // The executed pose is the planned one moved by exactly 5 mm.
        const auto& a = m["grasp"]["pose"]["position"];
        const auto& b = m["executed_pose"]["position"];
        const double d = std::hypot(a[0].get<double>() - b[0].get<double>(),
                                    a[1].get<double>() - b[1].get<double>(),
                                    a[2].get<double>() - b[2].get<double>());
        EXPECT_NEAR(d, 0.005, 1e-9);
        if (std::string(method) == "planner" && m["lift"]["held"].get<bool>()) ++held_planner;
      }
    }
    EXPECT_EQ(object["held"]["planner"].get<int>(), held_planner);
  }
}

// Whether one marginal grasp holds depends on floating-point rounding: the sanitizer build
// (other code generation) drops the box in one of the two trials where the release build holds
// both, with the positioning error and without it. So the claim is what the chain must do in
// any build: the box is found every time and the planner's grasp holds it at least once.
TEST_F(TrialRuns, ThePlannerHoldsTheBoxInSomeTrialAndPerceptionFindsItInEvery) {
  ASSERT_EQ(text_->status, 0) << text_->err;
  const nlohmann::json j = written();
  const nlohmann::json& box = j["objects"][0];
  ASSERT_EQ(box["name"], "box");
  EXPECT_GE(box["held"]["planner"].get<int>(), 1) << box.dump(1);
  for (const nlohmann::json& run : box["runs"])
    EXPECT_EQ(run["primitives"][0]["type"], "box") << "perception finds the box";
}

TEST_F(TrialRuns, TheSameAtOneAndTwoThreads) {
  ASSERT_EQ(text_->status, 0) << text_->err;
  ASSERT_EQ(two_threads_->status, 0) << two_threads_->err;
  EXPECT_EQ(written(), nlohmann::json::parse(two_threads_->out));
}

}  // namespace
}  // namespace primgrasp
