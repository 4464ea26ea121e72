#pragma once
// Private: collision meshes read once per file, shared by every hand that uses them.
#include <filesystem>
#include <memory>
#include <primgrasp/objects/triangle_mesh.hpp>

namespace primgrasp {

/// The mesh in `file` (through load_mesh, i.e. assimp), read once per file and modification
/// time while any hand still holds it: a Panda's two fingers, or many loads of one hand, share
/// one copy. Thread safe. Throws InputError as load_mesh does.
std::shared_ptr<const TriangleMesh> cached_mesh(const std::filesystem::path& file);

}  // namespace primgrasp
