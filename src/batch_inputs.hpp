#pragma once
/// The OBJECTS of `primgrasp batch`: a folder of meshes, a list file, or one scene or mesh.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <primgrasp/objects/material.hpp>
#include <string>
#include <vector>

namespace primgrasp::cli {

/// One input of a batch with the options its list line gives.
struct BatchInput {
  std::filesystem::path path;        ///< the file to plan (a mesh, a scene or a cloud)
  double scale = 1.0;                ///< lengths multiplied by this (list `scale=`, `units=mm`)
  std::optional<Material> material;  ///< overrides every object's material (list `material=`)
  /// SHA-256 of the file's bytes and of the options above: what a rerun and a shard go by.
  std::string content_hash;
  /// Empty when the file could be read and its options are valid; else why not (the input is
  /// then stored as failed, and the batch goes on).
  std::string error;
};

/// The inputs `objects` names, in a stable order:
/// - a folder: every mesh file below it (.ply .obj .stl .dae .gltf .glb, any case), sorted by
///   path;
/// - a list file (.txt or .list): one path a line, relative to the list file, optionally
///   followed by `scale=S`, `units=m|mm` and `material=NAME` (wood, glass, ...); `#` starts a
///   comment, blank lines are skipped;
/// - any other file: that one input (a scene .json, a mesh or a cloud).
/// `scale` multiplies every input's scale (the command's --units mm gives 0.001). Throws
/// InputError naming `objects` (or the list file's line) when it does not exist or a line
/// cannot be parsed.
std::vector<BatchInput> batch_inputs(const std::filesystem::path& objects, double scale);

/// Which of `shards` slices the input falls in (0 .. shards-1), by its content hash: stable
/// whatever the order or the number of other inputs.
std::uint64_t shard_of(const BatchInput& input, std::uint64_t shards);

}  // namespace primgrasp::cli
