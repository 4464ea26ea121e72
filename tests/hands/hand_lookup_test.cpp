// Finding the shipped hands: PRIMGRASP_HANDS_DIR first, then the source tree; a URDF path
// stands for the description beside it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <sstream>

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
const fs::path kHands = fs::path(PRIMGRASP_TEST_SOURCE_DIR) / "hands";

/// Sets an environment variable for one scope.
struct ScopedEnv {
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }
  const char* name_;
  std::optional<std::string> old_;
};

TEST(HandLookup, BarrettPrefersPrimgraspHandsDir) {
  const fs::path dir = fs::path(::testing::TempDir()) / "primgrasp_hands_dir";
  fs::create_directories(dir / "barrett");
  fs::copy_file(kHands / "barrett" / "bh8_282.urdf", dir / "barrett" / "bh8_282.urdf",
                fs::copy_options::overwrite_existing);
  std::ifstream in(kHands / "barrett" / "bh8_282.hand.json");
  std::stringstream text;
  text << in.rdbuf();
  std::string description = text.str();
  description.replace(description.find("barrett_bh8_282"), 15, "barrett_copy");
  std::ofstream(dir / "barrett" / "bh8_282.hand.json") << description;
  {
    ScopedEnv env("PRIMGRASP_HANDS_DIR", dir.string());
    EXPECT_EQ(HandModel::barrett().name(), "barrett_copy");
  }
  {
    // A directory without the hand: fall back to the source tree.
    ScopedEnv env("PRIMGRASP_HANDS_DIR", (dir / "empty").string());
    EXPECT_EQ(HandModel::barrett().name(), "barrett_bh8_282");
  }
}

TEST(HandLookup, UrdfPathLoadsTheDescriptionBesideIt) {
  const HandModel hand = HandModel::load(kHands / "gripper" / "parallel_jaw.urdf");
  EXPECT_EQ(hand.name(), "parallel_jaw");
  EXPECT_EQ(hand.description_file().filename(), "parallel_jaw.hand.json");
}

TEST(HandLookup, UrdfWithoutDescriptionOrPalmGeometryNamesTheProblem) {
  const fs::path urdf = fs::path(::testing::TempDir()) / "primgrasp_lonely.urdf";
  std::ofstream(urdf) << "<robot name=\"lonely\"><link name=\"a\"/></robot>\n";
  EXPECT_THAT([&] { HandModel::load(urdf); },
              ::testing::ThrowsMessage<InputError>(::testing::AllOf(
                  ::testing::HasSubstr("primgrasp_lonely.urdf"),
                  ::testing::HasSubstr("no link rigid with the root link 'a' has collision "
                                       "geometry (no palm)"))));
}

TEST(HandLookup, CopiesShareTheModel) {
  const HandModel a = HandModel::barrett();
  const HandModel b = a;  // NOLINT: the copy is the point
  EXPECT_EQ(&a.links(), &b.links());
}

}  // namespace
}  // namespace primgrasp
