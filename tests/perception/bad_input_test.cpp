// Bad input (issue 7): each gives a clear InputError naming what is wrong, or an empty result
// with its reason - never a crash.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/perception.hpp>
#include <random>

namespace primgrasp::perception {
namespace {

using ::testing::HasSubstr;

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// A flat square of points z = 1 m (a table facing the camera at the origin) with a small box
// of points standing on it.
Cloud table_with_block() {
  Cloud cloud;
  for (int i = 0; i < 150; ++i) {
    for (int j = 0; j < 150; ++j) {
      cloud.push_back(CloudPoint(-0.3f + 0.004f * i, -0.3f + 0.004f * j, 1.0f));
    }
  }
  for (int i = 0; i < 25; ++i) {
    for (int j = 0; j < 25; ++j) {  // the block's face towards the camera, 2-6 cm above
      cloud.push_back(CloudPoint(-0.05f + 0.004f * i, -0.05f + 0.004f * j, 0.95f));
    }
  }
  return cloud;
}

TEST(BadInput, EmptyCloudGivesAnEmptyResultWithItsReason) {
  const auto result = extract(Cloud{});
  EXPECT_FALSE(result.table);
  EXPECT_TRUE(result.objects.empty());
  EXPECT_THAT(result.reason, HasSubstr("the cloud is empty"));
}

TEST(BadInput, AllNanGivesAnEmptyResultWithItsReason) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Cloud cloud(64, 48, CloudPoint(nan, nan, nan));
  const auto result = extract(cloud);
  EXPECT_FALSE(result.table);
  EXPECT_THAT(result.reason, HasSubstr("no finite points"));
  EXPECT_THAT(result.reason, HasSubstr("3072"));
}

TEST(BadInput, OnePointGivesAnEmptyResultWithItsReason) {
  Cloud cloud;
  cloud.push_back(CloudPoint(0.1f, 0.2f, 1.0f));
  const auto result = extract(cloud);
  EXPECT_FALSE(result.table);
  EXPECT_THAT(result.reason, HasSubstr("too few finite points"));
}

TEST(BadInput, NoPlaneGivesAnEmptyResultWithItsReason) {
  // Points filling a cube: no surface at all, so no dominant plane.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  Cloud cloud;
  for (int i = 0; i < 20000; ++i) cloud.push_back(CloudPoint(u(rng), u(rng), 1.0f + u(rng)));
  const auto result = extract(cloud);
  EXPECT_FALSE(result.table);
  EXPECT_THAT(result.reason, HasSubstr("no "));
  EXPECT_THAT(result.reason, HasSubstr("plane"));
}

TEST(BadInput, NoPlaneWithinTheAngleOfUp) {
  PerceptionRequest request;
  request.up = Eigen::Vector3d::UnitX();  // the table faces the camera along z, not up
  const auto result = extract(table_with_block(), request);
  EXPECT_FALSE(result.table);
  EXPECT_THAT(result.reason, HasSubstr("of up"));
}

TEST(BadInput, InfiniteCoordinatesAreSkipped) {
  Cloud cloud = table_with_block();
  const auto clean = extract(cloud);
  ASSERT_TRUE(clean.table) << clean.reason;
  ASSERT_EQ(clean.objects.size(), 1u) << clean.reason;
  const float inf = std::numeric_limits<float>::infinity();
  cloud.push_back(CloudPoint(inf, 0.0f, 1.0f));
  cloud.push_back(CloudPoint(0.0f, -inf, 1.0f));
  cloud.push_back(CloudPoint(0.0f, 0.0f, inf));
  const auto result = extract(cloud);
  ASSERT_TRUE(result.table) << result.reason;
  EXPECT_EQ(result.objects.size(), 1u);
  EXPECT_EQ(result.table_indices, clean.table_indices);
  Cloud all_infinite;
  all_infinite.push_back(CloudPoint(inf, inf, inf));
  EXPECT_THAT(extract(all_infinite).reason, HasSubstr("no finite points"));
}

TEST(BadInput, NothingAboveTheTableGivesItsReason) {
  Cloud cloud;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) cloud.push_back(CloudPoint(0.004f * i, 0.004f * j, 1.0f));
  }
  const auto result = extract(cloud);
  ASSERT_TRUE(result.table) << result.reason;
  EXPECT_TRUE(result.objects.empty());
  EXPECT_THAT(result.reason, HasSubstr("no points between 0.01 and 0.5 m above the table"));
}

TEST(BadInput, PcdWithoutXyzIsAnInputErrorNamingTheFile) {
  const std::string file = temp_file("no_xyz.pcd",
                                     "# .PCD v0.7\nVERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\n"
                                     "TYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                                     "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                                     "1 2 3\n4 5 6\n");
  try {
    load_cloud(file);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file));
    EXPECT_THAT(e.what(), HasSubstr("field 'x' missing"));
  }
}

TEST(BadInput, UnreadableFilesAreInputErrorsNamingTheFile) {
  EXPECT_THROW(
      {
        try {
          load_cloud("/nonexistent/cloud.pcd");
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("/nonexistent/cloud.pcd: cannot read"));
          throw;
        }
      },
      InputError);
  const std::string garbage = temp_file("garbage.pcd", "this is not a point cloud\n");
  try {
    load_cloud(garbage);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(garbage + ": PCD header: unknown keyword 'this' on line 1"));
  }
  const std::string text = temp_file("cloud.txt", "1 2 3\n");
  try {
    load_cloud(text);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the extension must be .pcd or .ply, got '.txt'"));
  }
}

TEST(CloudIo, ReadsAnyFieldLayoutAndTheViewpoint) {
  const std::string file = temp_file("layout.pcd",
                                     "# .PCD v0.7\nVERSION 0.7\nFIELDS label z y x\nSIZE 4 4 4 4\n"
                                     "TYPE U F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                                     "VIEWPOINT 0.1 0.2 0.3 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                                     "20 3 2 1\n30 nan 5 4\n");
  const Cloud cloud = load_cloud(file);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_FLOAT_EQ(cloud[0].x, 1.0f);
  EXPECT_FLOAT_EQ(cloud[0].y, 2.0f);
  EXPECT_FLOAT_EQ(cloud[0].z, 3.0f);
  EXPECT_TRUE(std::isnan(cloud[1].z));
  EXPECT_FLOAT_EQ(cloud.sensor_origin_.x(), 0.1f);
  EXPECT_FLOAT_EQ(cloud.sensor_origin_.z(), 0.3f);
}

TEST(CloudIo, ReadsPly) {
  const std::string file = temp_file("cloud.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                     "property float y\nproperty float z\nend_header\n"
                                     "0.5 0.25 1\n-1 2 3\n");
  const Cloud cloud = load_cloud(file);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_FLOAT_EQ(cloud[0].y, 0.25f);
  EXPECT_FLOAT_EQ(cloud[1].x, -1.0f);
}

TEST(PerceptionRequest, SetParamSetsEachKindOfField) {
  PerceptionRequest request;
  set_param(request, "inlier_distance=0.006");
  set_param(request, "normal_neighbours = 30");
  set_param(request, "detect_cones=false");
  set_param(request, "up=0,-1,0");
  set_param(request, "seed=7");
  EXPECT_DOUBLE_EQ(request.inlier_distance, 0.006);
  EXPECT_EQ(request.normal_neighbours, 30);
  EXPECT_FALSE(request.detect_cones);
  ASSERT_TRUE(request.up);
  EXPECT_EQ(*request.up, Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(request.seed, 7u);
}

TEST(PerceptionRequest, SetParamRejectsBadTextWithAClearMessage) {
  PerceptionRequest request;
  auto message = [&](const std::string& text) {
    try {
      set_param(request, text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("radius=3"), HasSubstr("--param radius=3: unknown parameter 'radius'"));
  EXPECT_THAT(message("inlier_distance=abc"), HasSubstr("expected a finite number, got 'abc'"));
  EXPECT_THAT(message("inlier_distance=-1"),
              HasSubstr("inlier_distance: must be positive, got -1"));
  EXPECT_THAT(message("iterations=2.5"), HasSubstr("expected an integer, got '2.5'"));
  EXPECT_THAT(message("refine=maybe"), HasSubstr("expected true or false, got 'maybe'"));
  EXPECT_THAT(message("up=1,2"), HasSubstr("expected three numbers"));
  EXPECT_THAT(message("inlier_distance"), HasSubstr("expected name=value"));
  EXPECT_DOUBLE_EQ(request.inlier_distance,
                   PerceptionRequest{}.inlier_distance);  // unchanged after errors
}

TEST(PerceptionRequest, ExtractValidatesTheRequest) {
  PerceptionRequest request;
  request.th1 = 1.5;
  try {
    extract(table_with_block(), request);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("th1: must be in (0, 1], got 1.5"));
  }
}

}  // namespace
}  // namespace primgrasp::perception
