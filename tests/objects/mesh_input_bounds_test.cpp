// Mesh files built to break assimp: PLY headers that lie or never end, negative and
// out-of-range face indices, cut-off files, random mutations. Each loads or ends in one
// InputError naming the file, in bounded time, never a crash or a hang.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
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

TEST(MeshInputBounds, AnElementNameStartingWithDigitsIsRefusedBeforeAssimpTakesThemForItsCount) {
  // fuzz_mesh: "element 7777...vertex 4" made assimp allocate 45 GB.
  std::string text = kHeader;
  text.replace(text.find("vertex 4"), 8, std::string(64, '7') + "vertex 4");
  EXPECT_THAT(load_message(write("digits.ply", text + kBody)),
              HasSubstr("digits.ply: PLY header line 3: element name '7777"));
  EXPECT_THAT(load_message(write("digits.ply", text + kBody)),
              HasSubstr("vertex' must start with a letter"));
}

TEST(MeshInputBounds, AsciiPlyDataWithACharacterOutsideANumberIsRefused) {
  // fuzz_mesh: a vertex line "0 0.05\"0" made assimp leak the mesh it was reading.
  for (const std::string bad : {"0 0.05\"0", "0 0.05 x", "0 0.05 nan"}) {
    std::string body = kBody;
    body.replace(body.find("0 0.05 0"), 8, bad);
    EXPECT_THAT(
        load_message(write("letters.ply", kHeader + body)),
        AllOf(HasSubstr("letters.ply: ASCII PLY line 12: value '"),
              HasSubstr("' is not a number of type float (ASCII PLY data holds numbers only)")))
        << bad;
  }
  std::string exponents = kBody;
  exponents.replace(exponents.find("0.05 0 0"), 8, "5e-2 -0 +0");
  EXPECT_EQ(load_mesh(write("exponents.ply", kHeader + exponents)).triangles.size(), 4u);
}

TEST(MeshInputBounds, EachAsciiPlyLineHoldsExactlyItsElementsValuesOrIsRefusedNamingTheLine) {
  // assimp 5.2 leaks the mesh it was building whenever its PLY reader throws (fuzz_mesh: a face
  // index of 60 digits, a lone "."), so each data line is read against the header first.
  const struct {
    std::string line, replacement, message;
  } cases[] = {
      {"0 0.05 0", "0 0.05", "line 12: element 'vertex' needs more than the 2 values"},
      {"0 0.05 0", "0 0.05 0 1", "line 12: element 'vertex' has 3 values here, the line holds 4"},
      {"0 0.05 0", ". 0.05 0", "line 12: value '.' of property 'x' is not a number of type float"},
      {"0 0.05 0", "0 1e999 0",
       "line 12: value '1e999' of property 'y' is not a number of type float"},
      {"3 0 2 1", "3 0 2", "line 14: element 'face' needs more than the 3 values"},
      {"3 0 2 1", "3 0 2 " + std::string(60, '1'),
       "of property 'vertex_indices' is not a number of type int"},
      {"3 0 2 1", "3 0 2 1.0",
       "value '1.0' of property 'vertex_indices' is not a number of type int"},
      {"3 0 2 1", "300 0 2 1",
       "value '300' of property 'vertex_indices''s count is not a number of type uchar"},
      {"3 0 2 1", "3 0 2 4", "line 14: vertex index 4 is outside the 4 vertices"},
  };
  for (const auto& c : cases) {
    std::string body = kBody;
    body.replace(body.find(c.line), c.line.size(), c.replacement);
    EXPECT_THAT(load_message(write("lines.ply", kHeader + body)),
                AllOf(HasSubstr("lines.ply: ASCII PLY "), HasSubstr(c.message)))
        << c.replacement;
  }
  // Blanks around values are not values; a blank line is an instance to assimp, so it is
  // refused.
  std::string spaced = kBody;
  spaced.replace(spaced.find("3 0 2 1\n"), 8, "  3\t0 2 1 \r\n");
  EXPECT_EQ(load_mesh(write("spaced.ply", kHeader + spaced)).triangles.size(), 4u);
  std::string blank = kBody;
  blank.replace(blank.find("3 0 2 1\n"), 8, "\n3 0 2 1\n");
  EXPECT_THAT(load_message(write("blank.ply", kHeader + blank)),
              HasSubstr("blank.ply: ASCII PLY line 14: a blank line where element 'face' is"));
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

TEST(MeshInputBounds, FacesWithoutVertexIndicesAreRefusedBeforeTriangulation) {
  // Found by fuzz_mesh: faces of no index pass assimp 5.2's validation, the mesh is marked as
  // holding polygons, and its triangulation then aborted the process (an ai_assert).
  std::string ascii_body = kBody;
  ascii_body.replace(ascii_body.find("3 0 2 1\n"), std::string::npos, "0\n0\n0\n0\n");
  EXPECT_THAT(load_message(write("empty_faces.ply", kHeader + ascii_body)),
              HasSubstr("empty_faces.ply: mesh 0, face 0: no vertex indices"));

  std::string header = kHeader;
  header.replace(header.find("ascii"), 5, "binary_little_endian");
  const float vertices[12] = {0, 0, 0, 0.05f, 0, 0, 0, 0.05f, 0, 0, 0, 0.05f};
  std::string binary_body(reinterpret_cast<const char*>(vertices), sizeof vertices);
  binary_body += std::string(4, '\0');  // four faces, each a count of 0
  binary_body[0] = '\x01';  // a first data byte that is not whitespace (check_ply_header)
  EXPECT_THAT(load_message(write("empty_faces_binary.ply", header + binary_body)),
              HasSubstr("empty_faces_binary.ply: mesh 0, face 0: no vertex indices"));
}

TEST(MeshInputBounds, AFileTakenForPlyMustStartWithThePlyLine) {
  // assimp takes "Ply" for PLY too, and read past the end of a header it could not parse.
  std::string text = kHeader + kBody;
  text[0] = 'P';
  EXPECT_THAT(load_message(write("capital.ply", text)),
              HasSubstr("capital.ply: a PLY file must start with the line \"ply\""));
  EXPECT_THAT(load_message(write("capital_magic.stl", text)),
              HasSubstr("capital_magic.stl: a PLY file must start with the line \"ply\""));
}

TEST(MeshInputBounds, EndHeaderCountsOnlyAsALineOfItsOwn) {
  // Found by fuzz_mesh: "vend_header" ended the header for the check, not for assimp.
  const std::string text =
      "ply\nformat binary_little_endian property list uchar int vend_header\n" +
      std::string(64, '\x01');
  EXPECT_THAT(load_message(write("vend.ply", text)),
              AllOf(HasSubstr("vend.ply"), HasSubstr("without end_header")));
  std::string extra_words = kHeader;
  extra_words.replace(extra_words.find("ascii 1.0"), 9, "ascii 1.0 property");
  EXPECT_THAT(load_message(write("format_words.ply", extra_words + kBody)),
              HasSubstr("format_words.ply: PLY header line 2: format must be"));
}

const std::string kOff =
    "OFF\n4 4 0\n0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

TEST(MeshInputBounds, TheOffTetrahedronLoadsWithAndWithoutComments) {
  EXPECT_EQ(load_mesh(write("tetrahedron.off", kOff)).triangles.size(), 4u);
  EXPECT_EQ(load_mesh(write("comments.off", "# made by hand\nOFF\n# counts\n" + kOff.substr(4)))
                .triangles.size(),
            4u);
}

// assimp allocates an OFF's vertex and face arrays from the header's counts (read modulo 2^32)
// before it reads a line: the fuzz find was a 23-digit face count, a 55 GB allocation.
TEST(MeshInputBounds, OffCountsBeyondTheFileSizeAreRefusedBeforeAssimpAllocates) {
  const std::vector<std::string> lies = {
      "OFF\n4 66666666666666666666664 0\n",  // wraps around 2^32 to 3.4e9 faces
      "OFF\n4000000000 4 0\n",               // 48 GB of vertices
      "OFF\n4 4294967300 0\n",               // wraps to 4 faces, as written 4.3e9
      "3000000 4 0\n",                       // no magic line
      "OFF 4 3000000 0\n",                   // counts on the magic line
      "COFF\n# a comment\n4 3000000 0\n",    // prefix letters and a comment
      "OFF\n4 62 0\n"};                      // 1 more line than the 65 bytes could hold
  for (const std::string& header : lies) {
    const std::string text = header + kOff.substr(kOff.find("0 0 0"));
    EXPECT_THAT(load_message(write("lying.off", text)),
                AllOf(HasSubstr("lying.off: OFF header counts "), HasSubstr("more lines than the")))
        << header;
  }
  // At the bound the counts pass to assimp, which reads the 4 faces there are and leaves the
  // others empty: refused after reading (faces without indices), not by the header check.
  const std::string at_bound =
      load_message(write("at_bound.off", "OFF\n4 61 0\n" + kOff.substr(kOff.find("0 0 0"))));
  EXPECT_THAT(at_bound, HasSubstr("at_bound.off: "));
  EXPECT_THAT(at_bound, ::testing::Not(HasSubstr("OFF header counts")));
}

TEST(MeshInputBounds, AFileStartingWithTheOffMagicIsCheckedWhateverItsExtension) {
  EXPECT_THAT(load_message(write("lying.mesh", "OFF\n4 66666666666666666666664 0\n")),
              HasSubstr("lying.mesh: OFF header counts 4 vertices"));
}

TEST(MeshInputBounds, EveryMutationOfAnOffLoadsOrFailsWithAnInputErrorNamingTheFile) {
  for (std::uint32_t seed = 0; seed < 300; ++seed) {
    const fs::path file = write("m.off", testing::mutated(kOff, seed));
    try {
      load_mesh(file);
    } catch (const InputError& e) {
      ASSERT_THAT(e.what(), HasSubstr(file.string())) << "seed " << seed;
    }
  }
}

// Every example format, mutated 300 times with seeds 0-299: each loads or fails with an
// InputError naming the file (an abort or a crash fails the whole test binary).
void expect_every_mutation_loads_or_names_the_file(const std::string& format,
                                                   const std::string& name) {
  const TriangleMesh tetrahedron = load_mesh(write("tetrahedron.ply", kHeader + kBody));
  const fs::path original = testing::scratch_dir("mesh_bounds") / ("orig_" + name);
  save_mesh(tetrahedron, original, format);
  std::ifstream in(original, std::ios::binary);
  std::stringstream whole;
  whole << in.rdbuf();
  for (std::uint32_t seed = 0; seed < 300; ++seed) {
    const fs::path file = write(name, testing::mutated(whole.str(), seed));
    try {
      load_mesh(file);
    } catch (const InputError& e) {
      ASSERT_THAT(e.what(), HasSubstr(file.string())) << format << " seed " << seed;
    }
  }
}

TEST(MeshInputBounds, EveryMutationOfAnAsciiPlyLoadsOrFailsWithAnInputErrorNamingTheFile) {
  expect_every_mutation_loads_or_names_the_file("ply", "m.ply");
}

TEST(MeshInputBounds, EveryMutationOfABinaryPlyLoadsOrFailsWithAnInputErrorNamingTheFile) {
  expect_every_mutation_loads_or_names_the_file("plyb", "mb.ply");
}

TEST(MeshInputBounds, EveryMutationOfAnObjLoadsOrFailsWithAnInputErrorNamingTheFile) {
  expect_every_mutation_loads_or_names_the_file("obj", "m.obj");
}

TEST(MeshInputBounds, EveryMutationOfAnAsciiStlLoadsOrFailsWithAnInputErrorNamingTheFile) {
  expect_every_mutation_loads_or_names_the_file("stl", "m.stl");
}

TEST(MeshInputBounds, EveryMutationOfABinaryStlLoadsOrFailsWithAnInputErrorNamingTheFile) {
  expect_every_mutation_loads_or_names_the_file("stlb", "mb.stl");
}

// A glTF whose nodes form a chain `depth` long (node i's child is node i + 1), each moved by
// 1 mm along x, the last holding one triangle; `cycle` makes the last node's child the first.
std::string gltf_chain(int depth, bool cycle = false) {
  std::string nodes;
  for (int i = 0; i < depth; ++i) {
    nodes += i == 0 ? "{" : ",{";
    nodes += "\"translation\":[0.001,0,0]";
    if (i + 1 < depth) nodes += ",\"children\":[" + std::to_string(i + 1) + "]";
    if (i + 1 == depth) nodes += cycle ? ",\"children\":[0]" : ",\"mesh\":0";
    nodes += "}";
  }
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[)" + nodes +
         R"(],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
         R"("buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,)"
         R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],)"
         R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},)"
         R"({"buffer":0,"byteOffset":36,"byteLength":6}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)"
         R"("min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":3,)"
         R"("type":"SCALAR"}]})";
}

// The same JSON as a binary glTF: a 12-byte header, then one JSON chunk padded to 4 bytes.
std::string glb(std::string json) {
  json.resize((json.size() + 3) / 4 * 4, ' ');
  const auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<char*>(&v), 4); };
  return "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + 8 + json.size())) +
         u32(static_cast<std::uint32_t>(json.size())) + "JSON" + json;
}

TEST(MeshInputBounds, ANodeChainAtTheDepthLimitLoadsWithEveryTransformApplied) {
  // The node walk keeps its own stack; every node's 1 mm adds up along the chain.
  const TriangleMesh mesh = load_mesh(write("deep.gltf", gltf_chain(1000)));
  ASSERT_EQ(mesh.vertices.size(), 3u);
  double min_x = mesh.vertices[0].x();
  for (const Eigen::Vector3d& v : mesh.vertices) min_x = std::min(min_x, v.x());
  EXPECT_NEAR(min_x, 1000 * 0.001, 1e-4);  // float translations: 1000 roundings of 1e-3
}

TEST(MeshInputBounds, ANodeTreeDeeperThanTheLimitIsRefusedBeforeAssimpOverflowsItsStack) {
  // assimp 5.2 itself overflows its stack at about 20,000 levels (a segfault).
  EXPECT_THAT(load_message(write("deeper.gltf", gltf_chain(1001))),
              HasSubstr("deeper.gltf: glTF node tree deeper than 1000 levels"));
  EXPECT_THAT(load_message(write("deepest.glb", glb(gltf_chain(50000)))),
              HasSubstr("deepest.glb: glTF node tree deeper than 1000 levels"));
  EXPECT_THAT(load_message(write("cycle.gltf", gltf_chain(3, true))),
              HasSubstr("cycle.gltf: glTF node 0 is its own ancestor"));
}

// A COLLADA file whose nodes nest `depth` deep, the innermost holding one triangle.
std::string collada_chain(int depth) {
  std::string nodes, ends;
  for (int i = 0; i < depth; ++i) nodes += "<node id=\"n" + std::to_string(i) + "\">";
  for (int i = 0; i < depth; ++i) ends += "</node>";
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<library_geometries><geometry id="g"><mesh>
<source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
<param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
</source><vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
</mesh></geometry></library_geometries><library_visual_scenes><visual_scene id="s">)" +
         nodes + R"(<instance_geometry url="#g"/>)" + ends +
         R"(</visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene></COLLADA>
)";
}

TEST(MeshInputBounds, ColladaNodesNestedBeyondTheLimitAreRefusedBeforeAssimpOverflowsItsStack) {
  // assimp 5.2 segfaults on 50,000 nested nodes; 900 load (the triangle, once).
  EXPECT_EQ(load_mesh(write("nested.dae", collada_chain(900))).triangles.size(), 1u);
  EXPECT_THAT(load_message(write("deeper.dae", collada_chain(50000))),
              HasSubstr("deeper.dae: COLLADA XML nested deeper than 1000 elements"));
}

}  // namespace
}  // namespace primgrasp
