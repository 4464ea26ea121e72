// Bad hand files: one InputError whose message names the file and the element.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <sstream>
#include <string>

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

/// A copy of the Barrett hand in a fresh directory, to be broken by the test.
struct BrokenBarrett {
  fs::path dir;
  std::string urdf, description;
  explicit BrokenBarrett(const std::string& test) {
    const fs::path source = fs::path(PRIMGRASP_TEST_SOURCE_DIR) / "hands" / "barrett";
    dir = fs::path(::testing::TempDir()) / ("primgrasp_hands_" + test);
    fs::create_directories(dir);
    urdf = slurp(source / "bh8_282.urdf");
    description = slurp(source / "bh8_282.hand.json");
  }
  fs::path write() const {
    std::ofstream(dir / "bh8_282.urdf") << urdf;
    std::ofstream(dir / "bh8_282.hand.json") << description;
    return dir / "bh8_282.hand.json";
  }
  std::string message() const {
    try {
      HandModel::load(write());
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST(HandLoadErrors, DescriptionNotFound) {
  EXPECT_THAT([] { HandModel::load("/nonexistent/hand.hand.json"); },
              ::testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr("/nonexistent/hand.hand.json"), HasSubstr("not found"))));
}

TEST(HandLoadErrors, UrdfNotFound) {
  BrokenBarrett b("urdf_not_found");
  replace(b.description, "\"bh8_282.urdf\"", "\"missing.urdf\"");
  const std::string message = b.message();
  EXPECT_THAT(message, AllOf(HasSubstr("missing.urdf"), HasSubstr("URDF file not found")));
}

TEST(HandLoadErrors, MalformedXmlNamesFileAndLine) {
  BrokenBarrett b("malformed_xml");
  replace(b.urdf, "</link>", "</lnk>");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("bh8_282.urdf:"), HasSubstr("malformed XML")));
}

TEST(HandLoadErrors, MalformedJson) {
  BrokenBarrett b("malformed_json");
  replace(b.description, "\"dofs\": [", "\"dofs\": [[");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("bh8_282.hand.json"), HasSubstr("malformed JSON")));
}

TEST(HandLoadErrors, InvalidUrdfPassesOnUrdfdomsReason) {
  BrokenBarrett b("invalid_urdf");
  replace(b.urdf, "<parent link=\"bh_finger_12_link\"/>", "<parent link=\"bh_nowhere_link\"/>");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("bh8_282.urdf"), HasSubstr("not a valid URDF"),
                                 HasSubstr("bh_nowhere_link")));
}

TEST(HandLoadErrors, MimicNamingAMissingJoint) {
  BrokenBarrett b("mimic_missing");
  replace(b.urdf, "<mimic joint=\"bh_j22_joint\"", "<mimic joint=\"bh_j99_joint\"");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("bh8_282.urdf"), HasSubstr("joint 'bh_j23_joint'"),
                                 HasSubstr("bh_j99_joint"), HasSubstr("no joint of that name")));
}

TEST(HandLoadErrors, MimicCycle) {
  BrokenBarrett b("mimic_cycle");
  // j32 mimics j33, which mimics j32.
  replace(b.urdf,
          "<limit lower=\"0\" upper=\"2.443460952792061\" effort=\"2.0\" velocity=\"1.0\"/>\n"
          "  </joint>\n  <joint name=\"bh_j33_joint\"",
          "<limit lower=\"0\" upper=\"2.443460952792061\" effort=\"2.0\" velocity=\"1.0\"/>\n"
          "    <mimic joint=\"bh_j33_joint\"/>\n  </joint>\n  <joint name=\"bh_j33_joint\"");
  const std::string message = b.message();
  EXPECT_THAT(message, AllOf(HasSubstr("bh8_282.urdf"), HasSubstr("mimic cycle"),
                             HasSubstr("bh_j32_joint"), HasSubstr("bh_j33_joint")));
}

TEST(HandLoadErrors, DofNamingAMissingJoint) {
  BrokenBarrett b("dof_missing_joint");
  replace(b.description, "[\"bh_j22_joint\", \"bh_j23_joint\"]",
          "[\"bh_j22_jont\", \"bh_j23_joint\"]");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("bh8_282.hand.json"), HasSubstr("dofs[2].joints[0]"),
                                 HasSubstr("bh_j22_jont"), HasSubstr("bh8_282.urdf")));
}

TEST(HandLoadErrors, FingerLinkWithoutCollisionGeometry) {
  BrokenBarrett b("no_collision");
  replace(b.urdf,
          "    <collision>\n      <origin xyz=\"0.01575 0 0\" rpy=\"0 0 0\"/>\n"
          "      <geometry><box size=\"0.0685 0.0205 0.023\"/></geometry>\n    </collision>\n",
          "");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("bh8_282.urdf"), HasSubstr("link 'bh_finger_13_link'"),
                                 HasSubstr("no <collision> geometry")));
}

TEST(HandLoadErrors, MissingPalmLink) {
  BrokenBarrett b("missing_palm");
  replace(b.description, "\"palm_link\": \"bh_palm_link\"", "\"palm_link\": \"bh_hand\"");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("bh8_282.hand.json: palm_link"), HasSubstr("bh_hand")));
}

TEST(HandLoadErrors, UnknownPregraspAndMaterial) {
  BrokenBarrett b("unknown_names");
  replace(b.description, "\"name\": \"hook\"", "\"name\": \"fist\"");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("pregrasps[3].name"), HasSubstr("fist")));
  BrokenBarrett c("unknown_material");
  replace(c.description, "\"default\": \"wood\"", "\"default\": \"cheese\"");
  EXPECT_THAT(c.message(), AllOf(HasSubstr("materials.default"), HasSubstr("cheese")));
}

TEST(HandLoadErrors, PregraspOutsideTheDofLimits) {
  BrokenBarrett b("pregrasp_limits");
  replace(b.description, "\"spread\": 3.141592653589793", "\"spread\": 4.0");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("pregrasps[3].dofs.spread"), HasSubstr("within")));
}

TEST(HandLoadErrors, BreakawayJointOfAnotherDof) {
  BrokenBarrett b("breakaway_other");
  replace(b.description, "\"breakaway\": [\"bh_j12_joint\"]", "\"breakaway\": [\"bh_j22_joint\"]");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("dofs[1].breakaway[0]"), HasSubstr("bh_j22_joint")));
}

TEST(HandLoadErrors, MimicOfAJointAnotherDofDrives) {
  BrokenBarrett b("mimic_other_dof");
  replace(b.description, "[\"bh_j22_joint\", \"bh_j23_joint\"]",
          "[\"bh_j22_joint\", \"bh_j13_joint\"]");
  EXPECT_THAT(b.message(), AllOf(HasSubstr("dofs[2].joints[1]"), HasSubstr("bh_j13_joint")));
}

}  // namespace
}  // namespace primgrasp

namespace primgrasp {
namespace {

TEST(HandLoadErrors, UnknownFieldIsRefusedNotIgnored) {
  BrokenBarrett b("unknown_field");
  replace(b.description, "\"fingertips\":", "\"fingertip\":");
  EXPECT_THAT(b.message(),
              AllOf(HasSubstr("bh8_282.hand.json: fingertip:"), HasSubstr("unknown field")));
  BrokenBarrett c("unknown_dof_field");
  replace(c.description, "\"breakaway\": [\"bh_j12_joint\"]", "\"break_away\": [\"bh_j12_joint\"]");
  EXPECT_THAT(c.message(), AllOf(HasSubstr("dofs[1].break_away"), HasSubstr("unknown field")));
}

}  // namespace
}  // namespace primgrasp
