// The examples of docs/design.md (docs/examples/) parse as what they show, so they cannot rot:
// the scene loads, the hand description loads, the result has exactly the writer's fields.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <set>
#include <sstream>
#include <string>
#include <variant>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path docs_example(const std::string& name) {
  return testing::source_dir() / "docs" / "examples" / name;
}

TEST(DocsExamples, SceneExampleLoadsWithEveryPrimitiveType) {
  const Scene scene = load_scene(docs_example("scene.json"));
  EXPECT_EQ(scene.frame, "table");
  ASSERT_TRUE(scene.table.has_value());
  std::set<std::string> types;
  for (const Object& object : scene.objects)
    for (const Primitive& primitive : object.primitives) types.insert(type_name(primitive));
  EXPECT_EQ(types, (std::set<std::string>{"box", "cone", "cylinder", "plane", "sphere"}));
}

TEST(DocsExamples, HandDescriptionExampleLoads) {
  const HandModel hand = HandModel::load(docs_example("parallel_jaw.hand.json"));
  EXPECT_EQ(hand.name(), "parallel_jaw");
  ASSERT_EQ(hand.dofs().size(), 1u);
  EXPECT_EQ(hand.dofs()[0].name, "opening");
  EXPECT_EQ(hand.pregrasps().size(), 1u);
}

/// The shape of a JSON value: each object as its keys with their values' shapes; an array as
/// the union of its elements' shapes (so one example element of each kind is enough).
json shape_of(const json& value) {
  if (value.is_object()) {
    json shape = json::object();
    for (const auto& [key, child] : value.items()) shape[key] = shape_of(child);
    return shape;
  }
  if (value.is_array()) {
    json merged = json::object();
    bool objects = false;
    for (const json& element : value) {
      if (!element.is_object()) continue;
      objects = true;
      merged.merge_patch(shape_of(element));
    }
    return objects ? json::array({merged}) : json("array");
  }
  return json(value.type_name());
}

TEST(DocsExamples, ResultExampleHasExactlyTheFieldsTheWriterWrites) {
  std::ifstream in(docs_example("result.json"));
  const json example = json::parse(in);
  const auto run = testing::run_cli(
      "plan '" + (testing::source_dir() / "examples" / "scenes" / "bottle.json").string() +
      "' --json --top-k 1");
  ASSERT_EQ(run.status, 0) << run.err;
  const json written = json::parse(run.out);
  EXPECT_EQ(shape_of(example).dump(2), shape_of(written).dump(2));
}

TEST(DocsExamples, DesignLinksEveryExample) {
  std::ifstream in(testing::source_dir() / "docs" / "design.md");
  std::stringstream text;
  text << in.rdbuf();
  for (const auto& entry : fs::directory_iterator(testing::source_dir() / "docs" / "examples"))
    EXPECT_THAT(text.str(), ::testing::HasSubstr("examples/" + entry.path().filename().string()));
}

}  // namespace
}  // namespace primgrasp
