// End-to-end tests of `primgrasp extract CLOUD` (run as a child process).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace {

using primgrasp::testing::run_cli;
using ::testing::HasSubstr;

// A table z = 0 with a can (radius 40 mm, height 120 mm) on it, sampled where a camera 0.7 m
// away looking down at 35 degrees sees it, with 1 mm noise, in that camera's frame.
std::string can_on_table_pcd() {
  static const std::string file =
      (primgrasp::testing::scratch_dir("cli") / "extract_can.pcd").string();
  static bool written = false;
  if (written) return file;
  const double elevation = 35.0 * M_PI / 180.0;
  const Eigen::Vector3d target(0, 0, 0.06);
  const Eigen::Vector3d eye =
      target + 0.7 * Eigen::Vector3d(0, -std::cos(elevation), std::sin(elevation));
  Eigen::Matrix3d R;  // camera axes in the scene: +z forward, +x right, +y down
  R.col(2) = (target - eye).normalized();
  R.col(0) = R.col(2).cross(Eigen::Vector3d::UnitZ()).normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  Eigen::Isometry3d T_scene_camera = Eigen::Isometry3d::Identity();
  T_scene_camera.linear() = R;
  T_scene_camera.translation() = eye;
  const Eigen::Isometry3d T_camera_scene = T_scene_camera.inverse();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1e-3);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  auto add = [&](const Eigen::Vector3d& p_scene, const Eigen::Vector3d& n_scene) {
    if (n_scene.dot(eye - p_scene) <= 0.0) return;  // facing away from the camera
    Eigen::Vector3d p = T_camera_scene * p_scene;
    p += noise(rng) * p.normalized();
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z())));
  };
  const double r = 0.04, h = 0.12;
  for (double x = -0.3; x <= 0.3; x += 0.003) {
    for (double y = -0.3; y <= 0.3; y += 0.003) {
      if (std::hypot(x, y) > r) add({x, y, 0.0}, Eigen::Vector3d::UnitZ());
    }
  }
  for (double phi = 0; phi < 2 * M_PI; phi += 0.0375) {
    const Eigen::Vector3d radial(std::cos(phi), std::sin(phi), 0);
    for (double z = 0.0; z <= h; z += 0.0015) add(r * radial + Eigen::Vector3d(0, 0, z), radial);
  }
  for (double x = -r; x <= r; x += 0.0015) {
    for (double y = -r; y <= r; y += 0.0015) {
      if (std::hypot(x, y) < r) add({x, y, h}, Eigen::Vector3d::UnitZ());
    }
  }
  pcl::io::savePCDFileBinary(file, cloud);
  written = true;
  return file;
}

TEST(CliExtract, PrintsTheTableAndTheCylinder) {
  const auto run = run_cli("extract '" + can_on_table_pcd() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("table: normal ["));
  EXPECT_THAT(run.out, HasSubstr("object_0"));
  EXPECT_THAT(run.out, HasSubstr("cylinder"));
  EXPECT_THAT(run.out, HasSubstr("radius 0.04"));
}

TEST(CliExtract, JsonHasTheTableAndPrimitivesWithInliers) {
  const auto run = run_cli("extract '" + can_on_table_pcd() + "' --json --seed 3 --threads 1");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json.at("seed"), 3);
  EXPECT_EQ(json.at("units"), "SI");
  const auto normal = json.at("table").at("normal").get<std::vector<double>>();
  ASSERT_EQ(normal.size(), 3u);
  EXPECT_NEAR(std::hypot(normal[0], normal[1], normal[2]), 1.0, 1e-9);
  EXPECT_TRUE(json.at("table").at("offset").is_number());
  ASSERT_EQ(json.at("objects").size(), 1u);
  const auto& best = json.at("objects")[0].at("primitives")[0];
  EXPECT_EQ(best.at("type"), "cylinder");
  EXPECT_NEAR(best.at("radius").get<double>(), 0.04, 0.002);
  EXPECT_NEAR(best.at("height").get<double>(), 0.12, 0.01);
  EXPECT_GT(best.at("inliers").get<int>(), 1000);
  EXPECT_EQ(best.at("axis").size(), 3u);
}

TEST(CliExtract, SameSeedSameJsonAtAnyThreadCount) {
  auto strip_timing = [](std::string text) {
    auto json = nlohmann::json::parse(text);
    json.erase("timing_ms");
    return json.dump();
  };
  const auto one = run_cli("extract '" + can_on_table_pcd() + "' --json --threads 1");
  const auto two = run_cli("extract '" + can_on_table_pcd() + "' --json --threads 2");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(strip_timing(one.out), strip_timing(two.out));
}

TEST(CliExtract, WritesJsonToAFile) {
  const std::string out = (primgrasp::testing::scratch_dir("cli") / "extract_out.json").string();
  std::remove(out.c_str());
  const auto run = run_cli("extract '" + can_on_table_pcd() + "' -o '" + out + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  std::ifstream in(out);
  ASSERT_TRUE(in.good());
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json.at("objects")[0].at("primitives")[0].at("type"), "cylinder");
}

TEST(CliExtract, ParamChangesTheRequest) {
  // No cylinders allowed: the can becomes something else.
  const auto run =
      run_cli("extract '" + can_on_table_pcd() + "' --json --param detect_cylinders=false");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  for (const auto& primitive : json.at("objects")[0].at("primitives")) {
    EXPECT_NE(primitive.at("type"), "cylinder");
  }
}

TEST(CliExtract, BadParamIsOneLineAndStatus2) {
  const auto run = run_cli("extract '" + can_on_table_pcd() + "' --param colour=red");
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("--param colour=red: unknown parameter 'colour'"));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1);
  const auto bad_value = run_cli("extract '" + can_on_table_pcd() + "' --param inlier_distance=-2");
  EXPECT_EQ(bad_value.status, 2);
  EXPECT_THAT(bad_value.err, HasSubstr("inlier_distance: must be positive, got -2"));
}

TEST(CliExtract, MissingOrBadCloudIsOneLineNamingTheFileAndStatus2) {
  const auto missing = run_cli("extract /nonexistent/scene.pcd");
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent/scene.pcd: cannot read"));
  const std::string no_xyz = (primgrasp::testing::scratch_dir("cli") / "no_xyz.pcd").string();
  std::ofstream(no_xyz) << "# .PCD v0.7\nVERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\n"
                           "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\n"
                           "DATA ascii\n1 2 3\n";
  const auto bad = run_cli("extract '" + no_xyz + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr(no_xyz + ": field 'x' missing"));
}

TEST(CliExtract, EmptyResultPrintsItsReason) {
  const std::string file = (primgrasp::testing::scratch_dir("cli") / "one_point.pcd").string();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(0, 0, 1));
  pcl::io::savePCDFileASCII(file, cloud);
  const auto run = run_cli("extract '" + file + "' --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_TRUE(json.at("table").is_null());
  EXPECT_THAT(json.at("reason").get<std::string>(), HasSubstr("too few finite points"));
  EXPECT_THAT(run.err, HasSubstr("too few finite points"));
}

}  // namespace

namespace {

TEST(CliExtractLabels, OneLabelPerJsonObjectAndTheTableLabelOnTheTablesInliers) {
  const std::string labels = (primgrasp::testing::scratch_dir("cli") / "labels.pcd").string();
  const auto run = run_cli("extract '" + can_on_table_pcd() + "' --json --labels '" + labels + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(labels, cloud), 0);
  pcl::PointCloud<pcl::PointXYZ> input;
  ASSERT_EQ(pcl::io::loadPCDFile(can_on_table_pcd(), input), 0);
  EXPECT_EQ(cloud.size(), input.size()) << "every input point, labelled";
  std::map<std::uint32_t, std::size_t> count;
  for (const auto& p : cloud) ++count[p.label];
  // The table label on the table's inliers, except those an object holds (its lowest points
  // lie within plane_distance of the table too).
  const auto table_points = json["table"]["points"].get<std::size_t>();
  EXPECT_LE(count[1], table_points);
  EXPECT_GE(count[1], table_points * 97 / 100);
  std::size_t objects = 0;
  for (const auto& [label, n] : count) {
    if (label >= 2) {
      ++objects;
      EXPECT_EQ(n, json["objects"][label - 2]["points"].get<std::size_t>()) << "label " << label;
    }
  }
  EXPECT_EQ(objects, json["objects"].size());
}

TEST(CliExtractLabels, KeepsAnOrganizedCloudOrganized) {
  PRIMGRASP_REQUIRE_DATA(data);
  const std::string labels = (primgrasp::testing::scratch_dir("cli") / "labels36.pcd").string();
  const auto run = run_cli("extract '" + (data / "real" / "mosd_test36_cylinders.pcd").string() +
                           "' --json --labels '" + labels + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(labels, cloud), 0);
  EXPECT_EQ(cloud.width, 640u);
  EXPECT_EQ(cloud.height, 480u);
  std::set<std::uint32_t> objects;
  for (const auto& p : cloud) {
    if (p.label >= 2) objects.insert(p.label);
    if (!std::isfinite(p.x)) {
      EXPECT_EQ(p.label, 0u) << "an invalid point has no object";
    }
  }
  EXPECT_EQ(objects.size(), nlohmann::json::parse(run.out)["objects"].size());
}

TEST(CliExtractLabels, AnUnwritableFileIsOneLineNamingItAndStatus2) {
  const auto run = run_cli("extract '" + can_on_table_pcd() + "' --labels /nonexistent/dir/l.pcd");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "primgrasp: --labels /nonexistent/dir/l.pcd: cannot write the file\n");
}

}  // namespace
