#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/tessellate.hpp>

#include "support/random_primitives.hpp"

namespace primgrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Object bottle() {
  Object o;
  o.name = "bottle";
  o.primitives = {Cylinder{{0, 0, 0.075}, {0, 0, 1}, 0.035, 0.15}, Sphere{{0, 0, 0.17}, 0.03}};
  return o;
}

TEST(ObjectMassProperties, SeparatePrimitivesAreExactSums) {
  Object o;
  o.primitives = {Sphere{{0, 0, 0}, 0.05}, Box{{0.3, 0, 0}, {0.1, 0.1, 0.1}, {1, 0, 0, 0}}};
  const MassProperties mp = mass_properties(o);
  const double vs = volume(o.primitives[0]), vb = 1e-3;
  EXPECT_DOUBLE_EQ(mp.volume, vs + vb);
  EXPECT_NEAR(mp.center_of_mass.x(), 0.3 * vb / (vs + vb), 1e-15);
  // Farthest surface point: the box corner beyond, or the sphere's far side.
  const double cx = mp.center_of_mass.x();
  EXPECT_NEAR(mp.max_radius, std::max(std::sqrt(std::pow(0.35 - cx, 2) + 0.005), cx + 0.05), 1e-12);
}

TEST(ObjectMassProperties, OverlapCountsOnce) {
  // The bottle's sphere dips 1 cm into the cylinder: a spherical cap of height 1 cm lies inside.
  const Object o = bottle();
  const double cap_h = 0.01, r = 0.03;
  const double cap = M_PI * cap_h * cap_h * (3 * r - cap_h) / 3;
  const double cap_z = 0.17 - 3 * std::pow(2 * r - cap_h, 2) / (4 * (3 * r - cap_h));  // centroid
  const double vc = volume(o.primitives[0]), vs = volume(o.primitives[1]);
  const double expected = vc + vs - cap;
  const MassProperties mp = mass_properties(o);
  // The grid integrates only the 0.85 cm^3 cap: 1 % of it is 1e-4 of the whole.
  EXPECT_NEAR(mp.volume / expected, 1.0, 2e-5);
  const double z = (vc * 0.075 + vs * 0.17 - cap * cap_z) / expected;
  EXPECT_NEAR(mp.center_of_mass.z(), z, 2e-5);
  EXPECT_NEAR(mp.center_of_mass.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(mp.max_radius, std::max(z, 0.2 - z), 1e-3);
}

TEST(ObjectMassProperties, IdenticalPrimitivesCountOnce) {
  Object o;
  const Box box{{0, 0, 0}, {0.06, 0.08, 0.1}, {1, 0, 0, 0}};
  o.primitives = {box, box};
  EXPECT_NEAR(mass_properties(o).volume / volume(box), 1.0, 5e-3);
}

TEST(ObjectMassProperties, AgreesWithTheTessellatedUnionOfSeparateParts) {
  // Two far apart primitives: the mesh route and the analytic route give the same numbers.
  Object o;
  o.primitives = {Cone{{0, 0, 0.1}, {0, 0, -1}, 0.4, 0.0, 0.1}, Sphere{{0.3, 0.1, 0}, 0.04}};
  const MassProperties analytic = mass_properties(o);
  Object meshed;
  meshed.mesh = MeshBody{};
  meshed.mesh->mesh = collision_mesh(o);
  const MassProperties from_mesh = mass_properties(meshed);
  EXPECT_NEAR(from_mesh.volume / analytic.volume, 1.0, 1e-6);
  EXPECT_LT((from_mesh.center_of_mass - analytic.center_of_mass).norm(), 1e-5);
  EXPECT_NEAR(from_mesh.max_radius, analytic.max_radius, 2e-4);
}

TEST(ObjectMassProperties, CentreOfMassOverrideMovesTheMaxRadius) {
  Object o;
  o.primitives = {Sphere{{0, 0, 0}, 0.05}};
  o.center_of_mass = Eigen::Vector3d(0.01, 0, 0);
  const MassProperties mp = mass_properties(o);
  EXPECT_EQ(mp.center_of_mass, Eigen::Vector3d(0.01, 0, 0));
  EXPECT_NEAR(mp.max_radius, 0.06, 1e-15);
}

TEST(ObjectMassProperties, OpenMeshGivesABestEstimate) {
  // A closed box with its top removed: still a box-shaped estimate near the true centre.
  const Box box{{0, 0, 0.05}, {0.1, 0.1, 0.1}, {1, 0, 0, 0}};
  TriangleMesh mesh = tessellate(box);
  std::vector<Eigen::Vector3i> kept;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    if (face_normal(mesh, t).z() < 0.9) kept.push_back(mesh.triangles[t]);
  mesh.triangles = kept;
  ASSERT_FALSE(is_closed(mesh));
  Object o;
  o.mesh = MeshBody{};
  o.mesh->mesh = mesh;
  const MassProperties mp = mass_properties(o);
  EXPECT_GT(mp.volume, 0.5e-3);
  EXPECT_LT(mp.volume, 1e-3);
  EXPECT_LT((mp.center_of_mass - box.center).head<2>().norm(), 1e-12);
  EXPECT_LT(std::abs(mp.center_of_mass.z() - 0.05), 0.03);
}

TEST(ObjectMassProperties, EmptyObjectIsAnError) {
  Object o;
  o.name = "ghost";
  EXPECT_THAT(
      [&] { mass_properties(o); },
      ThrowsMessage<InputError>(HasSubstr("object \"ghost\": has neither primitives nor a mesh")));
}

TEST(ObjectSignedDistance, MeshAgreesWithPrimitivesWithinTheChordError) {
  std::mt19937_64 rng(21);
  Object prims;
  prims.primitives = {Cylinder{{0, 0, 0.05}, {0, 0, 1}, 0.03, 0.1}};
  Object meshed;
  meshed.mesh = MeshBody{};
  meshed.mesh->mesh = collision_mesh(prims);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng) + 0.05);
    EXPECT_NEAR(signed_distance(meshed, p), signed_distance(prims, p), 2.1e-4);
  }
}

TEST(ObjectSignedDistance, UnionIsTheMinimum) {
  const Object o = bottle();
  EXPECT_NEAR(signed_distance(o, {0, 0, 0.21}), 0.01, 1e-15);
  EXPECT_NEAR(signed_distance(o, {0.045, 0, 0.05}), 0.01, 1e-15);
  EXPECT_LT(signed_distance(o, {0, 0, 0.15}), 0.0);
}

TEST(CollisionMesh, IsTheMeshOrTheTessellatedPrimitives) {
  const Object o = bottle();
  const TriangleMesh m = collision_mesh(o);
  EXPECT_EQ(m.triangles.size(), tessellate(o.primitives[0]).triangles.size() +
                                    tessellate(o.primitives[1]).triangles.size());
  Object with_mesh = o;
  with_mesh.mesh = MeshBody{};
  with_mesh.mesh->mesh = tessellate(Box{{0, 0, 0}, {0.1, 0.1, 0.1}, {1, 0, 0, 0}});
  EXPECT_EQ(collision_mesh(with_mesh).triangles.size(), 12u);
}

}  // namespace
}  // namespace primgrasp
