// Hand files built to break the loader's own code: deep JSON, deep XML, long link chains, a
// joint listed twice in one DOF. Each loads or ends in one InputError naming the file, never a
// crash (stack overflow, out-of-range read).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/input_error_message.hpp"
#include "support/mutations.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("primgrasp_hand_bounds_" + name);
  fs::create_directories(dir);
  return dir;
}

std::string load_message(const fs::path& description) {
  return testing::input_error_message([&] { HandModel::load(description); });
}

/// A URDF of `links` links in one chain (link_0 the root, revolute joints j_1 .. j_{n-1}).
std::string chain_urdf(int links) {
  std::string urdf = "<robot name=\"chain\">\n";
  for (int i = 0; i < links; ++i)
    urdf += "<link name=\"link_" + std::to_string(i) +
            "\"><collision><geometry><box size=\"0.01 0.01 0.01\"/></geometry></collision>"
            "</link>\n";
  for (int i = 1; i < links; ++i)
    urdf += "<joint name=\"j_" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"link_" +
            std::to_string(i - 1) + "\"/><child link=\"link_" + std::to_string(i) +
            "\"/><origin xyz=\"0 0 0.02\"/><axis xyz=\"1 0 0\"/>"
            "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
  return urdf + "</robot>\n";
}

/// A description of the chain: one DOF driving `joints` (JSON array text).
std::string chain_description(const std::string& joints) {
  return R"({"name": "chain", "urdf": "chain.urdf", "palm_link": "link_0",
             "dofs": [{"name": "d", "joints": )" +
         joints + R"(, "closing": "positive"}],
             "pregrasps": [{"name": "cylindrical", "dofs": {"d": 0}}]})";
}

/// The load message of `urdf` as chain.urdf beside the one-DOF chain description.
std::string chain_load_message(const fs::path& dir, const std::string& urdf) {
  std::ofstream(dir / "chain.urdf") << urdf;
  std::ofstream(dir / "chain.hand.json") << chain_description(R"(["j_1"])");
  return load_message(dir / "chain.hand.json");
}

TEST(HandInputBounds, AChainOf20000LinksLoadsInParentFirstOrder) {
  const fs::path dir = scratch("chain");
  std::ofstream(dir / "chain.urdf") << chain_urdf(20000);
  std::ofstream(dir / "chain.hand.json") << chain_description(R"(["j_1"])");
  const HandModel hand = HandModel::load(dir / "chain.hand.json");
  ASSERT_EQ(hand.links().size(), 20000u);
  ASSERT_EQ(hand.joints().size(), 19999u);
  for (std::size_t k = 1; k < hand.links().size(); ++k) {
    ASSERT_EQ(hand.links()[k].name, "link_" + std::to_string(k));
    ASSERT_EQ(hand.joints()[k - 1].child_link, static_cast<int>(k));
    ASSERT_EQ(hand.joints()[k - 1].parent_link, static_cast<int>(k - 1));
  }
}

TEST(HandInputBounds, AJointListedTwiceInOneDofIsRefusedByName) {
  const fs::path dir = scratch("twice");
  std::ofstream(dir / "chain.urdf") << chain_urdf(4);
  std::ofstream(dir / "chain.hand.json")
      << chain_description(R"(["j_1", {"joint": "j_1", "multiplier": 1}])");
  EXPECT_THAT(load_message(dir / "chain.hand.json"),
              AllOf(HasSubstr("chain.hand.json"), HasSubstr("dofs[0].joints[1]"),
                    HasSubstr("'j_1' is listed twice in DOF 'd'")));
}

TEST(HandInputBounds, ADescriptionNested100000DeepIsRefusedInOneLine) {
  const fs::path dir = scratch("deep_json");
  std::ofstream(dir / "deep.hand.json") << std::string(100000, '[') << std::string(100000, ']');
  const std::string message = load_message(dir / "deep.hand.json");
  EXPECT_THAT(message, AllOf(HasSubstr("deep.hand.json"), HasSubstr("nested deeper than 64")));
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(HandInputBounds, AUrdfNested100000DeepIsRefusedBeforeTheXmlParser) {
  const fs::path dir = scratch("deep_xml");
  std::string urdf = "<robot name=\"deep\">";
  for (int i = 0; i < 100000; ++i) urdf += "<a>";
  for (int i = 0; i < 100000; ++i) urdf += "</a>";
  std::ofstream(dir / "chain.urdf") << urdf + "</robot>";
  std::ofstream(dir / "chain.hand.json") << chain_description(R"(["j_1"])");
  EXPECT_THAT(load_message(dir / "chain.hand.json"),
              AllOf(HasSubstr("chain.urdf"), HasSubstr("XML nested deeper than 256")));
}

TEST(HandInputBounds, AJointWhoseChildIsItsParentIsRefusedNamingTheJoint) {
  // urdfdom takes the self-loop (and leaks the model); the loader refuses it first.
  const fs::path dir = scratch("self_loop");
  std::string urdf = chain_urdf(4);
  const std::string child = "<child link=\"link_3\"/>";
  urdf.replace(urdf.find(child), child.size(), "<child link=\"link_2\"/>");
  EXPECT_THAT(chain_load_message(dir, urdf),
              AllOf(HasSubstr("chain.urdf: joint 'j_3': link 'link_2' is its own ancestor "
                              "(link_2 -> link_2)"),
                    HasSubstr("the joints must form a tree")));
}

TEST(HandInputBounds, ALoopOfLinksBesideTheTreeIsRefusedNamingTheLoop) {
  // link_4 -> link_5 -> link_4 hangs off no root, so urdfdom sees one root (link_0) and would
  // accept the model.
  const fs::path dir = scratch("loop");
  std::string urdf = chain_urdf(4);
  const std::string loop =
      "<link name=\"link_4\"/><link name=\"link_5\"/>"
      "<joint name=\"k_1\" type=\"fixed\"><parent link=\"link_4\"/><child link=\"link_5\"/>"
      "</joint><joint name=\"k_2\" type=\"fixed\"><parent link=\"link_5\"/>"
      "<child link=\"link_4\"/></joint>\n";
  urdf.insert(urdf.find("</robot>"), loop);
  EXPECT_THAT(chain_load_message(dir, urdf),
              AllOf(HasSubstr("chain.urdf: joint 'k_2': link 'link_4' is its own ancestor "
                              "(link_4 -> link_5 -> link_4)"),
                    HasSubstr("the joints must form a tree")));
  // A fixed link hung off the chain instead (no loop) loads.
  std::string tree = chain_urdf(4);
  tree.insert(tree.find("</robot>"),
              "<link name=\"link_4\"><collision><geometry><box size=\"0.01 0.01 0.01\"/>"
              "</geometry></collision></link><joint name=\"k_1\" type=\"fixed\"><parent "
              "link=\"link_3\"/><child link=\"link_4\"/></joint>\n");
  EXPECT_EQ(chain_load_message(dir, tree), "(no error)");
}

TEST(HandInputBounds, ALinkPrimitiveLargerThanAHandIsRefusedBeforeItIsTessellated) {
  // A 10 m sphere took seconds to tessellate; the loader refuses it in one line.
  const fs::path dir = scratch("huge_link");
  const std::string box = "<box size=\"0.01 0.01 0.01\"/>";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"<sphere radius=\"5\"/>", "<sphere> diameter of 10 m"},
      {"<cylinder radius=\"0.01\" length=\"1e9\"/>", "<cylinder> length of 1e+09 m"},
      {"<cylinder radius=\"0.6\" length=\"0.01\"/>", "<cylinder> diameter of 1.2 m"},
      {"<box size=\"0.01 2 0.01\"/>", "<box size> of 2 m"}};
  for (const auto& [shape, problem] : cases) {
    std::string urdf = chain_urdf(4);
    urdf.replace(urdf.rfind(box), box.size(), shape);
    EXPECT_THAT(chain_load_message(dir, urdf),
                AllOf(HasSubstr("chain.urdf: link 'link_3': <collision>: " + problem),
                      HasSubstr("is larger than a hand link may be (1 m)")));
  }
  // At the limit it loads.
  std::string urdf = chain_urdf(4);
  urdf.replace(urdf.rfind(box), box.size(), "<sphere radius=\"0.5\"/>");
  EXPECT_EQ(chain_load_message(dir, urdf), "(no error)");
}

// The shipped hands (description and URDF), each file mutated 300 times with seeds 0-299 beside
// the other one intact: each loads or fails with an InputError naming a file of the hand's
// folder (an abort or a crash fails the whole test binary).
TEST(HandInputBounds, EveryMutationOfTheShippedHandsLoadsOrFailsWithAnInputErrorNamingAFile) {
  const std::vector<std::pair<std::string, std::string>> hands = {{"barrett", "bh8_282"},
                                                                  {"gripper", "parallel_jaw"}};
  for (const auto& [folder, stem] : hands) {
    const fs::path source = testing::source_dir() / "hands" / folder;
    for (const std::string& mutated_file : {stem + ".hand.json", stem + ".urdf"}) {
      const fs::path dir = scratch("mutated_" + stem);
      for (const auto& entry : fs::directory_iterator(source))
        fs::copy_file(entry.path(), dir / entry.path().filename(),
                      fs::copy_options::overwrite_existing);
      std::ifstream in(source / mutated_file, std::ios::binary);
      std::stringstream whole;
      whole << in.rdbuf();
      for (std::uint32_t seed = 0; seed < 300; ++seed) {
        std::ofstream(dir / mutated_file, std::ios::binary | std::ios::trunc)
            << testing::mutated(whole.str(), seed);
        const std::string message = load_message(dir / (stem + ".hand.json"));
        if (message == "(no error)") continue;
        ASSERT_THAT(message, HasSubstr(dir.string())) << mutated_file << " seed " << seed;
        ASSERT_EQ(message.find('\n'), std::string::npos) << mutated_file << " seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace primgrasp
