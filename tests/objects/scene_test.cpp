#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/objects/tessellate.hpp>

#include "support/random_primitives.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

fs::path temp_dir() { return testing::scratch_dir("scene"); }

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path file = temp_dir() / name;
  std::ofstream(file) << text;
  return file;
}

const char* kBottle = R"({ "frame": "table",
  "table": { "normal": [0,0,1], "offset": 0.0 },
  "objects": [ { "name": "bottle", "mass": 0.4,
                 "primitives": [ { "type": "cylinder", "center": [0,0,0.075], "axis": [0,0,1],
                                   "radius": 0.035, "height": 0.15 },
                                 { "type": "sphere", "center": [0,0,0.17], "radius": 0.03 } ] } ] })";

// The message load_scene gives for the bottle scene with one edit made to its JSON.
std::string error_for(const std::function<void(json&)>& edit) {
  json j = json::parse(kBottle);
  edit(j);
  const fs::path file = write_file("edited.json", j.dump());
  try {
    load_scene(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Scene, ReadsTheDesignExample) {
  const Scene scene = load_scene(write_file("bottle.json", kBottle));
  EXPECT_EQ(scene.frame, "table");
  ASSERT_TRUE(scene.table.has_value());
  EXPECT_EQ(scene.table->normal, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(scene.objects.size(), 1u);
  const Object& o = scene.objects[0];
  EXPECT_EQ(o.name, "bottle");
  EXPECT_EQ(o.mass, 0.4);
  EXPECT_EQ(o.material, Material::Plastic);
  ASSERT_EQ(o.primitives.size(), 2u);
  EXPECT_EQ(std::get<Cylinder>(o.primitives[0]).radius, 0.035);
  EXPECT_EQ(std::get<Sphere>(o.primitives[1]).center.z(), 0.17);
}

bool same(const Primitive& a, const Primitive& b) {
  return primitive_to_json(a) == primitive_to_json(b) && a.index() == b.index();
}

TEST(Scene, JsonRoundTripsExactly) {
  std::mt19937_64 rng(31);
  Scene scene;
  scene.frame = "camera";
  scene.table = Table{testing::random_unit(rng), -0.731234567891234};
  for (int i = 0; i < 5; ++i) {
    Object o;
    o.name = "object " + std::to_string(i);
    o.mass = 0.1 + 0.0123456789 * i;
    o.material = static_cast<Material>(i % 6);
    if (i % 2) o.center_of_mass = Eigen::Vector3d(0.1 / 3, -0.2 / 7, 0.3 / 11);
    for (int kind = 0; kind < testing::kPrimitiveKinds; ++kind)
      o.primitives.push_back(testing::random_primitive(kind, rng));
    scene.objects.push_back(o);
  }
  const fs::path file = temp_dir() / "round_trip.json";
  save_scene(scene, file);
  const Scene back = load_scene(file);
  EXPECT_EQ(back.frame, scene.frame);
  EXPECT_EQ(back.table->normal, scene.table->normal);
  EXPECT_EQ(back.table->offset, scene.table->offset);
  ASSERT_EQ(back.objects.size(), scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object &a = scene.objects[i], &b = back.objects[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.mass, b.mass);
    EXPECT_EQ(a.material, b.material);
    EXPECT_EQ(a.center_of_mass, b.center_of_mass);
    ASSERT_EQ(a.primitives.size(), b.primitives.size());
    for (size_t k = 0; k < a.primitives.size(); ++k) {
      EXPECT_TRUE(same(a.primitives[k], b.primitives[k])) << primitive_to_json(a.primitives[k]);
      // Bit for bit, not only in the JSON text.
      EXPECT_EQ(signed_distance(a.primitives[k], Eigen::Vector3d(0.1, 0.2, 0.3)),
                signed_distance(b.primitives[k], Eigen::Vector3d(0.1, 0.2, 0.3)));
    }
  }
  EXPECT_EQ(scene_to_json(back), scene_to_json(scene));
}

TEST(Scene, MeshBodyIsLoadedRelativeToTheSceneScaledAndPosed) {
  const fs::path dir = temp_dir() / "with_mesh";
  fs::create_directories(dir);
  TessellationRequest coarse;
  coarse.max_chord_error = 1e-3;
  // A mesh in millimetres, centred on its own origin.
  save_mesh(tessellate(Sphere{{0, 0, 0}, 30.0}, TessellationRequest{1.0, 16}), dir / "ball.ply",
            "ply");
  std::ofstream(dir / "scene.json") << R"({ "objects": [ { "name": "ball", "mesh": "ball.ply",
      "scale": 0.001, "pose": { "position": [0, 0, 0.03], "orientation": [0, 0, 0, 1] } } ] })";
  const Scene scene = load_scene(dir / "scene.json");
  ASSERT_TRUE(scene.objects[0].mesh.has_value());
  const MeshBody& body = *scene.objects[0].mesh;
  EXPECT_EQ(body.file, fs::path("ball.ply"));
  const Eigen::AlignedBox3d box = bounds(body.mesh);
  // Chord error 1 mm before scaling: 1e-3 m after.
  EXPECT_NEAR(box.min().z(), 0.0, 1e-3);
  EXPECT_NEAR(box.max().z(), 0.06, 1e-3);
  EXPECT_NEAR(box.max().x(), 0.03, 1e-3);
  // Written back, it names the same file, pose and scale.
  const json j = scene_to_json(scene);
  EXPECT_EQ(j["objects"][0]["mesh"], "ball.ply");
  EXPECT_EQ(j["objects"][0]["scale"], 0.001);
  EXPECT_EQ(j["objects"][0]["pose"]["position"][2], 0.03);
}

TEST(Scene, MeshFileAsAScene) {
  const fs::path file = temp_dir() / "mug.stl";
  save_mesh(tessellate(Cylinder{{0, 0, 40}, {0, 0, 1}, 40, 80}, TessellationRequest{1.0, 16}), file,
            "stlb");
  const Scene scene = scene_from_mesh_file(file, 0.001);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].name, "mug");
  EXPECT_TRUE(scene.objects[0].primitives.empty());
  EXPECT_NEAR(mass_properties(scene.objects[0]).volume, M_PI * 0.04 * 0.04 * 0.08, 1e-8);
}

TEST(SceneErrors, MissingFile) {
  EXPECT_THAT([] { load_scene("/nonexistent/scene.json"); },
              ThrowsMessage<InputError>(HasSubstr("/nonexistent/scene.json: no such file")));
}

TEST(SceneErrors, MalformedJson) {
  const fs::path file = write_file("malformed.json", R"({ "objects": [ { "name": "x", } )");
  EXPECT_THAT([&] { load_scene(file); },
              ThrowsMessage<InputError>(HasSubstr(file.string() + ": malformed JSON: ")));
}

TEST(SceneErrors, MissingField) {
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["primitives"][1].erase("radius"); }),
              HasSubstr("edited.json: objects[0].primitives[1].radius: missing"));
  EXPECT_THAT(error_for([](json& j) { j.erase("objects"); }),
              HasSubstr("edited.json: objects: missing"));
  EXPECT_THAT(error_for([](json& j) { j["table"].erase("offset"); }),
              HasSubstr("edited.json: table.offset: missing"));
}

TEST(SceneErrors, MistypedField) {
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["primitives"][0]["radius"] = "big"; }),
              HasSubstr("objects[0].primitives[0].radius: must be a number, got string \"big\""));
  EXPECT_THAT(error_for([](json& j) {
                j["objects"][0]["primitives"][0]["center"] = {0, 0};
              }),
              HasSubstr("objects[0].primitives[0].center: must be an array of 3 numbers"));
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["mass"] = true; }),
              HasSubstr("objects[0].mass: must be a number, got boolean true"));
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["primitives"][0]["raduis"] = 1; }),
              HasSubstr("objects[0].primitives[0].raduis: unknown field"));
}

TEST(SceneErrors, NegativeOrZeroRadius) {
  EXPECT_THAT(
      error_for([](json& j) { j["objects"][0]["primitives"][1]["radius"] = -0.02; }),
      HasSubstr("edited.json: objects[0].primitives[1].radius: must be positive, got -0.02"));
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["primitives"][0]["radius"] = 0; }),
              HasSubstr("objects[0].primitives[0].radius: must be positive, got 0"));
}

TEST(SceneErrors, NanAndInfinity) {
  // nlohmann writes NaN as null.
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["primitives"][0]["height"] = std::nan(""); }),
              HasSubstr("objects[0].primitives[0].height: must be a finite number, got null"));
  const fs::path file = write_file(
      "inf.json",
      R"({"objects":[{"name":"b","primitives":[{"type":"sphere","center":[0,0,1e999],"radius":0.1}]}]})");
  EXPECT_THAT([&] { load_scene(file); },
              ThrowsMessage<InputError>(
                  HasSubstr("inf.json: malformed JSON: [json.exception.out_of_range.406] number "
                            "overflow parsing '1e999'")));
}

TEST(SceneErrors, ZeroAxis) {
  EXPECT_THAT(error_for([](json& j) {
                j["objects"][0]["primitives"][0]["axis"] = {0, 0, 0};
              }),
              HasSubstr("objects[0].primitives[0].axis: must be non-zero, got [0, 0, 0]"));
}

TEST(SceneErrors, UnknownPrimitiveType) {
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["primitives"][1]["type"] = "torus"; }),
              HasSubstr("objects[0].primitives[1].type: unknown primitive type \"torus\""));
}

TEST(SceneErrors, UnknownFrameNamesEveryFrameAScenePoseMayBeIn) {
  EXPECT_THAT(error_for([](json& j) { j["frame"] = "moon"; }),
              HasSubstr("frame: must be \"table\", \"camera\", \"object\" or \"world\", got "
                        "\"moon\""));
}

TEST(Scene, EverySceneFrameRoundTrips) {
  for (const std::string_view frame : kSceneFrames) {
    Scene scene = load_scene(write_file("frame.json", kBottle));
    scene.frame = std::string(frame);
    const fs::path file = temp_dir() / "frame_round_trip.json";
    save_scene(scene, file);
    EXPECT_EQ(load_scene(file).frame, frame);
  }
}

TEST(SceneErrors, SavingAnUnknownFrameWritesNothing) {
  Scene scene = load_scene(write_file("frame.json", kBottle));
  scene.frame = "lab";
  const fs::path file = temp_dir() / "unknown_frame.json";
  fs::remove(file);
  EXPECT_THAT([&] { save_scene(scene, file); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("unknown_frame.json: Scene.frame: must be \"table\", \"camera\", "
                            "\"object\" or \"world\", got \"lab\"")));
  EXPECT_FALSE(fs::exists(file));
}

TEST(SceneErrors, UnknownMaterial) {
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["material"] = "cheese"; }),
              HasSubstr("objects[0].material: unknown material \"cheese\""));
}

TEST(SceneErrors, UnreadableMesh) {
  write_file("broken.obj", "this is not a mesh at all\n");
  EXPECT_THAT(error_for([](json& j) { j["objects"][0]["mesh"] = "broken.obj"; }),
              HasSubstr("edited.json: objects[0].mesh: "));
  EXPECT_THAT(
      error_for([](json& j) { j["objects"][0]["mesh"] = "absent.ply"; }),
      HasSubstr("objects[0].mesh: " + (temp_dir() / "absent.ply").string() + ": no such file"));
}

TEST(SceneErrors, ObjectWithoutBody) {
  EXPECT_THAT(error_for([](json& j) { j["objects"][0].erase("primitives"); }),
              HasSubstr("edited.json: objects[0]: needs primitives or a mesh"));
}

TEST(SceneErrors, ConeAndPlaneRules) {
  const std::string base = R"({"objects":[{"name":"b","primitives":[)";
  auto message = [&](const std::string& primitive) {
    try {
      scene_from_json(json::parse(base + primitive + "]}]}"), "s.json", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(
      message(
          R"({"type":"cone","apex":[0,0,0],"axis":[0,0,1],"half_angle":1.6,"offset":0,"height":0.1})"),
      HasSubstr("s.json: objects[0].primitives[0].half_angle: must be in (0, pi/2) rad, got 1.6"));
  EXPECT_THAT(
      message(
          R"({"type":"cone","apex":[0,0,0],"axis":[0,0,1],"half_angle":0.3,"offset":-1,"height":0.1})"),
      HasSubstr("offset: must be non-negative, got -1"));
  EXPECT_THAT(
      message(
          R"({"type":"plane","center":[0,0,0],"normal":[0,0,1],"x_axis":[0,1,1],"width":0.1,"height":0.1})"),
      HasSubstr("x_axis: must be perpendicular to normal"));
  EXPECT_THAT(message(R"({"type":"box","center":[0,0,0],"size":[0.1,-0.1,0.1]})"),
              HasSubstr("objects[0].primitives[0].size[1]: must be positive, got -0.1"));
  EXPECT_THAT(
      message(R"({"type":"box","center":[0,0,0],"size":[0.1,0.1,0.1],"orientation":[0,0,0,0]})"),
      HasSubstr("orientation: must be a non-zero quaternion"));
}

TEST(Scene, NonUnitDirectionsAreNormalised) {
  const Primitive p = primitive_from_json(
      json::parse(
          R"({"type":"cylinder","center":[0,0,0],"axis":[0,0,2],"radius":0.1,"height":0.2})"),
      "x");
  EXPECT_EQ(std::get<Cylinder>(p).axis, Eigen::Vector3d::UnitZ());
}

}  // namespace
}  // namespace primgrasp

namespace primgrasp {
namespace {

TEST(Scene, ScaledMultipliesEveryLengthOnly) {
  const Scene mm = scene_from_json(nlohmann::json::parse(R"({"table":{"normal":[0,0,1],"offset":-5},
      "objects":[{"name":"toy","mass":0.2,"center_of_mass":[0,0,60],"primitives":[
        {"type":"cone","apex":[0,0,140],"axis":[0,0,-1],"half_angle":0.4,"offset":30,"height":110},
        {"type":"box","center":[0,0,50],"size":[60,80,100]}]}]})"),
                                   "mm.json", ".");
  const Scene m = scaled(mm, 1e-3);
  EXPECT_DOUBLE_EQ(m.table->offset, -0.005);
  EXPECT_EQ(m.objects[0].mass, 0.2);
  EXPECT_DOUBLE_EQ(m.objects[0].center_of_mass->z(), 0.06);
  const Cone& cone = std::get<Cone>(m.objects[0].primitives[0]);
  EXPECT_EQ(cone.half_angle, 0.4);
  EXPECT_DOUBLE_EQ(cone.offset, 0.03);
  EXPECT_DOUBLE_EQ(cone.apex.z(), 0.14);
  EXPECT_DOUBLE_EQ(std::get<Box>(m.objects[0].primitives[1]).size.y(), 0.08);
}

TEST(Scene, MeshPoseRoundTripsToRounding) {
  // The pose is held as a matrix: its quaternion comes back to rounding, position exactly.
  const fs::path dir = temp_dir() / "pose";
  fs::create_directories(dir);
  save_mesh(tessellate(Box{{0, 0, 0}, {0.1, 0.2, 0.3}, {1, 0, 0, 0}}), dir / "b.obj", "obj");
  std::ofstream(dir / "s.json") << R"({"objects":[{"name":"b","mesh":"b.obj","scale":2,
      "pose":{"position":[0.1,0.2,0.3],"orientation":[0.1,0.2,0.3,0.9]}}]})";
  const Scene scene = load_scene(dir / "s.json");
  save_scene(scene, dir / "t.json");
  const Scene back = load_scene(dir / "t.json");
  const MeshBody &a = *scene.objects[0].mesh, &b = *back.objects[0].mesh;
  EXPECT_EQ(a.pose.translation(), b.pose.translation());
  EXPECT_LT((a.pose.linear() - b.pose.linear()).norm(), 1e-15);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.file, b.file);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  EXPECT_LT((a.mesh.vertices[0] - b.mesh.vertices[0]).norm(), 1e-15);
  // The box, scaled by 2, then turned and moved (the OBJ holds single precision).
  EXPECT_NEAR(mass_properties(scene.objects[0]).volume, 8 * 0.006, 0.048 * 1e-6);
  EXPECT_LT(
      (mass_properties(scene.objects[0]).center_of_mass - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(),
      1e-7);
}

}  // namespace
}  // namespace primgrasp
