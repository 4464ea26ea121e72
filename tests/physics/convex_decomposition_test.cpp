// The convex decomposition of mesh bodies (physics/src/convex_decomposition): Bullet's HACD.
#include "convex_decomposition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

TEST(ConvexDecomposition, MugSplitsIntoClosedHullsThatCoverItsVolume) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Scene mug = load_scene(data / "graspit_mug" / "mug_scene.json");
  const TriangleMesh& mesh = mug.objects.at(0).mesh->mesh;
  const auto hulls = physics_detail::convex_decomposition(mesh);
  double volume = 0.0;
  std::size_t vertices = 0;
  for (const TriangleMesh& hull : *hulls) {
    volume += std::abs(signed_volume(hull));
    vertices += hull.vertices.size();
  }
  std::cout << hulls->size() << " hulls, " << vertices << " vertices, volume " << volume * 1e6
            << " cm3 (mesh " << signed_volume(mesh) * 1e6 << " cm3)\n";
  // A mug is not convex: its handle and its cup need several pieces.
  EXPECT_GE(hulls->size(), 3u);
  // The pieces cover the solid (their union is at least its volume) without filling the cup
  // (its convex hull is about 3 times the solid's volume).
  EXPECT_GT(volume, 0.9 * signed_volume(mesh));
  EXPECT_LT(volume, 2.0 * signed_volume(mesh));
}

TEST(ConvexDecomposition, SameMeshSharesOneCachedDecomposition) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Scene mug = load_scene(data / "graspit_mug" / "mug_scene.json");
  const TriangleMesh& mesh = mug.objects.at(0).mesh->mesh;
  EXPECT_EQ(physics_detail::convex_decomposition(mesh).get(),
            physics_detail::convex_decomposition(TriangleMesh(mesh)).get());
}

TEST(ConvexDecomposition, EmptyMeshIsAnInputError) {
  try {
    physics_detail::convex_decomposition(TriangleMesh{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "convex_decomposition: the mesh has no triangles");
  }
}

}  // namespace
}  // namespace primgrasp
