// The hands primgrasp ships, by name (hands/README.md), found in PRIMGRASP_HANDS_DIR, the
// source tree or the install tree.
#include <array>
#include <cstdlib>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <utility>

namespace primgrasp {

namespace fs = std::filesystem;

namespace {

/// Name -> description, relative to the hands folder; sorted by name.
constexpr std::array<std::pair<const char*, const char*>, 4> kShipped = {{
    {"allegro", "allegro.hand.json"},
    {"barrett", "barrett/bh8_282.hand.json"},
    {"gripper", "gripper/parallel_jaw.hand.json"},
    {"panda", "panda.hand.json"},
}};

std::vector<fs::path> hands_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("PRIMGRASP_HANDS_DIR"); env != nullptr && *env != '\0')
    dirs.emplace_back(env);
  dirs.emplace_back(PRIMGRASP_SOURCE_HANDS_DIR);
  dirs.emplace_back(PRIMGRASP_INSTALL_HANDS_DIR);
  return dirs;
}

/// The first existing `relative` in the hands folders; throws InputError naming the tries.
fs::path find_in_hands_dirs(const std::string& name, const fs::path& relative) {
  std::string tried;
  for (const fs::path& dir : hands_dirs()) {
    const fs::path file = dir / relative;
    std::error_code ec;
    if (fs::is_regular_file(file, ec)) return file;
    tried += (tried.empty() ? "" : ", ") + file.string();
  }
  throw InputError("hand '" + name + "': " + relative.string() +
                   " not found (set PRIMGRASP_HANDS_DIR); tried " + tried);
}

}  // namespace

std::vector<std::string> HandModel::hand_names() {
  std::vector<std::string> names;
  for (const auto& [name, file] : kShipped) names.emplace_back(name);
  return names;
}

std::optional<fs::path> HandModel::shipped_hand_file(const std::string& name) {
  for (const auto& [shipped, file] : kShipped)
    if (name == shipped) return find_in_hands_dirs(name, file);
  return std::nullopt;
}

HandModel HandModel::find(const std::string& name_or_path, const HandLoadOptions& options) {
  if (const auto file = shipped_hand_file(name_or_path)) return load(*file, options);
  std::error_code ec;
  const fs::path path(name_or_path);
  // A path: something that exists, or names a file by its folder or extension (so a
  // mistyped path says the file is missing rather than listing hand names).
  if (fs::exists(path, ec) || name_or_path.find('/') != std::string::npos ||
      path.extension() == ".json" || path.extension() == ".urdf")
    return load(path, options);
  std::string names;
  for (const std::string& name : hand_names()) names += (names.empty() ? "" : ", ") + name;
  throw InputError("hand '" + name_or_path + "': no shipped hand of that name (shipped: " + names +
                   "; or give a .hand.json or .urdf path)");
}

HandModel HandModel::barrett() { return load(*shipped_hand_file("barrett")); }

}  // namespace primgrasp
