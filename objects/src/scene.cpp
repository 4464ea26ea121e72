#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/json_input.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/object_json.hpp>
#include <primgrasp/objects/overloaded.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/objects/temporary_file.hpp>
#include <sstream>
#include <system_error>

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Every reader takes `path`: the input's name and the JSON path of the value, ready to prefix a
// message ("scene.json: objects[0].primitives[1].radius").
[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw InputError(path + ": " + problem);
}

std::string describe(const json& j) {
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + text;
}

std::string child(const std::string& path, const std::string& key) {
  // "<file>: objects[0]" + "radius" -> "<file>: objects[0].radius"; the root has no dot.
  return path.back() == ' ' ? path + key : path + "." + key;
}

std::string element(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

const json& require(const json& object, const char* key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) fail(child(path, key), "missing");
  return *it;
}

const json* optional_field(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

void require_object(const json& j, const std::string& path) {
  if (!j.is_object()) fail(path, "must be an object, got " + describe(j));
}

void reject_unknown(const json& object, std::initializer_list<const char*> known,
                    const std::string& path) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) fail(child(path, it.key()), "unknown field");
  }
}

double read_number(const json& j, const std::string& path) {
  // nlohmann writes NaN and infinity as null: say so, it is the likely cause.
  if (j.is_null())
    fail(path, "must be a finite number, got null (NaN or infinity written as JSON)");
  if (!j.is_number()) fail(path, "must be a number, got " + describe(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "must be finite, got " + format_number(v));
  return v;
}

double read_positive(const json& j, const std::string& path) {
  const double v = read_number(j, path);
  if (!(v > 0.0)) fail(path, "must be positive, got " + format_number(v));
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> read_array(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != N)
    fail(path, "must be an array of " + std::to_string(N) + " numbers, got " + describe(j));
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = read_number(j[i], element(path, i));
  return v;
}

// A direction: any non-zero vector, normalised unless already unit to 1e-12 (kept exact then).
Eigen::Vector3d read_direction(const json& j, const std::string& path) {
  Eigen::Vector3d v = read_array<3>(j, path);
  // norm() overflows for components near 1e200 ([1e200, 1e200, 0] would become [0, 0, 0]);
  // the scaled norm is used only then, so every other direction stays bit for bit as it was.
  double n = v.norm();
  if (!std::isfinite(n)) n = v.stableNorm();
  if (!(n > 1e-12)) fail(path, "must be non-zero, got " + format_vector(v));
  if (std::abs(n - 1.0) > 1e-12) v /= n;
  return v;
}

Eigen::Quaterniond read_quaternion(const json& j, const std::string& path) {
  const Eigen::Vector4d xyzw = read_array<4>(j, path);
  const bool overflows = !std::isfinite(xyzw.norm());  // as in read_direction()
  const double n = overflows ? xyzw.stableNorm() : xyzw.norm();
  if (!(n > 1e-12)) fail(path, "must be a non-zero quaternion [x, y, z, w], got all zeros");
  Eigen::Quaterniond q(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
  if (overflows)
    q.coeffs() /= n;
  else if (std::abs(n - 1.0) > 1e-12)
    q.normalize();
  return q;
}

std::string read_string(const json& j, const std::string& path) {
  if (!j.is_string()) fail(path, "must be a string, got " + describe(j));
  return j.get<std::string>();
}

json to_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json to_json(const Eigen::Quaterniond& q) { return json::array({q.x(), q.y(), q.z(), q.w()}); }

Table read_table(const json& j, const std::string& path) {
  require_object(j, path);
  reject_unknown(j, {"normal", "offset"}, path);
  Table table;
  table.normal = read_direction(require(j, "normal", path), child(path, "normal"));
  table.offset = read_number(require(j, "offset", path), child(path, "offset"));
  return table;
}

Eigen::Isometry3d read_pose(const json& j, const std::string& path) {
  require_object(j, path);
  reject_unknown(j, {"position", "orientation"}, path);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (const json* p = optional_field(j, "position"))
    pose.translation() = read_array<3>(*p, child(path, "position"));
  if (const json* q = optional_field(j, "orientation"))
    pose.linear() = read_quaternion(*q, child(path, "orientation")).toRotationMatrix();
  return pose;
}

/// The rule of Scene::frame, for messages: must be "table", "camera", "object" or "world".
std::string scene_frame_rule() {
  std::string rule = "must be ";
  for (std::size_t i = 0; i < kSceneFrames.size(); ++i) {
    if (i > 0) rule += i + 1 == kSceneFrames.size() ? " or " : ", ";
    rule += "\"" + std::string(kSceneFrames[i]) + "\"";
  }
  return rule;
}

}  // namespace

json primitive_to_json(const Primitive& primitive) {
  json j;
  j["type"] = type_name(primitive);
  std::visit(Overloaded{[&](const Sphere& s) {
                          j["center"] = to_json(s.center);
                          j["radius"] = s.radius;
                        },
                        [&](const Cylinder& c) {
                          j["center"] = to_json(c.center);
                          j["axis"] = to_json(c.axis);
                          j["radius"] = c.radius;
                          j["height"] = c.height;
                        },
                        [&](const Cone& c) {
                          j["apex"] = to_json(c.apex);
                          j["axis"] = to_json(c.axis);
                          j["half_angle"] = c.half_angle;
                          j["offset"] = c.offset;
                          j["height"] = c.height;
                        },
                        [&](const Box& b) {
                          j["center"] = to_json(b.center);
                          j["size"] = to_json(b.size);
                          if (b.orientation.coeffs() != Eigen::Vector4d(0, 0, 0, 1))
                            j["orientation"] = to_json(b.orientation);
                        },
                        [&](const PlanePatch& p) {
                          j["center"] = to_json(p.center);
                          j["normal"] = to_json(p.normal);
                          j["x_axis"] = to_json(p.x_axis);
                          j["width"] = p.width;
                          j["height"] = p.height;
                        }},
             primitive);
  return j;
}

Primitive primitive_from_json(const json& j, const std::string& where) {
  require_object(j, where);
  const std::string type = read_string(require(j, "type", where), child(where, "type"));
  auto at = [&](const char* key) { return child(where, key); };
  auto number = [&](const char* key) { return read_number(require(j, key, where), at(key)); };
  auto positive = [&](const char* key) { return read_positive(require(j, key, where), at(key)); };
  auto point = [&](const char* key) { return read_array<3>(require(j, key, where), at(key)); };
  auto direction = [&](const char* key) { return read_direction(require(j, key, where), at(key)); };
  Primitive result;
  if (type == "sphere") {
    reject_unknown(j, {"type", "center", "radius", "inliers"}, where);
    result = Sphere{point("center"), positive("radius")};
  } else if (type == "cylinder") {
    reject_unknown(j, {"type", "center", "axis", "radius", "height", "inliers"}, where);
    result = Cylinder{point("center"), direction("axis"), positive("radius"), positive("height")};
  } else if (type == "cone") {
    reject_unknown(j, {"type", "apex", "axis", "half_angle", "offset", "height", "inliers"}, where);
    Cone c{point("apex"), direction("axis"), number("half_angle"), number("offset"),
           positive("height")};
    if (!(c.half_angle > 0.0 && c.half_angle < M_PI / 2))
      fail(at("half_angle"), "must be in (0, pi/2) rad, got " + format_number(c.half_angle));
    if (c.offset < 0.0) fail(at("offset"), "must be non-negative, got " + format_number(c.offset));
    result = c;
  } else if (type == "box") {
    reject_unknown(j, {"type", "center", "size", "orientation", "inliers"}, where);
    Box b{point("center"), point("size"), Eigen::Quaterniond::Identity()};
    for (int i = 0; i < 3; ++i)
      if (!(b.size[i] > 0.0))
        fail(element(at("size"), i), "must be positive, got " + format_number(b.size[i]));
    if (const json* q = optional_field(j, "orientation"))
      b.orientation = read_quaternion(*q, at("orientation"));
    result = b;
  } else if (type == "plane") {
    reject_unknown(j, {"type", "center", "normal", "x_axis", "width", "height", "inliers"}, where);
    PlanePatch p{point("center"), direction("normal"), direction("x_axis"), positive("width"),
                 positive("height")};
    const double dot = p.normal.dot(p.x_axis);
    if (std::abs(dot) > 1e-6)
      fail(at("x_axis"), "must be perpendicular to normal, dot product " + format_number(dot));
    result = p;
  } else {
    fail(at("type"),
         "unknown primitive type \"" + type + "\" (sphere, cylinder, cone, box or plane)");
  }
  validate(result, where);  // every rule is checked above; this is the safety net
  return result;
}

Object object_from_json(const json& j, const std::string& path, const fs::path& base_dir) {
  require_object(j, path);
  reject_unknown(j,
                 {"name", "mass", "material", "center_of_mass", "primitives", "mesh", "pose",
                  "scale", "grasps"},
                 path);
  Object object;
  object.name = read_string(require(j, "name", path), child(path, "name"));
  if (object.name.empty()) fail(child(path, "name"), "must not be empty");
  if (const json* m = optional_field(j, "mass"))
    object.mass = read_positive(*m, child(path, "mass"));
  if (const json* m = optional_field(j, "material")) {
    const std::string name = read_string(*m, child(path, "material"));
    const auto material = parse_material(name);
    if (!material)
      fail(child(path, "material"),
           "unknown material \"" + name + "\" (glass, metal, plastic, wood, rubber or stone)");
    object.material = *material;
  }
  if (const json* c = optional_field(j, "center_of_mass"))
    object.center_of_mass = read_array<3>(*c, child(path, "center_of_mass"));
  if (const json* ps = optional_field(j, "primitives")) {
    const std::string at = child(path, "primitives");
    if (!ps->is_array()) fail(at, "must be an array, got " + describe(*ps));
    for (size_t i = 0; i < ps->size(); ++i)
      object.primitives.push_back(primitive_from_json((*ps)[i], element(at, i)));
  }
  const json* mesh = optional_field(j, "mesh");
  if (mesh != nullptr) {
    MeshBody body;
    body.file = read_string(*mesh, child(path, "mesh"));
    if (body.file.empty()) fail(child(path, "mesh"), "must name a file");
    if (const json* p = optional_field(j, "pose")) body.pose = read_pose(*p, child(path, "pose"));
    if (const json* s = optional_field(j, "scale"))
      body.scale = read_positive(*s, child(path, "scale"));
    const fs::path file = body.file.is_absolute() ? body.file : base_dir / body.file;
    try {
      body.mesh = transformed(load_mesh(file, body.scale), body.pose);
    } catch (const InputError& e) {
      fail(child(path, "mesh"), e.what());
    }
    object.mesh = std::move(body);
  } else {
    for (const char* key : {"pose", "scale"})
      if (optional_field(j, key) != nullptr) fail(child(path, key), "given without a mesh");
  }
  if (object.primitives.empty() && !object.mesh) fail(path, "needs primitives or a mesh");
  return object;
}

bool is_scene_frame(std::string_view frame) {
  return std::find(kSceneFrames.begin(), kSceneFrames.end(), frame) != kSceneFrames.end();
}

Scene scene_from_json(const json& j, const std::string& source, const fs::path& base_dir) {
  const std::string root = source + ": ";
  if (!j.is_object()) fail(source, "the scene must be a JSON object, got " + describe(j));
  Scene scene;
  if (const json* f = optional_field(j, "frame")) {
    scene.frame = read_string(*f, root + "frame");
    if (!is_scene_frame(scene.frame))
      fail(root + "frame", scene_frame_rule() + ", got \"" + scene.frame + "\"");
  }
  if (const json* t = optional_field(j, "table")) scene.table = read_table(*t, root + "table");
  const json& objects = require(j, "objects", root);
  if (!objects.is_array()) fail(root + "objects", "must be an array, got " + describe(objects));
  for (size_t i = 0; i < objects.size(); ++i)
    scene.objects.push_back(object_from_json(objects[i], element(root + "objects", i), base_dir));
  return scene;
}

Scene load_scene(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(name + ": no such file");
  if (fs::is_directory(file, ec)) throw InputError(name + ": is a directory, not a scene file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open for reading");
  return scene_from_json(parse_json_input(in, name), name, file.parent_path());
}

json scene_to_json(const Scene& scene) {
  json j;
  j["frame"] = scene.frame;
  if (scene.table)
    j["table"] = {{"normal", to_json(scene.table->normal)}, {"offset", scene.table->offset}};
  j["objects"] = json::array();
  for (const Object& o : scene.objects) {
    json jo;
    jo["name"] = o.name;
    jo["mass"] = o.mass;
    jo["material"] = material_name(o.material);
    if (o.center_of_mass) jo["center_of_mass"] = to_json(*o.center_of_mass);
    if (!o.primitives.empty()) {
      jo["primitives"] = json::array();
      for (const Primitive& p : o.primitives) jo["primitives"].push_back(primitive_to_json(p));
    }
    if (o.mesh) {
      jo["mesh"] = o.mesh->file.generic_string();
      jo["pose"] = {{"position", to_json(Eigen::Vector3d(o.mesh->pose.translation()))},
                    {"orientation", to_json(Eigen::Quaterniond(o.mesh->pose.linear()))}};
      jo["scale"] = o.mesh->scale;
    }
    j["objects"].push_back(jo);
  }
  return j;
}

void save_scene(const Scene& scene, const fs::path& file) {
  if (!is_scene_frame(scene.frame))
    throw InputError(file.string() + ": Scene.frame: " + scene_frame_rule() + ", got \"" +
                     scene.frame + "\"");
  const std::string text = scene_to_json(scene).dump(2) + "\n";
  const fs::path temp = temporary_beside(file);
  {
    std::ofstream out(temp, std::ios::binary);
    if (!out) throw InputError(file.string() + ": cannot open for writing");
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      throw InputError(file.string() + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(temp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw InputError(file.string() + ": cannot move the written file into place: " + ec.message());
  }
}

Scene scaled(const Scene& scene, double factor) {
  Scene out = scene;
  if (out.table) out.table->offset *= factor;
  for (Object& o : out.objects) {
    for (Primitive& p : o.primitives) p = scaled(p, factor);
    if (o.center_of_mass) *o.center_of_mass *= factor;
    if (o.mesh) {
      o.mesh->mesh = transformed(o.mesh->mesh, Eigen::Isometry3d::Identity(), factor);
      o.mesh->pose.translation() *= factor;
      o.mesh->scale *= factor;
    }
  }
  return out;
}

Scene scene_from_mesh_file(const fs::path& file, double scale) {
  Scene scene;
  scene.frame = "object";
  Object object;
  object.name = file.stem().string();
  MeshBody body;
  body.file = file;
  body.scale = scale;
  body.mesh = load_mesh(file, scale);
  object.mesh = std::move(body);
  scene.objects.push_back(std::move(object));
  return scene;
}

}  // namespace primgrasp
