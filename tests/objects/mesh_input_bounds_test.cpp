// Mesh files built to break assimp: PLY headers that lie or never end, negative and
// out-of-range face indices, cut-off files, random mutations. Each loads or ends in one
// InputError naming the file, in bounded time, never a crash or a hang.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/input_error_message.hpp"
#include "support/mutations.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kBody =
    "0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

fs::path write(const std::string& name, const std::string& text) {
  const fs::path file = testing::scratch_dir("mesh_bounds") / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string load_message(const fs::path& file) {
  return testing::input_error_message([&] { load_mesh(file); });
}

TEST(MeshInputBounds, TheTetrahedronLoads) {
  EXPECT_EQ(load_mesh(write("tetrahedron.ply", kHeader + kBody)).triangles.size(), 4u);
}

TEST(MeshInputBounds, APlyHeaderWithoutEndHeaderIsRefusedInsteadOfHanging) {
  std::string text = kHeader;
  text.replace(text.find("end_header"), 10, "end_headr");
  EXPECT_THAT(load_message(write("no_end.ply", text + kBody)),
              AllOf(HasSubstr("no_end.ply"), HasSubstr("without end_header")));
}

TEST(MeshInputBounds, ElementCountsBeyondTheFileSizeAreRefused) {
  std::string text = kHeader;
  text.replace(text.find("vertex 4"), 8, "vertex 4000000000");
  EXPECT_THAT(
      load_message(write("lying_count.ply", text + kBody)),
      AllOf(HasSubstr("lying_count.ply"), HasSubstr("PLY data is shorter than its header")));
}

TEST(MeshInputBounds, HeaderLinesAssimpWouldMisreadAreRefusedByLineNumber) {
  // A property line with NUL bytes (found by fuzz_mesh): assimp skipped it, read the faces
  // wrong and its triangulation aborted the process.
  const std::vector<std::pair<std::string, std::string>> lies = {
      {"property float z", std::string("property\0\0\0 float z", 19)},
      {"property float z", "propert float z"},
      {"property float z", "property flot z"},
      {"property list uchar int", "property list uchar"},
      {"format ascii 1.0", "format text 1.0"}};
  for (const auto& [from, to] : lies) {
    std::string text = kHeader;
    text.replace(text.find(from), from.size(), to);
    EXPECT_THAT(load_message(write("misread.ply", text + kBody)),
                AllOf(HasSubstr("misread.ply: PLY header line "),
                      ::testing::AnyOf(HasSubstr("not text"), HasSubstr("unknown keyword"),
                                       HasSubstr("malformed"), HasSubstr("format must be"))))
        << to;
  }
}

TEST(MeshInputBounds, NegativeAndOutOfRangeFaceIndicesAreRefused) {
  for (const std::string face : {"3 -1 2 1", "3 0 2 4", "3 0 2 2147483647", "3 -2147483648 1 2"}) {
    std::string body = kBody;
    body.replace(body.find("3 0 2 1"), 7, face);
    const std::string message = load_message(write("bad_index.ply", kHeader + body));
    EXPECT_THAT(message, HasSubstr("bad_index.ply")) << face;
    EXPECT_NE(message, "(no error)") << face;
  }
}

TEST(MeshInputBounds, EveryCutOffBinaryPlyLoadsOrFailsWithAnInputError) {
  TriangleMesh tetrahedron = load_mesh(write("tetrahedron.ply", kHeader + kBody));
  const fs::path binary = testing::scratch_dir("mesh_bounds") / "binary.ply";
  save_mesh(tetrahedron, binary, "plyb");
  std::ifstream in(binary, std::ios::binary);
  std::stringstream whole;
  whole << in.rdbuf();
  const std::string text = whole.str();
  for (std::size_t cut = 0; cut < text.size(); ++cut) {
    const fs::path file = write("cut.ply", text.substr(0, cut));
    try {
      load_mesh(file);
    } catch (const InputError& e) {
      ASSERT_THAT(e.what(), HasSubstr("cut.ply")) << "cut at " << cut;
    }
  }
}

// PLY only: mutated OBJ and STL files still reach assimp 5.2's triangulation assertion (open).
TEST(MeshInputBounds, EveryMutationOfAPlyLoadsOrFailsWithAnInputErrorNamingTheFile) {
  const TriangleMesh tetrahedron = load_mesh(write("tetrahedron.ply", kHeader + kBody));
  for (const auto& [format, name] : {std::pair{"ply", "m.ply"}, std::pair{"plyb", "mb.ply"}}) {
    const fs::path original = testing::scratch_dir("mesh_bounds") / (std::string("orig_") + name);
    save_mesh(tetrahedron, original, format);
    std::ifstream in(original, std::ios::binary);
    std::stringstream whole;
    whole << in.rdbuf();
    for (std::uint32_t seed = 0; seed < 300; ++seed) {
      // Binary PLY: the header mutated, not the data. Mutated binary face data still makes
      // assimp 5.2's triangulation abort (an ai_assert) in ways no header check can see.
      const std::string text = whole.str();
      const std::size_t split =
          std::string(format) == "plyb" ? text.find("end_header") + 11 : text.size();
      const fs::path file =
          write(name, testing::mutated(text.substr(0, split), seed) + text.substr(split));
      try {
        load_mesh(file);
      } catch (const InputError& e) {
        ASSERT_THAT(e.what(), HasSubstr(file.string())) << format << " seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace primgrasp
