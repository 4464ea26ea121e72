// Scene files built to break the reader: deep nesting and random mutations of every example.
// Each loads or ends in one InputError naming the file, never another exception or a crash.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <sstream>
#include <string>

#include "support/input_error_message.hpp"
#include "support/mutations.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string load_message(const fs::path& file) {
  return testing::input_error_message([&] { load_scene(file); });
}

TEST(SceneInputBounds, AScene100000ArraysDeepIsRefusedInOneLine) {
  const fs::path file = testing::scratch_dir("scene_bounds") / "deep.json";
  std::ofstream(file) << "{\"objects\": " << std::string(100000, '[') << std::string(100000, ']')
                      << "}";
  const std::string message = load_message(file);
  EXPECT_THAT(message, AllOf(HasSubstr("deep.json"), HasSubstr("nested deeper than 64 levels")));
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(SceneInputBounds, NestingJustWithinTheLimitIsParsedAndJudgedByTheSchema) {
  const fs::path file = testing::scratch_dir("scene_bounds") / "nested.json";
  std::ofstream(file) << "{\"objects\": " << std::string(60, '[') << std::string(60, ']') << "}";
  EXPECT_THAT(load_message(file), AllOf(HasSubstr("nested.json: objects[0]"),
                                        ::testing::Not(HasSubstr("nested deeper"))));
}

TEST(SceneInputBounds, AnAxisOfHugeComponentsIsNormalisedNotZeroed) {
  const fs::path file = testing::scratch_dir("scene_bounds") / "huge_axis.json";
  std::ofstream(file) << R"({"objects": [{"name": "can", "primitives": [{"type": "cylinder",
      "center": [0, 0, 0.05], "axis": [1e200, 1e200, 0], "radius": 0.03, "height": 0.1}]}]})";
  const Scene scene = load_scene(file);
  const auto& cylinder = std::get<Cylinder>(scene.objects.at(0).primitives.at(0));
  EXPECT_NEAR(cylinder.axis.x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(cylinder.axis.y(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(cylinder.axis.z(), 0.0);
}

TEST(SceneInputBounds, EveryMutationOfEveryExampleLoadsOrFailsWithAnInputErrorNamingTheFile) {
  const fs::path dir = testing::scratch_dir("scene_mutations");
  int refused = 0, loaded = 0;
  for (const auto& entry : fs::directory_iterator(testing::source_dir() / "examples" / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    std::stringstream original;
    original << in.rdbuf();
    for (std::uint32_t seed = 0; seed < 300; ++seed) {
      const fs::path file = dir / ("m_" + entry.path().filename().string());
      std::ofstream(file, std::ios::binary) << testing::mutated(original.str(), seed);
      try {
        load_scene(file);
        ++loaded;
      } catch (const InputError& e) {
        ++refused;
        ASSERT_THAT(e.what(), HasSubstr(file.string())) << "seed " << seed;
        ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GE(refused + loaded, 300 * 11);
}

}  // namespace
}  // namespace primgrasp
