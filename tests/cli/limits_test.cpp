// The documented limits (README "Limits"): beyond each, exit status 2 and one line on stderr
// naming the argument or the object and the limit; never a crash, a bad_alloc or minutes of work.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::run_cli;

std::string example(const std::string& file) {
  return "'" + (testing::source_dir() / "examples" / "scenes" / file).string() + "'";
}

std::string scene_file(const std::string& name, const std::string& primitives) {
  const fs::path file = testing::scratch_dir("cli_limits") / name;
  std::ofstream(file) << R"({"objects": [{"name": "thing", "primitives": [)" << primitives
                      << "]}]}";
  return "'" + file.string() + "'";
}

void expect_one_line_refusal(const testing::CliRun& run, const std::string& what) {
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_THAT(run.err, HasSubstr(what));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

TEST(CliLimits, ThreadCountsAboveTheLimitAreRefusedByEveryCommand) {
  for (const std::string count : {"257", "100000", "2147483647"}) {
    expect_one_line_refusal(run_cli("plan " + example("box.json") + " --threads " + count),
                            "threads: must be within [0, 256]");
    const std::string cloud =
        "'" + (testing::source_dir() / "examples" / "clouds" / "bottle.pcd").string() + "'";
    expect_one_line_refusal(run_cli("extract " + cloud + " --threads " + count),
                            "threads: must be within [0, 256]");
  }
}

TEST(CliLimits, ImagesAboveTheLimitAreRefusedBeforeAnyAllocation) {
  const fs::path out = testing::scratch_dir("cli_limits") / "big.pcd";
  expect_one_line_refusal(
      run_cli("render " + example("box.json") +
              " --camera 0.6,-0.6,0.5 --look-at 0,0,0.05 --width 100000 --height 100000 -o '" +
              out.string() + "'"),
      "width: must be within [1, 16384] pixels, got 100000");
  expect_one_line_refusal(
      run_cli("render " + example("box.json") +
              " --camera 0.6,-0.6,0.5 --look-at 0,0,0.05 --width 16000 --height 16000 -o '" +
              out.string() + "'"),
      "width x height must be at most 8192 x 8192 pixels");
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliLimits, AnObjectReachingBeyond1000MetresIsRefusedNamingIt) {
  expect_one_line_refusal(
      run_cli("plan " + scene_file("huge.json", R"({"type": "sphere", "center": [0, 0, 0],
                                                   "radius": 1e308})")),
      "object 0 'thing': reaches 1e+308 m from the origin, beyond the limit of 1000 m");
}

TEST(CliLimits, AnObjectSmallerThanAMicrometreIsRefusedNamingIt) {
  expect_one_line_refusal(
      run_cli("plan " + scene_file("tiny.json", R"({"type": "box", "center": [0, 0, 0],
                                                   "size": [1e-300, 1e-300, 1e-300]})")),
      "object 0 'thing': spans 1e-300 m, below the smallest graspable");
}

TEST(CliLimits, MorePrimitivesThanTheLimitAreRefusedBeforePlanning) {
  std::string primitives;
  for (int i = 0; i < 10000; ++i)
    primitives += std::string(i ? "," : "") + R"({"type": "sphere", "center": [0, 0, )" +
                  std::to_string(0.001 * i) + R"(], "radius": 0.01})";
  expect_one_line_refusal(run_cli("plan " + scene_file("many.json", primitives)),
                          "object 0 'thing': 10000 primitives, more than the limit of 256");
}

}  // namespace
}  // namespace primgrasp
