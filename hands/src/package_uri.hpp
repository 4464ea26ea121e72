#pragma once
// Private: the file a URDF or description reference names (package://, file:// or a path).
#include <filesystem>
#include <primgrasp/hands/hand_model.hpp>
#include <string>

namespace primgrasp {

/// The file `reference` names: "package://NAME/rest" against options.package_path, then
/// ROS_PACKAGE_PATH (hands/README.md); "file:///abs"; or a path, relative to `base_dir`.
/// Throws InputError "<context>: cannot resolve '<reference>': ..." naming the folders
/// searched when no package folder of that name exists.
std::filesystem::path resolve_reference(const std::string& reference,
                                        const std::filesystem::path& base_dir,
                                        const HandLoadOptions& options, const std::string& context);

}  // namespace primgrasp
