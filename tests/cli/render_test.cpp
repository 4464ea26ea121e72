// primgrasp render, end to end: clouds PCL reads back, a views manifest, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::run_cli;

fs::path temp_dir() { return testing::scratch_dir("render"); }

std::string bottle() {
  return "'" + (testing::source_dir() / "examples" / "scenes" / "bottle.json").string() + "'";
}

const std::string kQvga =
    " --width 160 --height 120 --fx 131.25 --fy 131.25 --cx 79.5 "
    "--cy 59.5";

int count_lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliRender, WritesAPcdThatPclReadsAtTheRightSize) {
  const fs::path file = temp_dir() / "bottle.pcd";
  const auto run = run_cli("render " + bottle() + " --camera 0.6,-0.6,0.5 --look-at 0,0,0.1 -o '" +
                           file.string() + "'" + kQvga + " --frame scene --seed 3");
  ASSERT_EQ(run.status, 0) << run.err;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(file.string(), cloud), 0);
  EXPECT_EQ(cloud.width, 160u);
  EXPECT_EQ(cloud.height, 120u);
  EXPECT_FALSE(cloud.is_dense);
  EXPECT_NEAR(cloud.sensor_origin_.x(), 0.6, 1e-6);  // --frame scene: VIEWPOINT = camera
  EXPECT_NEAR(cloud.sensor_origin_.z(), 0.5, 1e-6);
  int finite = 0;
  for (const auto& p : cloud.points) finite += std::isfinite(p.z);
  EXPECT_GT(finite, 1000);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
}

TEST(CliRender, ViewsWriteAManifestWhoseFilesExist) {
  const fs::path dir = temp_dir() / "views";
  fs::remove_all(dir);
  const auto run = run_cli("render " + bottle() + " --views 3 -o '" + dir.string() + "/'" + kQvga);
  ASSERT_EQ(run.status, 0) << run.err;
  std::ifstream in(dir / "views.json");
  ASSERT_TRUE(in) << "no manifest";
  const nlohmann::json manifest = nlohmann::json::parse(in);
  ASSERT_EQ(manifest["views"].size(), 3u);
  for (const auto& view : manifest["views"]) {
    const fs::path file = dir / view["file"].get<std::string>();
    EXPECT_TRUE(fs::exists(file)) << file;
    ASSERT_EQ(view["pose"]["position"].size(), 3u);
    ASSERT_EQ(view["pose"]["orientation"].size(), 4u);
    const auto& q = view["pose"]["orientation"];
    EXPECT_NEAR(std::hypot(std::hypot(q[0].get<double>(), q[1].get<double>()),
                           std::hypot(q[2].get<double>(), q[3].get<double>())),
                1.0, 1e-9);
  }
  // With a prefix instead of a folder: PREFIX_000.pcd and PREFIX.json.
  const auto prefixed = run_cli("render " + bottle() + " --views 2 -o '" +
                                (temp_dir() / "arc").string() + "'" + kQvga + " --no-noise");
  ASSERT_EQ(prefixed.status, 0) << prefixed.err;
  EXPECT_TRUE(fs::exists(temp_dir() / "arc.json"));
  EXPECT_TRUE(fs::exists(temp_dir() / "arc_001.pcd"));
}

TEST(CliRender, BadInputGivesExitTwoAndOneLine) {
  const std::string out = " -o '" + (temp_dir() / "bad.pcd").string() + "'";
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {" --camera 0,0,0.1", "inside object 0 'bottle'"},
      {" --camera 0,0,0.1 --look-at 1,0,0.1", "inside object"},
      {" --camera 1,1,1 --look-at 1,1,1", "equals the camera position"},
      {" --camera 1,1,1 --fx 0", "--fx: focal length must be positive"},
      {" --camera 1,1,1 --width -3", "--width: must be within [1, 16384] pixels"},
      {" --camera 1,1", "--camera"},
      {"", "--camera: required"},
      {" --camera 1,1,1 --frame table", "--frame"},
  };
  for (const Case& c : cases) {
    const auto run = run_cli("render " + bottle() + c.args + out);
    EXPECT_EQ(run.status, 2) << c.args;
    EXPECT_EQ(count_lines(run.err), 1) << c.args << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr(c.message)) << c.args;
  }
  EXPECT_FALSE(fs::exists(temp_dir() / "bad.pcd"));
  const auto missing = run_cli("render /nonexistent/scene.json --camera 1,1,1" + out);
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(count_lines(missing.err), 1);
}

}  // namespace
}  // namespace primgrasp
