// PCL's own console output stays out of the command's. Each input here makes PCL print when
// called directly (its PCD reader's warnings and errors; qhull's precision report, which
// pcl::ConvexHull sends to stderr past any PCL verbosity); through primgrasp it leaves exactly
// one line on stderr, primgrasp's.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

/// A PCD header of float32 fields (`fields`: their names separated by single spaces).
std::string pcd_header(const std::string& fields, int points, const std::string& data) {
  const auto count = std::count(fields.begin(), fields.end(), ' ') + 1;
  std::string sizes, types, counts;
  for (int n = 0; n < count; ++n) {
    sizes += " 4";
    types += " F";
    counts += " 1";
  }
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE" + sizes + "\nTYPE" + types +
         "\nCOUNT" + counts + "\nWIDTH " + std::to_string(points) +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " +
         data + "\n";
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path file = testing::scratch_dir("pcl_console") / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

/// What `call` prints on stderr (the file descriptor: PCL and qhull write with fprintf).
std::string printed_by(const std::function<void()>& call) {
  ::testing::internal::CaptureStderr();
  call();
  return ::testing::internal::GetCapturedStderr();
}

void expect_one_line_from_primgrasp(const std::string& command, const fs::path& file, int status) {
  const testing::CliRun run = testing::run_cli(command + " '" + file.string() + "'");
  EXPECT_EQ(run.status, status) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_THAT(run.err, StartsWith("primgrasp")) << run.err;
}

TEST(PclConsole, ACloudWithoutAZFieldMakesPclPrintButTheCommandPrintsOneLine) {
  const fs::path file =
      write("no_z.pcd", pcd_header("x y", 3, "ascii") + "0.1 0\n0 0.1\n0.1 0.1\n");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  EXPECT_THAT(printed_by([&] { pcl::io::loadPCDFile(file.string(), cloud); }),
              HasSubstr("Failed to find match for field 'z'"));
  expect_one_line_from_primgrasp("extract", file, 2);
}

TEST(PclConsole, AnAsciiLineOfTooFewValuesMakesPclWarnButTheCommandPrintsOneLine) {
  const fs::path file = write("short_line.pcd", pcd_header("x y z", 4, "ascii") +
                                                    "0.1 0 0.5\n0 0.1\n0.1 0.1 0.6\n0 0 0.7\n");
  pcl::PCLPointCloud2 blob;
  EXPECT_THAT(printed_by([&] { pcl::PCDReader().read(file.string(), blob); }),
              HasSubstr("Possibly malformed PCD file"));
  expect_one_line_from_primgrasp("extract", file, 2);
}

TEST(PclConsole, ACloudWithoutPointsMakesPclPrintButTheCommandPrintsOneLine) {
  const fs::path file = write("no_points.pcd", pcd_header("x y z", 0, "ascii"));
  pcl::PCLPointCloud2 blob;
  EXPECT_THAT(printed_by([&] { pcl::PCDReader().read(file.string(), blob); }),
              HasSubstr("[pcl::PCDReader::"));
  expect_one_line_from_primgrasp("extract", file, 2);
}

// Four points whose table samples lie on one line: pcl::ConvexHull of them made qhull print
// its 10-line "initial simplex is flat" report before primgrasp's line.
TEST(PclConsole, CollinearTableSamplesMakeQhullPrintButTheCommandPrintsOneLine) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr line(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 4; ++i) line->push_back(pcl::PointXYZ(0.1f * static_cast<float>(i), 0, 0.5f));
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setInputCloud(line);
  hull.setDimension(2);
  pcl::PointCloud<pcl::PointXYZ> out;
  EXPECT_THAT(printed_by([&] { hull.reconstruct(out); }), HasSubstr("QH6154 Qhull precision"));
  const fs::path file = write("flat_table.pcd", pcd_header("x y z", 4, "ascii") +
                                                    "0.1 0 0.5\n0 0 0.5\n0.1 0.1 0.6\n0 0 0.7\n");
  expect_one_line_from_primgrasp("extract", file, 0);
}

}  // namespace
}  // namespace primgrasp
