#include "gltf_export.hpp"

#include <assimp/scene.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <assimp/Exporter.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <vector>

namespace primgrasp::cli {

namespace {

struct Rgba {
  float r, g, b, a;
};

constexpr Rgba kTable{0.62f, 0.62f, 0.60f, 1.0f};
constexpr Rgba kBody{0.95f, 0.55f, 0.15f, 1.0f};  // the browser test looks for this orange
constexpr Rgba kPrimitive{0.20f, 0.50f, 1.00f, 0.35f};
constexpr Rgba kHand{0.40f, 0.45f, 0.55f, 1.0f};
constexpr Rgba kContact{0.90f, 0.10f, 0.10f, 1.0f};
constexpr Rgba kCone{1.00f, 0.85f, 0.10f, 0.45f};
constexpr Rgba kApproach{0.10f, 0.75f, 0.25f, 1.0f};
constexpr Rgba kCloud{1.0f, 1.0f, 1.0f, 1.0f};

constexpr double kApproachLength = 0.08;  // m: the candidates' standoff
constexpr double kContactRadius = 0.003;
constexpr double kConeHeight = 0.015;
constexpr double kDrawnMu = 0.4;  // the default friction: the result JSON does not carry mu

Eigen::Vector3d vector3(const nlohmann::json& json) {
  return {json.at(0).get<double>(), json.at(1).get<double>(), json.at(2).get<double>()};
}

Eigen::Isometry3d pose_of(const nlohmann::json& pose) {
  const auto& q = pose.at("orientation");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q.at(3).get<double>(), q.at(0).get<double>(),
                                  q.at(1).get<double>(), q.at(2).get<double>())
                   .normalized()
                   .toRotationMatrix();
  T.translation() = vector3(pose.at("position"));
  return T;
}

/// Builds the assimp scene: meshes, materials and nodes, owned by the aiScene (assimp's own
/// structures free their arrays with delete[], so they are allocated with new[]).
class GltfScene {
 public:
  GltfScene() : scene_(std::make_unique<aiScene>()) { scene_->mRootNode = new aiNode("scene"); }

  aiNode* root() { return scene_->mRootNode; }

  static aiNode* child(aiNode* parent, const std::string& name) {
    aiNode* node = new aiNode(name);
    parent->addChildren(1, &node);
    return node;
  }

  /// A node holding the triangles, vertices already in the parent's frame.
  void add_triangles(aiNode* parent, const std::string& name, const TriangleMesh& mesh,
                     const Rgba& colour) {
    if (mesh.empty()) return;
    aiMesh* out = new_mesh(name, colour);
    out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    out->mNumVertices = static_cast<unsigned>(mesh.vertices.size());
    out->mVertices = new aiVector3D[out->mNumVertices];
    for (unsigned i = 0; i < out->mNumVertices; ++i) out->mVertices[i] = to_ai(mesh.vertices[i]);
    out->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
    out->mFaces = new aiFace[out->mNumFaces];
    for (unsigned f = 0; f < out->mNumFaces; ++f) {
      out->mFaces[f].mNumIndices = 3;
      out->mFaces[f].mIndices = new unsigned[3];
      for (int k = 0; k < 3; ++k)
        out->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.triangles[f][k]);
    }
    attach_last_mesh(parent);
  }

  /// A node holding coloured points.
  void add_points(aiNode* parent, const std::string& name,
                  const std::vector<Eigen::Vector3d>& points,
                  const std::vector<Eigen::Vector3f>& colours) {
    aiMesh* out = new_mesh(name, kCloud);
    out->mPrimitiveTypes = aiPrimitiveType_POINT;
    out->mNumVertices = static_cast<unsigned>(points.size());
    out->mVertices = new aiVector3D[out->mNumVertices];
    out->mColors[0] = new aiColor4D[out->mNumVertices];
    out->mNumFaces = out->mNumVertices;
    out->mFaces = new aiFace[out->mNumFaces];
    for (unsigned i = 0; i < out->mNumVertices; ++i) {
      out->mVertices[i] = to_ai(points[i]);
      out->mColors[0][i] = aiColor4D(colours[i].x(), colours[i].y(), colours[i].z(), 1.0f);
      out->mFaces[i].mNumIndices = 1;
      out->mFaces[i].mIndices = new unsigned[1]{i};
    }
    attach_last_mesh(parent);
  }

  /// The GLB, with `extras` written into the asset object.
  std::string binary(const nlohmann::json& extras) {
    finish_materials_and_meshes();
    Assimp::Exporter exporter;
    const aiExportDataBlob* blob = exporter.ExportToBlob(scene_.get(), "glb2");
    if (blob == nullptr)
      throw std::runtime_error(std::string("assimp glTF2 export: ") + exporter.GetErrorString());
    return with_asset_extras(std::string(static_cast<const char*>(blob->data), blob->size), extras);
  }

 private:
  static aiVector3D to_ai(const Eigen::Vector3d& v) {
    return aiVector3D(static_cast<float>(v.x()), static_cast<float>(v.y()),
                      static_cast<float>(v.z()));
  }

  aiMesh* new_mesh(const std::string& name, const Rgba& colour) {
    aiMesh* mesh = new aiMesh;
    mesh->mName = name;
    mesh->mMaterialIndex = material(colour);
    meshes_.push_back(mesh);
    return mesh;
  }

  /// Gives `parent` the mesh made last.
  void attach_last_mesh(aiNode* parent) {
    const unsigned index = static_cast<unsigned>(meshes_.size() - 1);
    unsigned* old = parent->mMeshes;
    parent->mMeshes = new unsigned[parent->mNumMeshes + 1];
    for (unsigned i = 0; i < parent->mNumMeshes; ++i) parent->mMeshes[i] = old[i];
    parent->mMeshes[parent->mNumMeshes++] = index;
    delete[] old;
  }

  unsigned material(const Rgba& colour) {
    const std::array<float, 4> key{colour.r, colour.g, colour.b, colour.a};
    const auto found = material_index_.find(key);
    if (found != material_index_.end()) return found->second;
    aiMaterial* material = new aiMaterial;
    const aiColor4D diffuse(colour.r, colour.g, colour.b, 1.0f);
    material->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
    material->AddProperty(&diffuse, 1, AI_MATKEY_BASE_COLOR);
    const float opacity = colour.a;
    material->AddProperty(&opacity, 1, AI_MATKEY_OPACITY);
    const aiString name("material_" + std::to_string(materials_.size()));
    material->AddProperty(&name, AI_MATKEY_NAME);
    materials_.push_back(material);
    const unsigned index = static_cast<unsigned>(materials_.size() - 1);
    material_index_[key] = index;
    return index;
  }

  void finish_materials_and_meshes() {
    if (materials_.empty()) material(kTable);  // glTF needs one material at least
    scene_->mNumMaterials = static_cast<unsigned>(materials_.size());
    scene_->mMaterials = new aiMaterial*[materials_.size()];
    std::copy(materials_.begin(), materials_.end(), scene_->mMaterials);
    materials_.clear();
    scene_->mNumMeshes = static_cast<unsigned>(meshes_.size());
    scene_->mMeshes = new aiMesh*[meshes_.size()];
    std::copy(meshes_.begin(), meshes_.end(), scene_->mMeshes);
    meshes_.clear();
  }

  /// assimp writes no asset extras: the GLB's JSON chunk is rewritten with them (the
  /// container: a 12-byte header, then chunks of length, type and data padded to 4 bytes).
  static std::string with_asset_extras(const std::string& glb, const nlohmann::json& extras) {
    auto u32 = [&](std::size_t at) {
      std::uint32_t value;
      std::memcpy(&value, glb.data() + at, 4);
      return value;
    };
    const std::uint32_t json_length = u32(12);
    nlohmann::json document = nlohmann::json::parse(glb.substr(20, json_length));
    document["asset"]["extras"] = extras;
    std::string json = document.dump();
    json.append((4 - json.size() % 4) % 4, ' ');
    const std::string rest = glb.substr(20 + json_length);
    std::string out(20, '\0');
    out += json;
    out += rest;
    const std::uint32_t header[3] = {0x46546C67u, 2u, static_cast<std::uint32_t>(out.size())};
    std::memcpy(out.data(), header, 12);
    const std::uint32_t chunk[2] = {static_cast<std::uint32_t>(json.size()), 0x4E4F534Au};
    std::memcpy(out.data() + 12, chunk, 8);
    return out;
  }

  std::unique_ptr<aiScene> scene_;
  std::vector<aiMesh*> meshes_;
  std::vector<aiMaterial*> materials_;
  std::map<std::array<float, 4>, unsigned> material_index_;
};

/// Rotation taking the input frame to glTF's (+y up): the table normal up; a camera frame
/// without a table: its -y (the optical frame's up) up.
Eigen::Matrix3d R_gltf_input(const Scene& scene) {
  if (scene.table)
    return Eigen::Quaterniond::FromTwoVectors(scene.table->normal, Eigen::Vector3d::UnitY())
        .toRotationMatrix();
  if (scene.frame == "camera") return Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).matrix();
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY())
      .toRotationMatrix();
}

/// A square of the table plane under the objects' bodies, 0.2 m beyond their extent each side.
TriangleMesh table_patch(const Table& table, const std::vector<TriangleMesh>& bodies) {
  const Eigen::Vector3d n = table.normal.normalized();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> vertices;
  for (const TriangleMesh& body : bodies)
    vertices.insert(vertices.end(), body.vertices.begin(), body.vertices.end());
  for (const auto& v : vertices) centre += v;
  if (!vertices.empty()) centre /= static_cast<double>(vertices.size());
  centre -= (n.dot(centre) + table.offset) * n;
  const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
  double half = 0.3;
  for (const auto& v : vertices)
    half =
        std::max({half, std::abs((v - centre).dot(u)) + 0.2, std::abs((v - centre).dot(w)) + 0.2});
  TriangleMesh patch;
  patch.vertices = {centre + half * (-u - w), centre + half * (u - w), centre + half * (u + w),
                    centre + half * (-u + w)};
  patch.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};  // both sides
  return patch;
}

/// The cloud's finite points with their colours (grey without an rgb field).
void cloud_points(const std::filesystem::path& file, std::vector<Eigen::Vector3d>& points,
                  std::vector<Eigen::Vector3f>& colours) {
  pcl::PCLPointCloud2 blob;
  const std::string ext = file.extension().string();
  const int status = ext == ".ply" || ext == ".PLY" ? pcl::io::loadPLYFile(file.string(), blob)
                                                    : pcl::io::loadPCDFile(file.string(), blob);
  if (status < 0) throw InputError(file.string() + ": cannot read the cloud");
  bool has_rgb = false;
  for (const auto& field : blob.fields)
    has_rgb = has_rgb || field.name == "rgb" || field.name == "rgba";
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  if (has_rgb) {
    pcl::fromPCLPointCloud2(blob, cloud);
  } else {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    for (const auto& p : xyz.points) {
      pcl::PointXYZRGB q;
      q.x = p.x, q.y = p.y, q.z = p.z;
      q.r = q.g = q.b = 180;
      cloud.push_back(q);
    }
  }
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    points.emplace_back(p.x, p.y, p.z);
    colours.emplace_back(p.r / 255.0f, p.g / 255.0f, p.b / 255.0f);
  }
}

Eigen::VectorXd joint_values_of(const nlohmann::json& grasp, const HandModel& hand) {
  Eigen::VectorXd q = hand.joint_values(Eigen::VectorXd::Zero(hand.dofs().size()));
  for (const auto& [name, value] : grasp.at("joints").items()) {
    const std::optional<int> joint = hand.joint_index(name);
    if (!joint)
      throw InputError("grasp joints: the hand " + hand.name() + " has no joint '" + name + "'");
    q[*joint] = value.get<double>();
  }
  return q;
}

void add_grasp(GltfScene& gltf, aiNode* parent, const std::string& node_name,
               const nlohmann::json& grasp, const HandModel& hand) {
  aiNode* node = GltfScene::child(parent, node_name);
  const Eigen::Isometry3d T_input_palm = pose_of(grasp.at("pose"));
  const std::vector<Eigen::Isometry3d> T_palm_links = hand.link_poses(joint_values_of(grasp, hand));
  for (std::size_t k = 0; k < hand.links().size(); ++k) {
    const HandLink& link = hand.links()[k];
    gltf.add_triangles(GltfScene::child(node, node_name + "/" + link.name),
                       node_name + "/" + link.name,
                       transformed(link.mesh, T_input_palm * T_palm_links[k]), kHand);
  }
  TriangleMesh contacts, cones;
  for (const auto& contact : grasp.at("contacts")) {
    const Eigen::Vector3d p = vector3(contact.at("position"));
    const Eigen::Vector3d n = vector3(contact.at("normal")).normalized();
    append(contacts, tessellate(Sphere{p, kContactRadius}));
    Cone cone;
    cone.apex = p;
    cone.axis = n;
    cone.half_angle = std::atan(kDrawnMu);
    cone.offset = 1e-4;
    cone.height = kConeHeight;
    append(cones, tessellate(cone));
  }
  gltf.add_triangles(GltfScene::child(node, node_name + "/contacts"), node_name + "/contacts",
                     contacts, kContact);
  gltf.add_triangles(GltfScene::child(node, node_name + "/cones"), node_name + "/cones", cones,
                     kCone);
  const Eigen::Vector3d approach = vector3(grasp.at("approach")).normalized();
  Cylinder shaft;
  shaft.center = T_input_palm.translation() - 0.5 * kApproachLength * approach;
  shaft.axis = approach;
  shaft.radius = 0.0015;
  shaft.height = kApproachLength;
  gltf.add_triangles(GltfScene::child(node, node_name + "/approach"), node_name + "/approach",
                     tessellate(shaft), kApproach);
}

/// (node name, grasp JSON) of every grasp of a plan, compare or extract result.
std::vector<std::pair<std::string, nlohmann::json>> drawn_grasps(const nlohmann::json& result) {
  std::vector<std::pair<std::string, nlohmann::json>> out;
  if (!result.contains("objects")) return out;
  for (const auto& object : result.at("objects")) {
    const std::string name = object.at("name").get<std::string>();
    if (object.contains("grasps")) {
      for (const auto& grasp : object.at("grasps"))
        out.emplace_back(name + "/grasp_" + std::to_string(grasp.at("rank").get<int>()), grasp);
    }
    for (const char* key : {"heuristic", "planner_best"})  // a compare result
      if (object.contains(key) && !object.at(key).is_null())
        out.emplace_back(name + "/" + key, object.at(key));
  }
  return out;
}

}  // namespace

nlohmann::json grasp_list(const nlohmann::json& result) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [node, grasp] : drawn_grasps(result)) {
    nlohmann::json entry;
    entry["node"] = node;
    entry["object"] = node.substr(0, node.rfind('/'));
    entry["rank"] = grasp.at("rank");
    entry["method"] = grasp.at("method");
    entry["pregrasp"] = grasp.at("pregrasp");
    entry["epsilon"] = grasp.at("quality").at("epsilon");
    entry["volume"] = grasp.at("quality").at("volume");
    entry["force_closure"] = grasp.at("quality").at("force_closure");
    for (const char* key : {"lift", "p_force_closure", "epsilon_q25"})
      if (grasp.contains(key)) entry[key] = grasp.at(key);
    list.push_back(entry);
  }
  return list;
}

std::string gltf_binary(const ViewContent& content, const HandModel& hand) {
  const Scene& scene = content.scene;
  GltfScene gltf;
  aiNode* input_frame = GltfScene::child(gltf.root(), "input_frame");
  const Eigen::Matrix3d R = R_gltf_input(scene);
  aiMatrix4x4 transform;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) transform[r][c] = static_cast<float>(R(r, c));
  input_frame->mTransformation = transform;
  std::vector<TriangleMesh> bodies;
  for (const Object& object : scene.objects) bodies.push_back(collision_mesh(object));
  if (scene.table)
    gltf.add_triangles(GltfScene::child(input_frame, "table"), "table",
                       table_patch(*scene.table, bodies), kTable);
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& object = scene.objects[o];
    gltf.add_triangles(GltfScene::child(input_frame, object.name + "/body"), object.name + "/body",
                       bodies[o], kBody);
    TriangleMesh primitives;
    for (const Primitive& primitive : object.primitives) append(primitives, tessellate(primitive));
    gltf.add_triangles(GltfScene::child(input_frame, object.name + "/primitives"),
                       object.name + "/primitives", primitives, kPrimitive);
  }
  if (content.cloud_file) {
    std::vector<Eigen::Vector3d> points;
    std::vector<Eigen::Vector3f> colours;
    cloud_points(*content.cloud_file, points, colours);
    gltf.add_points(GltfScene::child(input_frame, "cloud"), "cloud", points, colours);
  }
  for (const auto& [node, grasp] : drawn_grasps(content.result))
    add_grasp(gltf, input_frame, node, grasp, hand);
  nlohmann::json extras;
  extras["generator"] = "primgrasp";
  extras["frame"] = scene.frame;
  extras["units"] = "m";
  extras["frame_note"] =
      "every node is in the input's frame below the node input_frame, whose rotation "
      "T_gltf_input maps that frame onto glTF's +y up (the table normal up)";
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({R(r, 0), R(r, 1), R(r, 2)});
  extras["T_gltf_input"] = rows;
  return gltf.binary(extras);
}

}  // namespace primgrasp::cli
