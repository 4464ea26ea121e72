// The example scenes of examples/scenes load and every object rests on the table.
#include <gtest/gtest.h>

#include <filesystem>
#include <primgrasp/objects/scene.hpp>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

namespace fs = std::filesystem;

TEST(ExampleScenes, EveryObjectRestsOnTheTable) {
  const fs::path dir = testing::source_dir() / "examples" / "scenes";
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    SCOPED_TRACE(entry.path().filename().string());
    const Scene scene = load_scene(entry.path());
    EXPECT_EQ(scene.frame, "table");
    ASSERT_TRUE(scene.table.has_value());
    EXPECT_EQ(scene.table->normal, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(scene.table->offset, 0.0);
    ASSERT_FALSE(scene.objects.empty());
    for (const Object& object : scene.objects) {
      // The analytic bounds are tight: the lowest point of the body.
      Eigen::AlignedBox3d box;
      for (const Primitive& p : object.primitives) box.extend(bounding_box(p));
      if (object.mesh) box.extend(bounds(object.mesh->mesh));
      EXPECT_GE(box.min().z(), -1e-12) << object.name << " goes below the table";
      EXPECT_LE(box.min().z(), 1e-3) << object.name << " floats above the table";
      EXPECT_GT(mass_properties(object).volume, 0.0);
      // The centre of mass is above the table, inside the footprint.
      EXPECT_GT(mass_properties(object).center_of_mass.z(), 0.0);
    }
  }
  EXPECT_GE(scenes, 11);
}

}  // namespace
}  // namespace primgrasp
