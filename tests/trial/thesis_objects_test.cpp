#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/trial/thesis_objects.hpp>
#include <string>

#include "support/test_data.hpp"

namespace primgrasp::trial {
namespace {

using Eigen::Vector3d;

const std::filesystem::path kTrialsDir = testing::source_dir() / "examples" / "trials";

std::map<std::string, TriangleMesh> generated_meshes() {
  std::map<std::string, TriangleMesh> meshes;
  for (const ThesisObject& t : thesis_objects())
    if (t.object.mesh) meshes[t.object.name] = t.object.mesh->mesh;
  return meshes;
}

TEST(ThesisObjects, NineObjectsInTheThesisOrder) {
  std::vector<std::string> names;
  for (const ThesisObject& t : thesis_objects()) names.push_back(t.object.name);
  EXPECT_EQ(names, (std::vector<std::string>{"soccer_ball", "bottle", "box", "cuddly_toy",
                                             "massage_ball", "wooden_pentagon", "spectacle_case",
                                             "sponge", "creme_tube"}));
}

TEST(ThesisObjects, EveryMeshIsClosedOutwardAndRestsOnTheTableCentred) {
  for (const auto& [name, mesh] : generated_meshes()) {
    EXPECT_TRUE(is_closed(mesh)) << name;
    EXPECT_GT(signed_volume(mesh), 0.0) << name << ": outward";
    const Eigen::AlignedBox3d box = bounds(mesh);
    EXPECT_NEAR(box.min().z(), 0.0, 1e-12) << name;
    EXPECT_NEAR(box.center().x(), 0.0, 1e-12) << name;
    EXPECT_NEAR(box.center().y(), 0.0, 1e-12) << name;
  }
}

TEST(ThesisObjects, SizesAndVolumesAreTheDocumentedOnes) {
  // examples/trials/README.md: bounding box (m) and enclosed volume (cm^3) of every mesh.
  struct Documented {
    Vector3d size;
    double volume_cm3;
  };
  const std::map<std::string, Documented> documented = {
      {"bottle", {{0.07, 0.07, 0.22}, 672.3}},
      {"cuddly_toy", {{0.1268, 0.1479, 0.2055}, 1255.0}},
      {"massage_ball", {{0.073, 0.073, 0.073}, 192.4}},
      {"wooden_pentagon", {{0.0761, 0.0724, 0.15}, 570.6}},
      {"spectacle_case", {{0.16, 0.06, 0.036}, 239.4}},
      {"sponge", {{0.09, 0.06, 0.04}, 202.3}},
      {"creme_tube", {{0.16, 0.056, 0.04}, 113.5}}};
  const auto meshes = generated_meshes();
  ASSERT_EQ(meshes.size(), documented.size());
  for (const auto& [name, doc] : documented) {
    const TriangleMesh& mesh = meshes.at(name);
    const Vector3d size = bounds(mesh).sizes();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(size[k], doc.size[k], 6e-5) << name << " axis " << k;
    EXPECT_NEAR(signed_volume(mesh) * 1e6, doc.volume_cm3, 0.06) << name;
  }
}

TEST(ThesisObjects, VolumesAgreeWithTheShapesClosedForms) {
  const auto meshes = generated_meshes();
  // A regular N-gon of circumradius r has area (N/2) r^2 sin(2 pi / N): the mesh's sections are
  // those, so its volume is the smooth shape's less about 2 pi^2 / (3 N^2) (1.1 % at N = 24).
  const double ngon = 24 / (2 * M_PI) * std::sin(2 * M_PI / 24);
  // Pentagonal prism, circumradius 0.04, height 0.15: exact.
  EXPECT_NEAR(signed_volume(meshes.at("wooden_pentagon")),
              2.5 * 0.04 * 0.04 * std::sin(2 * M_PI / 5) * 0.15, 1e-12);
  // Elliptic capsule: an elliptic cylinder 0.11 long (semi-axes 0.03, 0.018) and two
  // half-ellipsoids 0.025 long; the ends' 6 stations cut their volume by about 2 %, the whole by
  // 0.4 %.
  const double capsule = M_PI * 0.03 * 0.018 * (0.11 + 4.0 / 3.0 * 0.025);
  EXPECT_NEAR(signed_volume(meshes.at("spectacle_case")) / (ngon * capsule), 1.0, 1e-2);
  // Rounded box: core 0.074 x 0.044 x 0.024, radius 0.008 (Steiner's formula); inscribed, and
  // 8 deg between vertices cut the rounded edges by about 2 %.
  const double a = 0.074, b = 0.044, c = 0.024, r = 0.008;
  const double rounded = a * b * c + 2 * r * (a * b + b * c + c * a) + M_PI * r * r * (a + b + c) +
                         4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_LT(signed_volume(meshes.at("sponge")), rounded);
  EXPECT_GT(signed_volume(meshes.at("sponge")), 0.97 * rounded);
  // Massage ball: between the base sphere (r 0.035) and the sphere through the bump tops.
  const double ball = signed_volume(meshes.at("massage_ball"));
  EXPECT_GT(ball, 4.0 / 3.0 * M_PI * std::pow(0.035, 3) * 0.995);
  EXPECT_LT(ball, 4.0 / 3.0 * M_PI * std::pow(0.038, 3));
  // Bottle: body 0.035 x 0.14 and cap at least; below the cylinder around it all.
  const double bottle = signed_volume(meshes.at("bottle"));
  EXPECT_GT(bottle, ngon * M_PI * 0.035 * 0.035 * 0.137);
  EXPECT_LT(bottle, M_PI * 0.035 * 0.035 * 0.22);
}

TEST(ThesisObjects, TheSpectacleCasesTopIsFlatterThanItsHeight) {
  // Why the thesis's cylinder came out too deep: the top's radius of curvature is a^2 / b =
  // 0.05 m, so a circle fitted to the visible top has its centre below the table. Check the
  // mesh's top section: the points within 10 mm of the top ridge fit that curvature.
  const TriangleMesh mesh = generated_meshes().at("spectacle_case");
  int checked = 0;
  for (const Vector3d& p : mesh.vertices) {
    // the upper half of the middle part, near the ridge
    if (std::abs(p.x()) > 0.056 || std::abs(p.y()) > 0.01 || p.z() < 0.018) continue;
    const double sagitta = 0.036 - p.z();  // ellipse near its vertex: y^2 / (2 * 0.05)
    EXPECT_NEAR(sagitta, p.y() * p.y() / (2 * 0.05), 1.2e-4) << p.transpose();
    ++checked;
  }
  EXPECT_GE(checked, 6) << "three points of each of the middle part's two rings";
}

TEST(ThesisObjects, CommittedFilesAreWhatTheGeneratorWrites) {
  const std::filesystem::path dir = testing::scratch_dir("thesis_objects");
  write_thesis_objects(dir);
  for (const auto& [name, mesh] : generated_meshes()) {
    const TriangleMesh committed = load_mesh(kTrialsDir / (name + ".ply"));
    const TriangleMesh regenerated = load_mesh(dir / (name + ".ply"));
    ASSERT_EQ(committed.vertices.size(), regenerated.vertices.size()) << name;
    ASSERT_EQ(committed.triangles.size(), regenerated.triangles.size()) << name;
    for (std::size_t i = 0; i < committed.vertices.size(); ++i)
      ASSERT_EQ(committed.vertices[i], regenerated.vertices[i]) << name << " vertex " << i;
    for (std::size_t i = 0; i < committed.triangles.size(); ++i)
      ASSERT_EQ(committed.triangles[i], regenerated.triangles[i]) << name << " triangle " << i;
    EXPECT_TRUE(is_closed(committed)) << name << ": closed as committed";
  }
  auto read_json = [](const std::filesystem::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  };
  EXPECT_EQ(read_json(kTrialsDir / "thesis_objects.json"), read_json(dir / "thesis_objects.json"));
}

TEST(ThesisObjects, TheSceneHoldsTheObjectsApartOnTheTable) {
  const Scene scene = load_scene(kTrialsDir / "thesis_objects.json");
  ASSERT_EQ(scene.objects.size(), 9u);
  ASSERT_TRUE(scene.table.has_value());
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const Object& o : scene.objects) {
    boxes.push_back(bounds(collision_mesh(o)));
    // A primitive's tessellation lies within its max chord error (2e-4) of the surface.
    EXPECT_NEAR(boxes.back().min().z(), 0.0, 2.5e-4) << o.name << " rests on z = 0";
    EXPECT_GT(o.mass, 0.0) << o.name;
  }
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j)
      EXPECT_FALSE(boxes[i].intersects(boxes[j]))
          << scene.objects[i].name << " and " << scene.objects[j].name << " overlap";
}

}  // namespace
}  // namespace primgrasp::trial
