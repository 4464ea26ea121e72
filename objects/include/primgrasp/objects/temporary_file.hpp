#pragma once
/// Where a writer puts a file before renaming it onto its target, so that no reader ever sees
/// half a file (scene, mesh, cloud and -o outputs).
#include <filesystem>

namespace primgrasp {

/// The hidden temporary beside `target`: "<dir>/.<name>.tmp<pid>". Temporaries of the same
/// target left by processes that no longer run (a run killed mid-write) are removed first, so
/// they do not pile up.
std::filesystem::path temporary_beside(const std::filesystem::path& target);

}  // namespace primgrasp
