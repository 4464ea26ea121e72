#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/temporary_file.hpp>
#include <system_error>
#include <vector>

#include "mesh_file_checks.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

// The triangles of one mesh placed by T (node to file frame), appended to `out`. Vertices at
// exactly the same position are welded across meshes and faces (assimp joins only within a
// mesh, and not where normals or texture coordinates differ), so a closed surface stays closed.
void append_mesh(const aiMesh& mesh, const Eigen::Matrix4d& T, double scale,
                 std::map<std::array<double, 3>, int>& index, TriangleMesh& out) {
  // SortByPType put points and lines in meshes of their own: their vertices are no surface.
  if ((mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) return;
  std::vector<int> vertex_index(mesh.mNumVertices);
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D& a = mesh.mVertices[v];
    const Eigen::Vector3d p = scale * (T * Eigen::Vector4d(a.x, a.y, a.z, 1.0)).head<3>();
    const auto [it, inserted] =
        index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, out.vertices.size());
    if (inserted) out.vertices.push_back(p);
    vertex_index[v] = it->second;
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines: not part of a surface
    const Eigen::Vector3i t(vertex_index[face.mIndices[0]], vertex_index[face.mIndices[1]],
                            vertex_index[face.mIndices[2]]);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // collapsed by the weld
    out.triangles.push_back(t);
  }
}

// Gathers the triangles of every mesh of the node tree, with the node transforms applied. The
// walk keeps its own stack: a file may nest nodes deeper than the call stack would allow.
TriangleMesh collect_triangles(const aiScene& scene, double scale) {
  TriangleMesh out;
  std::map<std::array<double, 3>, int> index;
  struct Pending {
    const aiNode* node;
    Eigen::Matrix4d T_file_parent;
  };
  std::vector<Pending> stack{{scene.mRootNode, Eigen::Matrix4d::Identity()}};
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    const aiNode& node = *pending.node;
    const Eigen::Matrix4d T = pending.T_file_parent * to_eigen(node.mTransformation);
    for (unsigned m = 0; m < node.mNumMeshes; ++m)
      append_mesh(*scene.mMeshes[node.mMeshes[m]], T, scale, index, out);
    // Children pushed last to first, so they are visited in file order (the vertex order of
    // the result stays what a depth-first recursion gives).
    for (unsigned c = node.mNumChildren; c-- > 0;) stack.push_back({node.mChildren[c], T});
  }
  return out;
}

// assimp 5.2's ValidateDataStructure lets two corruptions through that abort its triangulation
// (an ai_assert, "numOut != pMesh->mNumFaces"): a face with no vertex indices, and a mesh
// marked as holding polygons without a face of more than three vertices. Mutated PLY, OBJ and
// STL files make both; they are refused here, between reading and post-processing.
void check_faces(const aiScene& scene, const std::string& name) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    const std::string where = name + ": mesh " + std::to_string(m) + ", face ";
    bool has_polygon = false;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 0 || face.mIndices == nullptr)
        throw InputError(where + std::to_string(f) + ": no vertex indices (a corrupt file?)");
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw InputError(where + std::to_string(f) + ": vertex index " +
                           std::to_string(face.mIndices[k]) + " is beyond the mesh's " +
                           std::to_string(mesh.mNumVertices) + " vertices");
      has_polygon = has_polygon || face.mNumIndices > 3;
    }
    if ((mesh.mPrimitiveTypes & aiPrimitiveType_POLYGON) != 0 && !has_polygon)
      throw InputError(name + ": mesh " + std::to_string(m) +
                       " is marked as holding polygons but has none (a corrupt file?)");
  }
}

// The first byte of a binary little-endian PLY's data is the low byte of vertex 0's x (float).
unsigned char first_ply_byte(const Eigen::Vector3d& v) {
  const float x = static_cast<float>(v.x());
  unsigned char bytes[sizeof x];
  std::memcpy(bytes, &x, sizeof x);
  return bytes[0];
}

// The same mesh with a vertex whose x does not start with a whitespace byte moved to the front,
// so assimp reads the binary PLY back (see check_ply_header).
TriangleMesh with_readable_first_vertex(const TriangleMesh& mesh) {
  TriangleMesh out = mesh;
  for (size_t k = 0; k < mesh.vertices.size(); ++k) {
    if (is_space_byte(first_ply_byte(mesh.vertices[k]))) continue;
    if (k == 0) return out;
    std::swap(out.vertices[0], out.vertices[k]);
    const int ik = static_cast<int>(k);
    for (Eigen::Vector3i& t : out.triangles)
      for (int i = 0; i < 3; ++i) t[i] = t[i] == 0 ? ik : (t[i] == ik ? 0 : t[i]);
    return out;
  }
  return out;
}

}  // namespace

TriangleMesh load_mesh(const fs::path& file, double scale) {
  const std::string name = file.string();
  if (!std::isfinite(scale) || !(scale > 0.0))
    throw InputError(name + ": scale: must be finite and positive, got " + format_number(scale));
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(name + ": no such file");
  if (fs::is_directory(file, ec)) throw InputError(name + ": is a directory, not a mesh file");
  if (!fs::is_regular_file(file, ec)) throw InputError(name + ": not a regular file");
  check_ply_header(file);
  check_off_header(file);
  check_gltf_node_depth(file);
  check_collada_nesting(file);
  Assimp::Importer importer;
  // Read and validate first, check what validation lets through, then post-process: the steps
  // would otherwise read through a corrupt structure (face indices out of range, empty meshes).
  const aiScene* scene = importer.ReadFile(name, aiProcess_ValidateDataStructure);
  if (scene != nullptr && scene->mRootNode != nullptr) {
    check_faces(*scene, name);
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                         aiProcess_SortByPType);
  }
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string why = importer.GetErrorString();
    for (char& c : why)
      if (c == '\n' || c == '\r') c = ' ';
    throw InputError(name + ": cannot read the mesh: " + (why.empty() ? "unknown error" : why));
  }
  TriangleMesh mesh = collect_triangles(*scene, scale);
  if (mesh.triangles.empty()) throw InputError(name + ": the file holds no triangles");
  for (const Eigen::Vector3d& v : mesh.vertices)
    if (!v.allFinite()) throw InputError(name + ": a vertex is not finite");
  return mesh;
}

void save_mesh(const TriangleMesh& given, const fs::path& file, const std::string& format_id) {
  const TriangleMesh mesh = format_id == "plyb" ? with_readable_first_vertex(given) : given;
  const std::string name = file.string();
  Assimp::Exporter exporter;
  bool known = false;
  for (size_t i = 0; i < exporter.GetExportFormatCount(); ++i)
    if (format_id == exporter.GetExportFormatDescription(i)->id) known = true;
  if (!known) throw InputError(name + ": unknown mesh format id \"" + format_id + "\"");
  if (mesh.empty()) throw InputError(name + ": cannot save a mesh without triangles");

  // A scene of one node holding one mesh with one (default) material: what every exporter needs.
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("root");
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { new aiMesh() };
  aiMesh& out = *scene->mMeshes[0];
  out.mMaterialIndex = 0;
  out.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out.mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  out.mVertices = new aiVector3D[out.mNumVertices];
  for (unsigned v = 0; v < out.mNumVertices; ++v)
    out.mVertices[v] = aiVector3D(static_cast<ai_real>(mesh.vertices[v].x()),
                                  static_cast<ai_real>(mesh.vertices[v].y()),
                                  static_cast<ai_real>(mesh.vertices[v].z()));
  out.mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  out.mFaces = new aiFace[out.mNumFaces];
  for (unsigned f = 0; f < out.mNumFaces; ++f) {
    out.mFaces[f].mNumIndices = 3;
    out.mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) out.mFaces[f].mIndices[k] = mesh.triangles[f][k];
  }

  // Some formats write companion files (OBJ its .mtl, glTF its .bin) named after the main file,
  // so export into a private folder beside the target under the final name, then move every
  // file into place, the main file last.
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const fs::path temp_dir = temporary_beside(file);
  std::error_code ec;
  fs::remove_all(temp_dir, ec);
  if (!fs::create_directory(temp_dir, ec))
    throw InputError(name + ": cannot write into " + dir.string() + ": " + ec.message());
  const fs::path temp = temp_dir / file.filename();
  if (exporter.Export(scene.get(), format_id, temp.string()) != AI_SUCCESS) {
    const std::string why = exporter.GetErrorString();
    fs::remove_all(temp_dir, ec);
    throw InputError(name + ": cannot write the mesh: " + why);
  }
  for (const auto& entry : fs::directory_iterator(temp_dir)) {
    if (entry.path().filename() == file.filename()) continue;
    fs::rename(entry.path(), dir / entry.path().filename(), ec);
  }
  fs::rename(temp, file, ec);
  std::error_code ignored;
  fs::remove_all(temp_dir, ignored);
  if (ec) throw InputError(name + ": cannot move the written file into place: " + ec.message());
}

}  // namespace primgrasp
