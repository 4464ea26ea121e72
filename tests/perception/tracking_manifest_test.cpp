// The view manifest reader: a round trip through files, and a clear error for each kind of
// broken manifest (the message names the file and the field).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <primgrasp/camera/cloud_io.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/view_manifest.hpp>
#include <string>

namespace primgrasp {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// A fresh folder per test with one small cloud file in it.
class ViewManifest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::temp_directory_path() / ("primgrasp_manifest_" + std::string(info->name()) + "_" +
                                           std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    cloud.push_back({0.1f, 0.2f, 0.9f});
    cloud.push_back({-0.1f, 0.0f, 1.1f});
    save_cloud(cloud, folder_ / "view_0.pcd");
  }
  void TearDown() override { fs::remove_all(folder_); }

  static nlohmann::json view(nlohmann::json position, nlohmann::json orientation,
                             const std::string& file = "view_0.pcd") {
    return {{"file", file}, {"pose", {{"position", position}, {"orientation", orientation}}}};
  }

  fs::path write(const nlohmann::json& json) {
    const fs::path file = folder_ / "views.json";
    std::ofstream(file) << json.dump(2);
    return file;
  }

  std::string error_of(const nlohmann::json& json) {
    try {
      perception::load_view_manifest(write(json));
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path folder_;
};

TEST_F(ViewManifest, ReadsCloudsAndPosesWithQuaternionsInXyzwOrder) {
  // 90 deg about z: [x, y, z, w] = [0, 0, sin 45, cos 45].
  const double h = std::sqrt(0.5);
  const auto file = write({{"frame", "camera"},
                           {"world_frame", "table"},
                           {"views",
                            {view({0.5, -0.2, 0.4}, {0, 0, h, h}),
                             view({0, 0, 1}, {0, 0, 0, 1}, (folder_ / "view_0.pcd").string())}}});
  const auto sequence = perception::load_view_sequence(file);
  EXPECT_EQ(sequence.frame, "table");
  ASSERT_EQ(sequence.views.size(), 2u);
  const auto& first = sequence.views[0];
  EXPECT_EQ(first.cloud.size(), 2u);
  EXPECT_NEAR(first.cloud[0].z, 0.9f, 1e-6);
  EXPECT_TRUE(first.T_world_camera.translation().isApprox(Eigen::Vector3d(0.5, -0.2, 0.4)));
  // The camera's x axis is the world's y axis.
  EXPECT_TRUE((first.T_world_camera.linear() * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_EQ(first.file, folder_ / "view_0.pcd");
  EXPECT_TRUE(sequence.views[1].T_world_camera.linear().isIdentity(1e-12));
}

TEST_F(ViewManifest, SceneFrameCloudsAreMovedIntoTheCameraFrame) {
  // The camera 1 m above the origin looking down (180 deg about x): world (0.1, 0.2, 0.1)
  // is camera (0.1, -0.2, 0.9).
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back({0.1f, 0.2f, 0.1f});
  save_cloud(cloud, folder_ / "scene_0.pcd");
  const auto views = perception::load_view_manifest(
      write({{"frame", "scene"}, {"views", {view({0, 0, 1}, {1, 0, 0, 0}, "scene_0.pcd")}}}));
  ASSERT_EQ(views[0].cloud.size(), 1u);
  EXPECT_NEAR(views[0].cloud[0].x, 0.1f, 1e-6);
  EXPECT_NEAR(views[0].cloud[0].y, -0.2f, 1e-6);
  EXPECT_NEAR(views[0].cloud[0].z, 0.9f, 1e-6);
  EXPECT_THAT(error_of({{"frame", "table"}, {"views", {view({0, 0, 0}, {0, 0, 0, 1})}}}),
              HasSubstr("views.json: frame: must be \"camera\" or \"scene\""));
}

TEST_F(ViewManifest, AcceptsABareListAndNamesTheWorldFrameWorld) {
  const auto sequence =
      perception::load_view_sequence(write(nlohmann::json::array({view({0, 0, 0}, {0, 0, 0, 1})})));
  EXPECT_EQ(sequence.frame, "world");
  EXPECT_EQ(sequence.views.size(), 1u);
}

TEST_F(ViewManifest, NormalisesAQuaternionWithinTheTolerance) {
  const auto views = perception::load_view_manifest(write(
      {{"views", {view({0, 0, 0}, {0, 0, 0, 1.0 + 0.5 * perception::kUnitQuaternionTolerance})}}}));
  EXPECT_TRUE(views[0].T_world_camera.linear().isIdentity(1e-12));
}

TEST_F(ViewManifest, MissingManifestNamesTheFile) {
  try {
    perception::load_view_manifest(folder_ / "nowhere.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nowhere.json"));
    EXPECT_THAT(e.what(), HasSubstr("no such file"));
  }
}

TEST_F(ViewManifest, MissingCloudFileNamesTheViewAndTheFile) {
  const std::string message = error_of(
      {{"views", {view({0, 0, 0}, {0, 0, 0, 1}), view({0, 0, 0}, {0, 0, 0, 1}, "gone.pcd")}}});
  EXPECT_THAT(message, HasSubstr("views.json: views[1].file"));
  EXPECT_THAT(message, HasSubstr("gone.pcd: no such file"));
}

TEST_F(ViewManifest, PositionOfTheWrongLengthNamesTheField) {
  const std::string message = error_of({{"views", {view({0, 0}, {0, 0, 0, 1})}}});
  EXPECT_THAT(message,
              HasSubstr("views[0].pose.position: must be a position [x, y, z] (3 numbers)"));
  EXPECT_THAT(message, HasSubstr("[0,0]"));
}

TEST_F(ViewManifest, OrientationOfTheWrongLengthNamesTheField) {
  const std::string message = error_of({{"views", {view({0, 0, 0}, {0, 0, 1})}}});
  EXPECT_THAT(
      message,
      HasSubstr("views[0].pose.orientation: must be a quaternion [x, y, z, w] (4 numbers)"));
}

TEST_F(ViewManifest, NonFinitePoseIsNamed) {
  // JSON has no NaN or infinity: nlohmann writes NaN as null, and a number too large for a
  // double is an overflow of the parser.
  const nlohmann::json nan_pose = view({0, std::nan(""), 0}, {0, 0, 0, 1});
  EXPECT_THAT(error_of({{"views", {nan_pose}}}),
              HasSubstr("views[0].pose.position[1]: must be a number, got null"));
  std::ofstream(folder_ / "views.json")
      << R"({"views": [{"file": "view_0.pcd", "pose": {"position": [0, 1e999, 0],)"
      << R"( "orientation": [0, 0, 0, 1]}}]})";
  try {
    perception::load_view_manifest(folder_ / "views.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("views.json: malformed JSON"));
    EXPECT_THAT(e.what(), HasSubstr("1e999"));
  }
}

TEST_F(ViewManifest, NonFiniteOrNonRigidPoseInMemoryIsNamed) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation().x() = std::numeric_limits<double>::infinity();
  try {
    perception::validate_pose(pose, "T_world_camera");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("T_world_camera: the pose must be finite"));
  }
  pose = Eigen::Isometry3d::Identity();
  pose.linear() *= 1.1;
  try {
    perception::validate_pose(pose, "T_world_camera");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("T_world_camera: the rotation must be orthonormal"));
  }
}

TEST_F(ViewManifest, MistypedPoseNumberNamesTheElement) {
  const std::string message = error_of({{"views", {view({0, "x", 0}, {0, 0, 0, 1})}}});
  EXPECT_THAT(message, HasSubstr("views[0].pose.position[1]: must be a number, got \"x\""));
}

TEST_F(ViewManifest, NonUnitQuaternionNamesTheFieldTheToleranceAndTheNorm) {
  const std::string message = error_of({{"views", {view({0, 0, 0}, {0, 0, 0, 1.2})}}});
  EXPECT_THAT(message,
              HasSubstr("views.json: views[0].pose.orientation: must be a unit quaternion"));
  EXPECT_THAT(message, HasSubstr("within 0.001 of 1"));
  EXPECT_THAT(message, HasSubstr("got norm 1.2"));
}

TEST_F(ViewManifest, MissingPoseAndEmptyListAreNamed) {
  EXPECT_THAT(error_of({{"views", {{{"file", "view_0.pcd"}}}}}),
              HasSubstr("views[0].pose: missing"));
  EXPECT_THAT(error_of({{"views", nlohmann::json::array()}}),
              HasSubstr("views: must hold at least one view"));
  EXPECT_THAT(error_of({{"frame", "camera"}}), HasSubstr("views: missing"));
}

TEST_F(ViewManifest, InvalidJsonIsNamed) {
  std::ofstream(folder_ / "views.json") << "{ views: ";
  try {
    perception::load_view_manifest(folder_ / "views.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("views.json: malformed JSON"));
  }
}

}  // namespace
}  // namespace primgrasp
