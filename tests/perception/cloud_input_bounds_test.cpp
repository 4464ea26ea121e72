// Cloud files built to break PCL's reader: PCD headers that lie, float64 coordinates, absurd
// coordinates, deep view manifests, random mutations of the example clouds. Each loads (the
// same points as the float32 file, for float64) or ends in one InputError naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/view_manifest.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/input_error_message.hpp"
#include "support/mutations.hpp"
#include "support/test_data.hpp"

namespace primgrasp::perception {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

/// A PCD of the points given, every field of `size` bytes (4: float32, 8: float64).
std::string pcd(const std::vector<std::array<double, 3>>& points, int size,
                const std::string& data = "binary") {
  const std::string s = std::to_string(size);
  std::string text = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE " + s + " " + s + " " + s +
                     "\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(points.size()) +
                     "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
                     std::to_string(points.size()) + "\nDATA " + data + "\n";
  for (const auto& p : points)
    for (int axis = 0; axis < 3; ++axis) {
      const double v = p[axis];
      if (data == "ascii") {
        std::ostringstream word;
        word.precision(17);
        word << v << (axis == 2 ? "\n" : " ");
        text += word.str();
      } else if (size == 8) {
        text.append(reinterpret_cast<const char*>(&v), 8);
      } else {
        const float f = static_cast<float>(v);
        text.append(reinterpret_cast<const char*>(&f), 4);
      }
    }
  return text;
}

const std::vector<std::array<double, 3>> kPoints = {
    {0.1, 0.0, 0.5}, {0.0, 0.1, 0.5}, {0.1, 0.1, 0.6}, {-0.25, 0.125, 0.75}};

fs::path write(const std::string& name, const std::string& text) {
  const fs::path file = testing::scratch_dir("cloud_bounds") / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string load_message(const fs::path& file) {
  return testing::input_error_message([&] { load_cloud(file); });
}

void replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

TEST(CloudInputBounds, Float64CoordinatesReadAsTheSameFloat32Points) {
  const Cloud single = load_cloud(write("f32.pcd", pcd(kPoints, 4)));
  const Cloud wide = load_cloud(write("f64.pcd", pcd(kPoints, 8)));
  const Cloud ascii = load_cloud(write("f64_ascii.pcd", pcd(kPoints, 8, "ascii")));
  ASSERT_EQ(wide.size(), kPoints.size());
  ASSERT_EQ(ascii.size(), kPoints.size());
  for (std::size_t i = 0; i < kPoints.size(); ++i) {
    EXPECT_EQ(std::memcmp(&wide[i].x, &single[i].x, 3 * sizeof(float)), 0) << i;
    EXPECT_EQ(std::memcmp(&ascii[i].x, &single[i].x, 3 * sizeof(float)), 0) << i;
  }
}

TEST(CloudInputBounds, HeadersThatLieAreRefusedNamingTheFileAndTheLine) {
  const std::string good = pcd(kPoints, 4);
  const std::vector<std::tuple<std::string, std::string, std::string>> lies = {
      {"COUNT 1 1 1", "COUNT -1 1 1", "COUNT must be whole non-negative"},
      {"COUNT 1 1 1", "COUNT 0 1 1", "COUNT of field 'x'"},
      {"POINTS 4", "POINTS -5", "POINTS must be whole"},
      {"POINTS 4", "POINTS 5", "POINTS must be WIDTH * HEIGHT"},
      {"WIDTH 4\nHEIGHT 1", "WIDTH 400000000\nHEIGHT 1000", "POINTS must be WIDTH * HEIGHT"},
      {"DATA binary", "DATA", "DATA needs one of"},
      {"DATA binary", "DATA zip", "DATA must be ascii"},
      {"SIZE 4 4 4", "SIZE 4 4", "one entry per field"},
      {"SIZE 4 4 4", "SIZE 3 4 4", "SIZE of field 'x' must be 1, 2, 4 or 8"},
      {"TYPE F F F", "TYPE F F Q", "TYPE of field 'z'"},
      {"WIDTH 4", "WIDTH", "WIDTH needs one number"},
      {"FIELDS x y z\n", "", "no FIELDS line"},
      {"VERSION 0.7", "VERSIO\"N 0.7", "unknown keyword 'VERSIO\"N' on line 2"},
      {"VERSION 0.7", "VERSION 0.5", "VERSION must be 0.7"},
      {"SIZE 4 4 4", "SIZE 4 4 4\nFIELDS x y z", "FIELDS appears a second time on line"},
      {"TYPE F F F", "TYPE F F F\nTYPE F F F", "TYPE appears a second time on line"},
  };
  for (const auto& [from, to, problem] : lies) {
    std::string text = good;
    replace(text, from, to);
    EXPECT_THAT(load_message(write("lie.pcd", text)),
                AllOf(HasSubstr("lie.pcd: PCD header: "), HasSubstr(problem)))
        << to;
  }
}

TEST(CloudInputBounds, DataShorterThanTheHeaderSaysIsRefused) {
  const std::string binary = pcd(kPoints, 4);
  EXPECT_THAT(load_message(write("short.pcd", binary.substr(0, binary.size() - 1))),
              HasSubstr("DATA binary needs 48 bytes for 4 points, the file has 47"));
  const std::string ascii = pcd(kPoints, 4, "ascii");
  EXPECT_THAT(load_message(write("short_ascii.pcd", ascii.substr(0, ascii.rfind("-0.25")))),
              HasSubstr("DATA ascii has 3 lines for 4 points"));
  std::string few = ascii;
  replace(few, "0.10000000000000001 0.10000000000000001 0.59999999999999998",
          "0.10000000000000001 0.59999999999999998");
  EXPECT_THAT(load_message(write("few_values.pcd", few)),
              HasSubstr("few_values.pcd: PCD header: DATA ascii point 3 has 2 values, the fields "
                        "need 3"))
      << "PCL would skip the line with a warning and leave the point at (0, 0, 0)";
  std::string compressed = pcd({}, 4, "binary_compressed");
  replace(compressed, "WIDTH 0", "WIDTH 4");
  replace(compressed, "POINTS 0", "POINTS 4");
  compressed += std::string(8, '\0');  // block sizes 0 and 0
  EXPECT_THAT(load_message(write("zero_block.pcd", compressed)),
              HasSubstr("binary_compressed block sizes do not match"));
}

// PCL's header reader goes on past DATA while lines are empty, comments or start with one of
// its keywords: a binary cloud whose data started "COLUMNS" (a fuzz find) had its fields
// redefined from the data's bytes, and PCL then crashed building a 106 TB string.
TEST(CloudInputBounds, DataStartingWithAHeaderKeywordIsRefusedBeforePclReadsItAsHeader) {
  const std::string good = pcd(kPoints, 4);
  const std::size_t data = good.find("DATA binary\n") + 12;
  for (const std::string start :
       {"COLUMNS", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS",
        "DATA", "VERSION", "#", " \tCOLUMNS", "\n\nFIELDS", "COUNTS"}) {
    std::string text = good;
    text.replace(data, start.size(), start);
    const std::string message = load_message(write("keyword.pcd", text));
    EXPECT_THAT(message, AllOf(HasSubstr("keyword.pcd: PCD header: the data after DATA starts"),
                               HasSubstr("which PCL would read as one more header line")))
        << start;
  }
}

TEST(CloudInputBounds, AHeaderLineOfOnlyWhitespaceIsRefusedAndAnEmptyOneSkipped) {
  // A lone carriage return in the header made PCL's reader read address 0 (a fuzz find).
  const std::string good = pcd(kPoints, 4);
  for (const std::string blank : {"\r\n", " \n", "\t\r\n"}) {
    std::string text = good;
    text.insert(good.find("VERSION"), blank);
    EXPECT_THAT(load_message(write("blank.pcd", text)),
                HasSubstr("blank.pcd: PCD header: line 2 holds only whitespace, which PCL's "
                          "reader crashes on"))
        << blank.size();
  }
  std::string empty_line = good;
  empty_line.insert(good.find("VERSION"), "\n");
  EXPECT_EQ(load_cloud(write("empty_line.pcd", empty_line)).size(), kPoints.size());
}

TEST(CloudInputBounds, BinaryDataStartingWithALineEndStillLoads) {
  // x = 0.0999999 has 0x0a ('\n') as its first byte: PCL reads an empty line there and the
  // next one as a header line, which must not be a keyword for the cloud to load.
  std::vector<std::array<double, 3>> points = kPoints;
  const std::uint32_t bits = 0x3dcccc0au;
  float x;
  std::memcpy(&x, &bits, sizeof x);
  points[0][0] = x;
  const Cloud cloud = load_cloud(write("line_end.pcd", pcd(points, 4)));
  ASSERT_EQ(cloud.size(), points.size());
  EXPECT_EQ(cloud[0].x, x);
}

TEST(CloudInputBounds, CoordinatesBeyondTheLimitAreRefusedAndWithinItRead) {
  for (const double absurd : {1.5e5, -1e18, 2.5e38}) {
    std::vector<std::array<double, 3>> points = kPoints;
    points[2][1] = absurd;
    EXPECT_THAT(
        load_message(write("far.pcd", pcd(points, 8))),
        AllOf(HasSubstr("far.pcd: a point coordinate of"), HasSubstr("beyond the limit of 100000")))
        << absurd;
  }
  std::vector<std::array<double, 3>> points = kPoints;
  points[2][1] = 9.9e4;
  EXPECT_EQ(load_cloud(write("near.pcd", pcd(points, 4))).size(), kPoints.size());
}

TEST(CloudInputBounds, IntegerCoordinatesAreRefusedInOneLine) {
  std::string text = pcd(kPoints, 4);
  replace(text, "TYPE F F F", "TYPE F U F");
  EXPECT_THAT(load_message(write("int.pcd", text)),
              HasSubstr("int.pcd: field 'y' must be a float32 or float64 number"));
}

TEST(CloudInputBounds, AManifestNested100000DeepIsRefusedInOneLine) {
  const fs::path file = write("views.json", std::string(100000, '[') + std::string(100000, ']'));
  try {
    load_view_sequence(file);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("views.json"), HasSubstr("nested deeper than 64")));
  }
}

TEST(CloudInputBounds, EveryMutationOfTheExampleCloudsLoadsOrFailsWithAnInputError) {
  const std::vector<fs::path> originals = {
      testing::source_dir() / "examples" / "clouds" / "bottle.pcd",
      testing::scratch_dir("cloud_bounds") / "ascii.pcd",
      testing::scratch_dir("cloud_bounds") / "binary.pcd"};
  std::ofstream(originals[1]) << pcd(kPoints, 4, "ascii");
  std::ofstream(originals[2], std::ios::binary) << pcd(kPoints, 8);
  for (const fs::path& original : originals) {
    std::ifstream in(original, std::ios::binary);
    std::stringstream whole;
    whole << in.rdbuf();
    // Mutations of the header, where the lies are, not of the compressed data alone.
    const std::string text = whole.str();
    const std::size_t data = text.find("DATA");
    for (std::uint32_t seed = 0; seed < 300; ++seed) {
      const std::string header = testing::mutated(text.substr(0, data + 24), seed);
      const fs::path file = write("mutated.pcd", header + text.substr(data + 24));
      try {
        load_cloud(file);
      } catch (const InputError& e) {
        ASSERT_THAT(e.what(), HasSubstr("mutated.pcd")) << original << " seed " << seed;
      }
    }
  }
}

TEST(CloudInputBounds, EveryMutationOfTheExampleManifestLoadsOrFailsWithAnInputError) {
  // The example's manifest mutated 300 times with seeds 0-299, beside its three clouds.
  const fs::path source = testing::source_dir() / "examples" / "clouds" / "two_objects_views";
  const fs::path dir = testing::scratch_dir("manifest_bounds");
  for (const char* view : {"view_000.pcd", "view_001.pcd", "view_002.pcd"})
    fs::copy_file(source / view, dir / view, fs::copy_options::overwrite_existing);
  std::ifstream in(source / "views.json", std::ios::binary);
  std::stringstream whole;
  whole << in.rdbuf();
  for (std::uint32_t seed = 0; seed < 300; ++seed) {
    const fs::path file = dir / "views.json";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << testing::mutated(whole.str(), seed);
    try {
      load_view_sequence(file);
    } catch (const InputError& e) {
      ASSERT_THAT(e.what(), HasSubstr(dir.string())) << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace primgrasp::perception
