// primgrasp info, end to end: the program as a person or a script runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/tessellate.hpp>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::run_cli;

fs::path temp_dir() { return testing::scratch_dir("info"); }

std::string example(const std::string& name) {
  return "'" + (testing::source_dir() / "examples" / "scenes" / name).string() + "'";
}

int count_lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliInfo, TableNamesEveryObjectAndPrimitive) {
  const auto run = run_cli("info " + example("bottle.json"));
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("bottle"));
  EXPECT_THAT(run.out, HasSubstr("cylinder"));
  EXPECT_THAT(run.out, HasSubstr("sphere"));
  EXPECT_THAT(run.out, HasSubstr("max radius"));
  EXPECT_THAT(run.out, HasSubstr("radius 0.0350 height 0.1500"));
}

TEST(CliInfo, JsonHasTheFields) {
  const auto run = run_cli("info " + example("bottle.json") + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["objects"].size(), 1u);
  const auto& o = j["objects"][0];
  EXPECT_EQ(o["name"], "bottle");
  EXPECT_GT(o["volume"].get<double>(), 6e-4);
  EXPECT_EQ(o["center_of_mass"].size(), 3u);
  EXPECT_GT(o["max_radius"].get<double>(), 0.1);
  ASSERT_EQ(o["primitives"].size(), 2u);
  EXPECT_EQ(o["primitives"][0]["type"], "cylinder");
  EXPECT_EQ(o["primitives"][0]["radius"], 0.035);
}

TEST(CliInfo, MeshFileInMillimetres) {
  const fs::path file = temp_dir() / "ball.stl";
  save_mesh(tessellate(Sphere{{0, 0, 0}, 40.0}, TessellationRequest{0.05, 16}), file, "stlb");
  const auto run = run_cli("info '" + file.string() + "' --units mm --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["objects"][0]["name"], "ball");
  EXPECT_NEAR(j["objects"][0]["volume"].get<double>(), 4.0 / 3.0 * M_PI * 6.4e-5, 1e-7);
  EXPECT_NEAR(j["objects"][0]["max_radius"].get<double>(), 0.04, 1e-4);
}

TEST(CliInfo, MissingFileExitsTwoWithOneLine) {
  const auto run = run_cli("info /nonexistent/scene.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(count_lines(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr("/nonexistent/scene.json: no such file"));
}

TEST(CliInfo, BadFieldExitsTwoNamingFileAndField) {
  const fs::path file = temp_dir() / "bad.json";
  std::ofstream(file) << R"({"objects":[{"name":"b","primitives":[
      {"type":"sphere","center":[0,0,0],"radius":-0.02}]}]})";
  const auto run = run_cli("info '" + file.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(count_lines(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr(file.string() +
                                 ": objects[0].primitives[0].radius: must be positive, got -0.02"));
  EXPECT_TRUE(run.out.empty());
}

TEST(CliInfo, MalformedJsonExitsTwo) {
  const fs::path file = temp_dir() / "malformed.json";
  std::ofstream(file) << "{ \"objects\": [ ";
  const auto run = run_cli("info '" + file.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(count_lines(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr(file.string() + ": malformed JSON"));
}

TEST(CliInfo, UnreadableMeshExitsTwo) {
  const fs::path file = temp_dir() / "junk.obj";
  std::ofstream(file) << "nothing here\n";
  const auto run = run_cli("info '" + file.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(count_lines(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr(file.string() + ": "));
}

TEST(CliInfo, BadUnitsIsAUsageError) {
  const auto run = run_cli("info " + example("bottle.json") + " --units inch");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("--units"));
}

TEST(CliInfo, GraspItMugFromTheData) {
  PRIMGRASP_REQUIRE_DATA(data);
  const auto run =
      run_cli("info '" + (data / "graspit_mug" / "graspit_mug.ply").string() + "' --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_GT(j["objects"][0]["volume"].get<double>(), 1e-4);
  EXPECT_LT(j["objects"][0]["max_radius"].get<double>(), 0.2);
}

}  // namespace
}  // namespace primgrasp
