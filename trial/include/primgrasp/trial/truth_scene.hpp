#pragma once
/// Reading a truth scene: a scene file whose meshes may live in the third-party data folder.
#include <filesystem>
#include <primgrasp/objects/scene.hpp>

namespace primgrasp::trial {

/// The prefix of a scene file's mesh path that stands for the folder $PRIMGRASP_DATA names
/// (the project's third-party data, never committed): "$PRIMGRASP_DATA/objects/x.ply".
inline constexpr const char* kDataPrefix = "$PRIMGRASP_DATA/";

/// load_scene(file), except that a mesh path starting with kDataPrefix is resolved against the
/// environment variable PRIMGRASP_DATA. Throws InputError as load_scene does, and
/// "<file>: objects[i].mesh: names $PRIMGRASP_DATA, which is not set" when it is needed and
/// unset.
Scene load_truth_scene(const std::filesystem::path& file);

}  // namespace primgrasp::trial
