// The convex decomposition of mesh bodies (physics/src/convex_decomposition): a convex mesh's
// hull, else Bullet's HACD; a settled mesh's pieces are the given mesh's moved with it.
#include "convex_decomposition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/physics/settle_scene.hpp>
#include <random>
#include <thread>

#include "convex_hull.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

Object trial_object(const std::string& name) {
  const Scene trial =
      load_scene(testing::source_dir() / "examples" / "trials" / "thesis_objects.json");
  const auto it = std::find_if(trial.objects.begin(), trial.objects.end(),
                               [&](const Object& o) { return o.name == name; });
  if (it == trial.objects.end()) throw std::runtime_error("no trial object " + name);
  return *it;
}

double total_volume(const std::vector<TriangleMesh>& pieces) {
  double volume = 0.0;
  for (const TriangleMesh& piece : pieces) volume += std::abs(signed_volume(piece));
  return volume;
}

Eigen::Isometry3d random_motion(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  T.translation() = 0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

bool same_bits(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices == b.vertices && a.triangles == b.triangles;
}

TEST(ConvexDecomposition, ConvexMeshIsOnePieceWithItsOwnVolumeOnSeededRandomHulls) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int sample = 0; sample < 100; ++sample) {
    // A closed convex mesh: the hull of random points in a box of a few centimetres, moved.
    TriangleMesh points;
    const Eigen::Vector3d half(0.01 + 0.005 * (sample % 8), 0.03, 0.02 + 0.01 * (sample % 3));
    for (int i = 0; i < 8 + sample % 40; ++i)
      points.vertices.emplace_back(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
    const TriangleMesh mesh = transformed(*physics_detail::convex_hull(points), random_motion(rng));
    ASSERT_TRUE(is_closed(mesh));
    const auto pieces = physics_detail::convex_decomposition(mesh);
    ASSERT_EQ(pieces->size(), 1u) << "sample " << sample;
    EXPECT_NEAR(signed_volume(pieces->front()), signed_volume(mesh), 1e-12 * signed_volume(mesh))
        << "sample " << sample;
  }
}

TEST(ConvexDecomposition, TrialsConvexMeshesAreOnePieceTheirHulls) {
  // The sponge (a rounded box, 0.5 % short of its hull), the spectacle case (an elliptic
  // capsule) and the pentagonal prism.
  for (const char* name : {"sponge", "spectacle_case", "wooden_pentagon"}) {
    const TriangleMesh mesh = trial_object(name).mesh->mesh;
    const auto pieces = physics_detail::convex_decomposition(mesh);
    ASSERT_EQ(pieces->size(), 1u) << name;
    const double hull = signed_volume(*physics_detail::convex_hull(mesh));
    EXPECT_NEAR(signed_volume(pieces->front()), hull, 1e-12 * hull) << name;
    EXPECT_LE(signed_volume(mesh), hull * (1 + 1e-12)) << name;
    EXPECT_GT(signed_volume(mesh), 0.99 * hull) << name;
  }
}

TEST(ConvexDecomposition, TrialsConcaveMeshesGoThroughHACD) {
  // The bottle's neck (5.4 % of its hull empty, the nearest to the 1 % tolerance), the massage
  // ball's bumps (7.5 %), the creme tube's flat end (20 %).
  for (const char* name : {"bottle", "massage_ball", "creme_tube"}) {
    const TriangleMesh mesh = trial_object(name).mesh->mesh;
    EXPECT_LT(signed_volume(mesh), 0.99 * signed_volume(*physics_detail::convex_hull(mesh)))
        << name;
    EXPECT_GE(physics_detail::convex_decomposition(mesh)->size(), 3u) << name;
  }
}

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

TEST(ConvexDecomposition, MovedMeshSharesTheGivenPiecesMovedBitForBit) {
  // The creme tube: 11 HACD pieces, which HACD would not find again on moved vertices.
  const TriangleMesh given = trial_object("creme_tube").mesh->mesh;
  const auto given_pieces = physics_detail::convex_decomposition(given);
  std::mt19937 rng(3);
  for (int sample = 0; sample < 5; ++sample) {
    const Eigen::Isometry3d T = random_motion(rng);
    const TriangleMesh moved = transformed(given, T);
    // Registered from two threads at once: the same pieces whichever comes first.
    std::thread other([&] { physics_detail::share_moved_decomposition(given, T, moved); });
    physics_detail::share_moved_decomposition(given, T, moved);
    other.join();
    const auto pieces = physics_detail::convex_decomposition(moved);
    ASSERT_EQ(pieces->size(), given_pieces->size()) << "sample " << sample;
    for (std::size_t i = 0; i < pieces->size(); ++i)
      EXPECT_TRUE(same_bits((*pieces)[i], transformed((*given_pieces)[i], T)))
          << "sample " << sample << ", piece " << i;
    EXPECT_NEAR(total_volume(*pieces), total_volume(*given_pieces),
                1e-12 * total_volume(*given_pieces));
  }
}

TEST(ConvexDecomposition, SettledMeshIsDecomposedAsTheGivenPiecesMovedToTheRestPose) {
  // The cuddly toy rolls centimetres before it rests (HACD: 61 pieces).
  Scene scene;
  scene.table = Table{};
  scene.objects = {trial_object("cuddly_toy")};
  const SettleResult settled = settle_scene(scene);
  ASSERT_GT(settled.objects[0].moved, 5e-3) << "the given pose is not a rest pose";
  const Eigen::Isometry3d& T = settled.objects[0].T_rest_given;
  const auto given_pieces = physics_detail::convex_decomposition(scene.objects[0].mesh->mesh);
  const auto pieces = physics_detail::convex_decomposition(settled.scene.objects[0].mesh->mesh);
  ASSERT_EQ(pieces->size(), given_pieces->size());
  for (std::size_t i = 0; i < pieces->size(); ++i)
    EXPECT_TRUE(same_bits((*pieces)[i], transformed((*given_pieces)[i], T))) << "piece " << i;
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
