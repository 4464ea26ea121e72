#pragma once
// The example scenes (examples/scenes/*.json) the plan tests run on.
#include <algorithm>
#include <filesystem>
#include <primgrasp/objects/scene.hpp>
#include <string>
#include <vector>

#include "support/test_data.hpp"

namespace primgrasp::testing {

/// Every example scene, sorted by file name.
inline std::vector<std::filesystem::path> example_scenes() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(source_dir() / "examples" / "scenes"))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// One example scene by file name ("bottle.json").
inline Scene example_scene(const std::string& file) {
  return load_scene(source_dir() / "examples" / "scenes" / file);
}

}  // namespace primgrasp::testing
