#pragma once
/// Test access to the third-party data of ../shared/data (PRIMGRASP_DATA) and to the source tree.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace primgrasp::testing {

/// $PRIMGRASP_DATA when it is set and names a folder.
inline std::optional<std::filesystem::path> data_dir() {
  const char* env = std::getenv("PRIMGRASP_DATA");
  if (env == nullptr || *env == '\0') return std::nullopt;
  std::filesystem::path dir(env);
  if (!std::filesystem::is_directory(dir)) return std::nullopt;
  return dir;
}

/// A scratch folder for one test program's files, created on first use:
/// <gtest temp dir>/primgrasp_<name>_<pid> (the pid keeps parallel CTest runs apart).
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("primgrasp_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// The repository root (compiled in).
inline std::filesystem::path source_dir() { return PRIMGRASP_TEST_SOURCE_DIR; }

}  // namespace primgrasp::testing

/// Skips the current test with a message unless the third-party data is there; binds `var`.
#define PRIMGRASP_REQUIRE_DATA(var)                                                           \
  const auto var##_opt = ::primgrasp::testing::data_dir();                                    \
  if (!var##_opt) GTEST_SKIP() << "PRIMGRASP_DATA is not set: third-party data test skipped"; \
  const std::filesystem::path var = *var##_opt
