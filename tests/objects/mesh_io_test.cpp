#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/mass_properties.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/tessellate.hpp>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

fs::path temp_dir() { return testing::scratch_dir("mesh_io"); }

struct Format {
  const char* id;
  const char* extension;
};

class MeshRoundTrip : public ::testing::TestWithParam<Format> {};

TEST_P(MeshRoundTrip, WrittenMeshReadsBackWithTheSameVolume) {
  const Format format = GetParam();
  TessellationRequest request;
  request.max_chord_error = 1e-3;  // a small mesh keeps the test fast
  const Cylinder cylinder{{0.01, 0.02, 0.05}, {0, 0, 1}, 0.03, 0.1};
  const TriangleMesh original = tessellate(cylinder, request);
  const fs::path file = temp_dir() / (std::string("cylinder_") + format.id + format.extension);
  save_mesh(original, file, format.id);
  ASSERT_TRUE(fs::exists(file));
  const TriangleMesh read = load_mesh(file);
  EXPECT_TRUE(is_closed(read)) << format.id;
  EXPECT_EQ(read.triangles.size(), original.triangles.size());
  // Single-precision files: relative volume error ~1e-6.
  EXPECT_NEAR(signed_volume(read) / signed_volume(original), 1.0, 1e-5);
  const MassProperties mp = mass_properties(read);
  EXPECT_LT((mp.center_of_mass - cylinder.center).norm(), 1e-6);
  // Scale applies to every vertex.
  const TriangleMesh mm = load_mesh(file, 1000.0);
  EXPECT_NEAR(signed_volume(mm) / signed_volume(read), 1e9, 1e4);
  // No temporary file or folder is left beside the target.
  for (const auto& entry : fs::directory_iterator(file.parent_path()))
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".tmp")));
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshRoundTrip,
                         ::testing::Values(Format{"obj", ".obj"}, Format{"stl", ".stl"},
                                           Format{"stlb", ".stl"}, Format{"ply", ".ply"},
                                           Format{"plyb", ".ply"}, Format{"collada", ".dae"},
                                           Format{"gltf2", ".gltf"}, Format{"glb2", ".glb"}),
                         [](const auto& info) { return std::string(info.param.id); });

TEST(LoadMesh, MissingFileNamesIt) {
  EXPECT_THAT([] { load_mesh("/nonexistent/mug.ply"); },
              ThrowsMessage<InputError>(HasSubstr("/nonexistent/mug.ply: no such file")));
}

TEST(LoadMesh, UnreadableFileNamesIt) {
  const fs::path file = temp_dir() / "garbage.stl";
  std::ofstream(file) << "this is not a mesh\n";
  EXPECT_THAT([&] { load_mesh(file); },
              ThrowsMessage<InputError>(HasSubstr(file.string() + ": cannot read the mesh")));
  // A .ply is checked before assimp sees it.
  const fs::path ply = temp_dir() / "garbage.ply";
  std::ofstream(ply) << "this is not a mesh\n";
  EXPECT_THAT([&] { load_mesh(ply); },
              ThrowsMessage<InputError>(
                  HasSubstr(ply.string() + ": a PLY file must start with the line \"ply\"")));
}

TEST(LoadMesh, BadScaleIsRejected) {
  EXPECT_THAT(
      [] { load_mesh("x.obj", -1.0); },
      ThrowsMessage<InputError>(HasSubstr("x.obj: scale: must be finite and positive, got -1")));
}

TEST(LoadMesh, OpenMeshStillLoads) {
  // A scan is an open surface: it loads, it is just not closed.
  const fs::path file = temp_dir() / "open.obj";
  std::ofstream(file) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  const TriangleMesh mesh = load_mesh(file);
  EXPECT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_FALSE(is_closed(mesh));
}

TEST(SaveMesh, UnknownFormatIsRejected) {
  const TriangleMesh mesh = tessellate(Sphere{{0, 0, 0}, 0.05});
  EXPECT_THAT([&] { save_mesh(mesh, temp_dir() / "x.foo", "foo"); },
              ThrowsMessage<InputError>(HasSubstr("x.foo: unknown mesh format id \"foo\"")));
}

}  // namespace
}  // namespace primgrasp

namespace primgrasp {
namespace {

TEST(LoadMesh, BinaryPlyThatAssimpWouldMisreadIsRefusedNotACrash) {
  // A binary PLY whose first data byte is '\n' (the low byte of vertex 0's x).
  const fs::path file = temp_dir() / "whitespace_first.ply";
  {
    std::ofstream out(file, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
           "property float y\nproperty float z\nelement face 1\n"
           "property list uchar int vertex_index\nend_header\n";
    const float v[9] = {0.01f, 0, 0, 1, 0, 0, 0, 1, 0};
    out.write(reinterpret_cast<const char*>(v), sizeof v);
    const unsigned char n = 3;
    const int idx[3] = {0, 1, 2};
    out.write(reinterpret_cast<const char*>(&n), 1);
    out.write(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  EXPECT_THAT([&] { load_mesh(file); },
              ThrowsMessage<InputError>(
                  HasSubstr(": binary PLY whose data starts with a whitespace byte")));
}

}  // namespace
}  // namespace primgrasp
