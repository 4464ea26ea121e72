// The "closed" pre-grasp: every closing DOF at its closing limit, derived for a URDF alone and
// the default of a description's "closed" entry.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

fs::path gripper_dir() { return testing::source_dir() / "hands" / "gripper"; }

/// The gripper's description with `pregrasps` replaced, written beside a copy of its URDF.
fs::path gripper_with_pregrasps(const std::string& name, const std::string& pregrasps) {
  const fs::path dir = testing::scratch_dir(name);
  fs::copy_file(gripper_dir() / "parallel_jaw.urdf", dir / "parallel_jaw.urdf",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "jaw.hand.json") << R"({ "name": "jaw", "urdf": "parallel_jaw.urdf",
    "palm_link": "gripper_palm_link",
    "dofs": [ { "name": "opening", "closing": "negative",
      "joints": [ { "joint": "gripper_left_finger_joint", "multiplier": 0.5, "offset": 0.0 },
                  "gripper_right_finger_joint" ] } ],
    "pregrasps": )" << pregrasps << " }";
  return dir / "jaw.hand.json";
}

TEST(ClosedPregrasp, DofValuesAreAtTheClosingLimitOrTheOpenEndWhenNotClosing) {
  HandDof closes_up;
  closes_up.lower = -0.2;
  closes_up.upper = 1.5;
  closes_up.closing_sign = 1;
  EXPECT_DOUBLE_EQ(closes_up.closed_value(), 1.5);
  HandDof closes_down = closes_up;
  closes_down.closing_sign = -1;
  EXPECT_DOUBLE_EQ(closes_down.closed_value(), -0.2);
  HandDof spread = closes_up;
  spread.closing_sign = 0;  // held: closed as open
  EXPECT_DOUBLE_EQ(spread.closed_value(), spread.open_value());
}

TEST(ClosedPregrasp, UrdfAloneDerivesTheOpenPinchFirstThenClosed) {
  const fs::path dir = testing::scratch_dir("closed_pregrasp_urdf_alone");
  fs::copy_file(gripper_dir() / "parallel_jaw.urdf", dir / "jaw.urdf",
                fs::copy_options::overwrite_existing);
  const HandModel hand = HandModel::load(dir / "jaw.urdf");
  ASSERT_EQ(hand.pregrasps().size(), 2u);
  EXPECT_EQ(hand.pregrasps()[0].kind, Pregrasp::Pinch);
  EXPECT_NEAR(hand.pregrasps()[0].dofs[0], 0.0425, 1e-12);  // the left finger's joint, open
  EXPECT_EQ(hand.pregrasps()[1].kind, Pregrasp::Closed);
  EXPECT_NEAR(hand.pregrasp(Pregrasp::Closed).dofs[0], 0.0, 1e-12);
  const auto poses = hand.link_poses(hand.joint_values(hand.pregrasp(Pregrasp::Closed).dofs));
  EXPECT_NEAR((poses[1].translation() - poses[2].translation()).norm(), 0.0, 1e-12);
}

TEST(ClosedPregrasp, DescriptionEntryDefaultsEveryDofToClosedAndTakesGivenValues) {
  const HandModel hand = HandModel::load(gripper_with_pregrasps(
      "closed_pregrasp_entry", R"([ { "name": "pinch" }, { "name": "closed" } ])"));
  EXPECT_NEAR(hand.pregrasp(Pregrasp::Pinch).dofs[0], 0.085, 1e-12);
  EXPECT_NEAR(hand.pregrasp(Pregrasp::Closed).dofs[0], 0.0, 1e-12);
  const HandModel partly = HandModel::load(gripper_with_pregrasps(
      "closed_pregrasp_value", R"([ { "name": "closed", "dofs": { "opening": 0.01 } } ])"));
  EXPECT_NEAR(partly.pregrasp(Pregrasp::Closed).dofs[0], 0.01, 1e-12);
}

TEST(ClosedPregrasp, UnknownPregraspNameListsClosedAmongTheKinds) {
  const fs::path file =
      gripper_with_pregrasps("closed_pregrasp_unknown", R"([ { "name": "shut" } ])");
  try {
    HandModel::load(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() +
                  ": pregrasps[0].name: unknown pre-grasp 'shut' (cylindrical, "
                  "spherical, pinch, hook, closed)");
  }
}

}  // namespace
}  // namespace primgrasp
