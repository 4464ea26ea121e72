// The convex decomposition of mesh bodies (physics/src/convex_decomposition): Bullet's HACD.
#include "convex_decomposition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <random>

#include "support/test_data.hpp"

namespace primgrasp {
namespace {

TEST(ConvexDecomposition, MugSplitsIntoClosedHullsThatCoverItsVolume) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Scene mug = load_scene(data / "graspit_mug" / "mug_scene.json");
  const TriangleMesh& mesh = mug.objects.at(0).mesh->mesh;
  // What the check uses: the body's mesh decomposed in its own frame, posed.
  const std::vector<TriangleMesh> hulls =
      physics_detail::body_decomposition(*mug.objects.at(0).mesh);
  double volume = 0.0;
  std::size_t vertices = 0;
  for (const TriangleMesh& hull : hulls) {
    volume += std::abs(signed_volume(hull));
    vertices += hull.vertices.size();
  }
  std::cout << hulls.size() << " hulls, " << vertices << " vertices, volume " << volume * 1e6
            << " cm3 (mesh " << signed_volume(mesh) * 1e6 << " cm3)\n";
  // A mug is not convex: its handle and its cup need several pieces.
  EXPECT_GE(hulls.size(), 3u);
  // The pieces cover the solid (their union is at least its volume) without filling the cup
  // (its convex hull is about 3 times the solid's volume).
  EXPECT_GT(volume, 0.9 * signed_volume(mesh));
  EXPECT_LT(volume, 2.0 * signed_volume(mesh));
}

TEST(ConvexDecomposition, SameMeshSharesOneCachedDecomposition) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Scene mug = load_scene(data / "graspit_mug" / "mug_scene.json");
  const TriangleMesh mesh = physics_detail::mesh_in_own_frame(*mug.objects.at(0).mesh);
  EXPECT_EQ(physics_detail::convex_decomposition(mesh).get(),
            physics_detail::convex_decomposition(TriangleMesh(mesh)).get());
}

TEST(ConvexDecomposition, ABodyMovedRigidlySharesItsDecompositionMovedWithIt) {
  const Scene thesis =
      load_scene(testing::source_dir() / "examples" / "trials" / "thesis_objects.json");
  const MeshBody& body = *thesis.objects.at(8).mesh;  // the creme tube: concave, 624 triangles
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int sample = 0; sample < 10; ++sample) {
    // The rigid motion settle_scene() applies: mesh and pose moved together.
    Eigen::Isometry3d T_new_old = Eigen::Isometry3d::Identity();
    T_new_old.linear() = Eigen::Quaterniond(unit(random), unit(random), unit(random), unit(random))
                             .normalized()
                             .toRotationMatrix();
    T_new_old.translation() = Eigen::Vector3d(unit(random), unit(random), unit(random));
    MeshBody moved = body;
    moved.pose = T_new_old * body.pose;
    moved.mesh = transformed(body.mesh, T_new_old);
    EXPECT_EQ(physics_detail::convex_decomposition(physics_detail::mesh_in_own_frame(body)).get(),
              physics_detail::convex_decomposition(physics_detail::mesh_in_own_frame(moved)).get())
        << "sample " << sample << ": the moved body was decomposed again";
    const std::vector<TriangleMesh> hulls = physics_detail::body_decomposition(body);
    const std::vector<TriangleMesh> moved_hulls = physics_detail::body_decomposition(moved);
    ASSERT_EQ(hulls.size(), moved_hulls.size());
    double worst = 0.0;
    for (std::size_t h = 0; h < hulls.size(); ++h)
      for (std::size_t v = 0; v < hulls[h].vertices.size(); ++v)
        worst =
            std::max(worst, (T_new_old * hulls[h].vertices[v] - moved_hulls[h].vertices[v]).norm());
    EXPECT_LT(worst, 1e-8) << "sample " << sample;
  }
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
