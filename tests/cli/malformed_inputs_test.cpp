// The README's promise on bad input, checked through the program itself: every example file of
// each format the command reads, mutated with seeds 0-19, makes primgrasp exit 0, or exit 2 with
// one line on stderr naming the file; never a signal, a crash or another status. (The readers'
// own tests mutate each format 300 times through the API; this is the command's end of it.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/mutations.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Format {
  std::string example;  ///< relative to the source tree
  std::string name;     ///< the mutated copy's name in the scratch folder
  std::string command;  ///< the primgrasp command line, FILE standing for the mutated copy
  std::vector<std::string> companions = {};  ///< files copied beside it, relative to the example
};

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream whole;
  whole << in.rdbuf();
  return whole.str();
}

std::string with_file(std::string command, const fs::path& file) {
  command.replace(command.find("FILE"), 4, "'" + file.string() + "'");
  return command;
}

void expect_every_mutation_exits_zero_or_two_in_one_line(const Format& format) {
  const fs::path source = testing::source_dir() / format.example;
  const fs::path dir = testing::scratch_dir("cli_malformed");
  for (const std::string& companion : format.companions)
    fs::copy_file(source.parent_path() / companion, dir / companion,
                  fs::copy_options::overwrite_existing);
  const std::string original = read(source);
  const fs::path file = dir / format.name;
  for (std::uint32_t seed = 0; seed < 20; ++seed) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << testing::mutated(original, seed);
    const testing::CliRun run = testing::run_cli(with_file(format.command, file));
    ASSERT_TRUE(run.status == 0 || run.status == 2)
        << format.name << " seed " << seed << ": status " << run.status << "\n"
        << run.err;
    if (run.status != 2) continue;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1)
        << format.name << " seed " << seed << ":\n"
        << run.err;
    EXPECT_THAT(run.err, HasSubstr(dir.string())) << format.name << " seed " << seed;
  }
}

TEST(CliMalformedInputs, MutatedScenesExitZeroOrTwoWithOneLineNamingTheFile) {
  expect_every_mutation_exits_zero_or_two_in_one_line(
      {"examples/scenes/box.json", "scene.json", "info FILE --json"});
}

TEST(CliMalformedInputs, MutatedMeshesExitZeroOrTwoWithOneLineNamingTheFile) {
  for (const char* mesh : {"tetrahedron_ascii.ply", "tetrahedron_binary.ply", "tetrahedron.obj",
                           "tetrahedron_ascii.stl", "tetrahedron_binary.stl"})
    expect_every_mutation_exits_zero_or_two_in_one_line(
        {std::string("fuzz/corpus/mesh/") + mesh, mesh, "info FILE --json"});
}

TEST(CliMalformedInputs, MutatedHandDescriptionsAndUrdfsExitZeroOrTwoWithOneLineNamingTheFile) {
  expect_every_mutation_exits_zero_or_two_in_one_line({"hands/gripper/parallel_jaw.hand.json",
                                                       "parallel_jaw.hand.json",
                                                       "hand FILE --json",
                                                       {"parallel_jaw.urdf"}});
  expect_every_mutation_exits_zero_or_two_in_one_line(
      {"hands/gripper/parallel_jaw.urdf", "parallel_jaw.urdf", "hand FILE --json"});
}

TEST(CliMalformedInputs, MutatedCloudsAndManifestsExitZeroOrTwoWithOneLineNamingTheFile) {
  for (const char* cloud : {"four_points_ascii.pcd", "four_points_binary.pcd"})
    expect_every_mutation_exits_zero_or_two_in_one_line(
        {std::string("fuzz/corpus/pcd/") + cloud, cloud, "extract FILE --json --threads 1"});
  expect_every_mutation_exits_zero_or_two_in_one_line(
      {"examples/clouds/two_objects_views/views.json",
       "views.json",
       "extract --views FILE --json --threads 1",
       {"view_000.pcd", "view_001.pcd", "view_002.pcd"}});
}

}  // namespace
}  // namespace primgrasp
