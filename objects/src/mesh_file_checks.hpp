#pragma once
// Checks of a mesh file made before assimp 5.2 reads it, for the inputs assimp does not refuse
// itself but hangs, aborts or overflows its stack on (mesh_io.cpp).
#include <filesystem>

namespace primgrasp {

/// Deepest node tree a glTF or COLLADA file may have (nodes in a chain from a scene's root; for
/// COLLADA, XML elements of any kind). assimp builds and validates the tree recursively and
/// overflows its stack at about 20,000 levels; real files nest a few dozen.
inline constexpr int kMaxMeshNodeDepth = 1000;

/// Whether assimp 5.2 would skip `c` after end_header (a whitespace byte).
bool is_space_byte(unsigned char c);

/// A file assimp takes for PLY (by the extension or a "ply" magic in any case): its header, and
/// its data against it (binary: long enough; ASCII: every value, ply_ascii_data.hpp). Throws
/// InputError "<file>: <problem>"; other files pass untouched.
void check_ply_header(const std::filesystem::path& file);

/// A file assimp takes for OFF (by the extension or an "off" magic in any case): its vertex and
/// face counts, as assimp 5.2 reads them, no more than the bytes after them (a vertex or a face
/// is a line of at least one byte). assimp allocates both arrays from the counts before it reads
/// a line, so a count the file cannot hold is an allocation of up to 68 GB. Throws InputError
/// "<file>: <problem>"; other files, and headers assimp refuses itself, pass untouched.
void check_off_header(const std::filesystem::path& file);

/// A .gltf or .glb file: its node tree no deeper than kMaxMeshNodeDepth, and no node that is
/// its own ancestor. Throws InputError "<file>: <problem>"; other files, and glTF files too
/// malformed to follow, pass untouched (assimp refuses those itself).
void check_gltf_node_depth(const std::filesystem::path& file);

/// A .dae (COLLADA) file: its XML elements nested no deeper than kMaxMeshNodeDepth. Throws
/// InputError "<file>: <problem>"; other files pass untouched.
void check_collada_nesting(const std::filesystem::path& file);

}  // namespace primgrasp
