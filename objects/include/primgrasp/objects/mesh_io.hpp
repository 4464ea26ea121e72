#pragma once
/// Mesh files through assimp: OBJ, STL, PLY, DAE, glTF (and whatever else assimp reads).
#include <filesystem>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <string>

namespace primgrasp {

/// Reads every mesh of the file into one triangle mesh (node transforms applied, polygons
/// triangulated, vertices at identical positions welded across meshes so a closed surface
/// stays closed; points and lines dropped), each vertex multiplied by `scale`. An open surface
/// (a scan) loads too: is_closed() tells. A binary PLY whose first data byte is a whitespace
/// byte is refused (assimp 5.2 misreads it and aborts); save_mesh never writes one.
/// Throws InputError "<file>: <problem>" when the file is missing, unreadable or has no
/// triangles, or scale is not finite and positive.
TriangleMesh load_mesh(const std::filesystem::path& file, double scale = 1.0);

/// Writes a mesh in the format named by `format_id` (assimp's export ids: "obj", "stl",
/// "stlb", "ply", "plyb", "collada", "gltf2", "glb2"), through a temporary file renamed into
/// place. Throws InputError on an unknown format or a write failure.
void save_mesh(const TriangleMesh& mesh, const std::filesystem::path& file,
               const std::string& format_id);

}  // namespace primgrasp
