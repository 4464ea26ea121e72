// primgrasp hand: the tables, the JSON, and one line with exit status 2 on bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace {

using primgrasp::testing::run_cli;
using ::testing::HasSubstr;

const std::string kHands = std::string(PRIMGRASP_TEST_SOURCE_DIR) + "/hands";

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliHand, DefaultIsTheBarrettHandAsTables) {
  const auto run = run_cli("hand");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("barrett_bh8_282"));
  for (const char* word : {"spread", "f3", "bh_j13_joint", "cylindrical", "spherical", "pinch",
                           "hook", "bh_finger_33_link", "[0.0250, 0.1572, 0.0335]"})
    EXPECT_THAT(run.out, HasSubstr(word));
}

TEST(CliHand, JsonHasDofsAndPregraspsWithFingertips) {
  const auto run = run_cli("hand '" + kHands + "/barrett/bh8_282.hand.json' --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  ASSERT_EQ(json["dofs"].size(), 4u);
  EXPECT_EQ(json["dofs"][0]["name"], "spread");
  EXPECT_NEAR(json["dofs"][0]["upper"].get<double>(), M_PI, 1e-12);
  EXPECT_NEAR(json["dofs"][1]["upper"].get<double>(), 140 * M_PI / 180, 1e-12);
  ASSERT_EQ(json["pregrasps"].size(), 4u);
  const auto& pinch = json["pregrasps"][2];
  EXPECT_EQ(pinch["name"], "pinch");
  EXPECT_NEAR(pinch["dofs"]["spread"].get<double>(), M_PI / 2, 1e-12);
  ASSERT_EQ(pinch["fingertips"].size(), 3u);
  EXPECT_EQ(pinch["fingertips"][0]["link"], "bh_finger_13_link");
  // Fingers 1 and 2 face each other along x at the pinch pre-grasp.
  const double x1 = pinch["fingertips"][0]["position"][0],
               x2 = pinch["fingertips"][1]["position"][0];
  EXPECT_NEAR(x1, -x2, 1e-9);
  EXPECT_GT(x1, 0.1);
}

TEST(CliHand, AcceptsAUrdfWithItsDescriptionBeside) {
  const auto run = run_cli("hand '" + kHands + "/gripper/parallel_jaw.urdf' --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["hand"], "parallel_jaw");
  ASSERT_EQ(json["pregrasps"].size(), 1u);
  EXPECT_EQ(json["pregrasps"][0]["name"], "pinch");
  EXPECT_NEAR(json["pregrasps"][0]["fingertips"][0]["position"][1].get<double>(), 0.0425, 1e-12);
}

TEST(CliHand, OutputFileGetsTheJson) {
  const std::string file = (primgrasp::testing::scratch_dir("cli") / "cli_hand.json").string();
  std::remove(file.c_str());
  const auto run = run_cli("hand --json -o '" + file + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(run.out.empty());
  std::ifstream in(file);
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["hand"], "barrett_bh8_282");
  EXPECT_EQ(json["pregrasps"].size(), 4u);
}

TEST(CliHand, MissingFileIsOneLineAndStatus2) {
  const auto run = run_cli("hand /nonexistent/hand.urdf");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("/nonexistent/hand.urdf"));
  EXPECT_TRUE(run.out.empty());
}

TEST(CliHand, UrdfWithoutDescriptionOrGeometryIsOneLineAndStatus2) {
  const std::string urdf = (primgrasp::testing::scratch_dir("cli") / "cli_lonely.urdf").string();
  std::ofstream(urdf) << "<robot name=\"lonely\"><link name=\"a\"/></robot>\n";
  const auto run = run_cli("hand '" + urdf + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("cli_lonely.urdf: no link rigid with the root link 'a' has "
                                 "collision geometry"));
}

TEST(CliHand, InvalidUrdfIsOneLineAndStatus2) {
  // urdfdom's own complaint must not leak to stderr beside ours.
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "primgrasp_cli_bad.urdf")
      << "<robot name=\"bad\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent "
         "link=\"a\"/><child link=\"zz\"/></joint></robot>\n";
  std::ofstream(dir + "primgrasp_cli_bad.hand.json")
      << R"({"name": "bad", "urdf": "primgrasp_cli_bad.urdf", "palm_link": "a", "dofs": [], "pregrasps": []})";
  const auto run = run_cli("hand '" + dir + "primgrasp_cli_bad.urdf'");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("primgrasp_cli_bad.urdf"));
}

TEST(CliHand, ListNamesTheShippedHandsAndTheirFiles) {
  const auto run = run_cli("hand --list");
  ASSERT_EQ(run.status, 0) << run.err;
  for (const char* line : {"allegro  ", "barrett  ", "gripper  ", "panda  "})
    EXPECT_THAT(run.out, HasSubstr(line));
  EXPECT_THAT(run.out, HasSubstr("hands/panda.hand.json"));
  EXPECT_THAT(run.out, HasSubstr("hands/gripper/parallel_jaw.hand.json"));
}

TEST(CliHand, HandsByName) {
  const auto run = run_cli("hand gripper --json");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["hand"], "parallel_jaw");
}

TEST(CliHand, UnknownHandNameIsOneLineListingTheNamesAndStatus2) {
  const auto run = run_cli("plan '" + std::string(PRIMGRASP_TEST_SOURCE_DIR) +
                           "/examples/scenes/can.json' --hand shadow");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("hand 'shadow': no shipped hand of that name (shipped: "
                                 "allegro, barrett, gripper, panda"));
  EXPECT_TRUE(run.out.empty());
}

TEST(CliHand, UnresolvedPackageUriNamesTheUriAndThePathSearched) {
  const auto run = run_cli("hand panda --package-path /nonexistent/packages");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("cannot resolve 'package://example-robot-data/robots/"
                                 "panda_description/urdf/panda.urdf'"));
  EXPECT_THAT(run.err, HasSubstr("searched /nonexistent/packages"));
}

TEST(CliHand, PandaFromTheDataWithItsPackagePath) {
  PRIMGRASP_REQUIRE_DATA(data);
  const auto run = run_cli("hand panda --json --package-path '" + (data / "hands").string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["hand"], "franka_panda_hand");
  ASSERT_EQ(json["dofs"].size(), 1u);
  EXPECT_EQ(json["dofs"][0]["closing"], "negative");
}

TEST(CliHand, RootLinkNotInTheUrdfIsOneLineAndStatus2) {
  PRIMGRASP_REQUIRE_DATA(data);
  const auto run =
      run_cli("hand '" +
              (data / "hands/example-robot-data/robots/panda_description/urdf/"
                      "panda.urdf")
                  .string() +
              "' --root-link panda_link9 --package-path '" + (data / "hands").string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("root link 'panda_link9': no link of that name in the URDF"));
}

}  // namespace
