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
#include <sstream>
#include <system_error>

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

// Gathers the triangles of every mesh under `node`, with the node transforms applied. Vertices
// at exactly the same position are welded across meshes and faces (assimp joins only within a
// mesh, and not where normals or texture coordinates differ), so a closed surface stays closed.
void collect(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& T_parent,
             double scale, std::map<std::array<double, 3>, int>& index, TriangleMesh& out) {
  const Eigen::Matrix4d T = T_parent * to_eigen(node.mTransformation);
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    // SortByPType put points and lines in meshes of their own: their vertices are no surface.
    if ((mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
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
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], T, scale, index, out);
}

bool is_space_byte(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/// The bytes of a PLY scalar type in binary data; 0 for a name that is not one.
int ply_type_size(const std::string& type) {
  static const std::map<std::string, int> sizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

/// Non-blank lines from `offset` to the end of the file; -1 when a byte there is not text (a
/// NUL or another control byte in ASCII data makes assimp misread the numbers around it).
double ascii_data_lines(const fs::path& file, std::size_t offset) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  double lines = 0;
  for (std::string line; std::getline(in, line);) {
    for (const char c : line)
      if (c != '\t' && c != '\r' && !(c >= 0x20 && c < 0x7f)) return -1;
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++lines;
  }
  return lines;
}

// A PLY's header, checked before assimp reads the file: assimp 5.2 loops forever on a header
// without "end_header", trusts element counts (a cut-off file then crashes its
// post-processing) and skips whitespace after "end_header", so a binary PLY whose first data
// byte happens to be a whitespace byte is misread and trips an assertion that aborts; a header
// line it does not understand makes it misread the data, and its triangulation asserts on the
// faces that come out. Each is refused with a message instead.
void check_ply_header(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.rfind("ply", 0) != 0) return;
  const size_t end = head.find("end_header");
  if (end == std::string::npos)
    throw InputError(file.string() + ": PLY header without end_header in its first 64 KiB");
  // Each element is a line of ASCII data, or at least its scalar properties' bytes (and its
  // lists' counts) of binary data: a cut-off file is refused here, not misread by assimp.
  std::error_code ec;
  const auto file_size = static_cast<double>(fs::file_size(file, ec));
  std::istringstream header(head.substr(0, end));
  double elements = 0.0, min_bytes = 0.0, element_count = 0.0;
  bool ascii = false;
  int number = 0;
  for (std::string line; std::getline(header, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto refuse = [&](const std::string& problem) {
      throw InputError(file.string() + ": PLY header line " + std::to_string(number) + ": " +
                       problem);
    };
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (number == 1 || keyword == "comment" || keyword == "obj_info") continue;
    if (!std::all_of(line.begin(), line.end(),
                     [](char c) { return c == '\t' || (c >= 0x20 && c < 0x7f); }))
      refuse("not text");
    if (keyword.empty()) continue;
    if (keyword == "format") {
      std::string format;
      if (!(words >> format) ||
          (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian"))
        refuse("format must be ascii, binary_little_endian or binary_big_endian");
      ascii = format == "ascii";
    } else if (keyword == "element") {
      std::string name;
      if (!(words >> name >> element_count) || !(words >> std::ws).eof() ||
          !(element_count >= 0.0) || element_count != std::floor(element_count))
        refuse("malformed element '" + line + "'");
      elements += element_count;
    } else if (keyword == "property") {
      std::string type, name;
      if (!(words >> type)) refuse("property without a type");
      int bytes = 0;
      if (type == "list") {
        std::string count_type;
        if (!(words >> count_type >> type) || ply_type_size(count_type) == 0)
          refuse("malformed list property '" + line + "'");
        bytes = ply_type_size(count_type);
      } else {
        bytes = ply_type_size(type);
      }
      if (ply_type_size(type) == 0 || !(words >> name) || !(words >> std::ws).eof())
        refuse("malformed property '" + line + "'");
      min_bytes += element_count * bytes;
    } else {
      refuse("unknown keyword '" + keyword + "'");
    }
  }
  size_t data = end + 10;
  if (data < head.size() && head[data] == '\r') ++data;
  if (data >= head.size() || head[data] != '\n')
    throw InputError(file.string() + ": PLY header: end_header must end its line");
  ++data;
  const double data_bytes = file_size - static_cast<double>(data);
  const double lines = ascii ? ascii_data_lines(file, data) : 0.0;
  if (ascii && lines < 0)
    throw InputError(file.string() + ": ASCII PLY data holds a byte that is not text");
  if (ascii ? lines < elements : data_bytes < min_bytes)
    throw InputError(file.string() + ": PLY data is shorter than its header's " +
                     format_number(elements) + " elements need (a cut-off file?)");
  if (ascii) return;
  if (data < head.size() && is_space_byte(static_cast<unsigned char>(head[data])))
    throw InputError(file.string() +
                     ": binary PLY whose data starts with a whitespace byte, which assimp 5.2 "
                     "misreads; convert it to ASCII PLY or another format");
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
  Assimp::Importer importer;
  // ValidateDataStructure first: it refuses what a corrupt file leaves (face indices out of
  // range, empty meshes) before the other steps would read through it.
  const aiScene* scene =
      importer.ReadFile(name, aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                  aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string why = importer.GetErrorString();
    for (char& c : why)
      if (c == '\n' || c == '\r') c = ' ';
    throw InputError(name + ": cannot read the mesh: " + (why.empty() ? "unknown error" : why));
  }
  TriangleMesh mesh;
  std::map<std::array<double, 3>, int> index;
  collect(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), scale, index, mesh);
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
