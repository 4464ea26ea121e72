// temporary_beside(): the writers' hidden temporaries, and the cleaning of those a killed run
// left behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/objects/temporary_file.hpp>
#include <string>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

/// The pid of a process that ran and is gone (a child that exited and was reaped).
pid_t finished_pid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  return child;
}

TEST(TemporaryFile, IsHiddenBesideTheTargetAndNamedByThisProcess) {
  const fs::path target = testing::scratch_dir("temporary") / "out.json";
  EXPECT_EQ(temporary_beside(target),
            target.parent_path() / (".out.json.tmp" + std::to_string(getpid())));
}

TEST(TemporaryFile, LeftoversOfFinishedRunsAreRemovedAndOthersKept) {
  const fs::path dir = testing::scratch_dir("temporary_stale");
  const fs::path target = dir / "plan.json";
  const fs::path stale_file = dir / (".plan.json.tmp" + std::to_string(finished_pid()));
  const fs::path stale_folder = dir / (".plan.json.tmp" + std::to_string(finished_pid()));
  const fs::path running = dir / (".plan.json.tmp" + std::to_string(getppid()));
  const fs::path other_target = dir / (".other.json.tmp" + std::to_string(finished_pid()));
  const fs::path not_a_pid = dir / ".plan.json.tmpabc";
  std::ofstream(stale_file) << "half";
  fs::create_directories(stale_folder / "inner");
  for (const fs::path& f : {running, other_target, not_a_pid}) std::ofstream(f) << "x";
  temporary_beside(target);
  EXPECT_FALSE(fs::exists(stale_file));
  EXPECT_FALSE(fs::exists(stale_folder));
  EXPECT_TRUE(fs::exists(running));
  EXPECT_TRUE(fs::exists(other_target));
  EXPECT_TRUE(fs::exists(not_a_pid));
}

TEST(TemporaryFile, SavingASceneCleansTheTemporaryAKilledSaveLeft) {
  const fs::path dir = testing::scratch_dir("temporary_scene");
  const fs::path target = dir / "scene.json";
  const fs::path stale = dir / (".scene.json.tmp" + std::to_string(finished_pid()));
  std::ofstream(stale) << "{\"objects\": [";
  save_scene(load_scene(testing::source_dir() / "examples" / "scenes" / "box.json"), target);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_EQ(load_scene(target).objects.size(), 1u);
}

}  // namespace
}  // namespace primgrasp
