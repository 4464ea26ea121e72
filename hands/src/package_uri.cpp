#include "package_uri.hpp"

#include <cstdlib>
#include <primgrasp/objects/error.hpp>
#include <vector>

namespace primgrasp {

namespace fs = std::filesystem;

namespace {

/// The package path in search order: the caller's folders, then ROS_PACKAGE_PATH's.
std::vector<fs::path> package_folders(const HandLoadOptions& options) {
  std::vector<fs::path> folders = options.package_path;
  if (const char* env = std::getenv("ROS_PACKAGE_PATH"); env != nullptr) {
    const std::string path = env;
    for (std::size_t start = 0; start <= path.size();) {
      const std::size_t end = std::min(path.find(':', start), path.size());
      if (end > start) folders.emplace_back(path.substr(start, end - start));
      start = end + 1;
    }
  }
  return folders;
}

}  // namespace

fs::path resolve_reference(const std::string& reference, const fs::path& base_dir,
                           const HandLoadOptions& options, const std::string& context) {
  const std::string package_scheme = "package://";
  const std::string file_scheme = "file://";
  if (reference.rfind(file_scheme, 0) == 0) return fs::path(reference.substr(file_scheme.size()));
  if (reference.rfind(package_scheme, 0) != 0) {
    const fs::path path(reference);
    return path.is_absolute() ? path : base_dir / path;
  }
  const std::string rest = reference.substr(package_scheme.size());
  const std::size_t slash = rest.find('/');
  const std::string package = rest.substr(0, slash);
  const fs::path inside =
      slash == std::string::npos ? fs::path() : fs::path(rest.substr(slash + 1));
  if (package.empty())
    throw InputError(context + ": cannot resolve '" + reference + "': no package name");
  const std::vector<fs::path> folders = package_folders(options);
  std::string searched;
  for (const fs::path& folder : folders) {
    std::error_code ec;
    // A folder holding the package, or the package folder itself (ROS finds packages by
    // their package.xml; the published data sets have none, so the folder name decides).
    if (fs::is_directory(folder / package, ec)) return folder / package / inside;
    if (folder.filename() == package && fs::is_directory(folder, ec)) return folder / inside;
    searched += (searched.empty() ? "" : ", ") + folder.string();
  }
  throw InputError(context + ": cannot resolve '" + reference + "': package '" + package +
                   "' not found in the package path (" +
                   (searched.empty() ? std::string("empty: give --package-path or ROS_PACKAGE_PATH")
                                     : "searched " + searched) +
                   ")");
}

}  // namespace primgrasp
