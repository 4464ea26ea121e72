// The symmetry the held test ignores (physics/src/object_symmetry): which bodies are round,
// and that a turn about the symmetry does not count while a tilt does.
#include "object_symmetry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/objects/tessellate.hpp>
#include <random>

namespace primgrasp {
namespace {

using physics_detail::object_symmetry;
using physics_detail::ObjectSymmetry;

/// An object whose body is the mesh of `primitive` (as a scene's mesh object is).
Object mesh_object(const Primitive& primitive) {
  Object object;
  object.name = "mesh";
  object.mesh = MeshBody{};
  object.mesh->mesh = tessellate(primitive);
  return object;
}

const Eigen::Vector3d kTiltedAxis = Eigen::Vector3d(1, 2, 3).normalized();

TEST(ObjectSymmetry, RevolvedMeshHasItsAxisWhereverItPoints) {
  const ObjectSymmetry s =
      object_symmetry(mesh_object(Cylinder{{0.1, -0.2, 0.05}, kTiltedAxis, 0.03, 0.12}));
  ASSERT_EQ(s.kind, ObjectSymmetry::Kind::Axis);
  EXPECT_GT(std::abs(s.axis.dot(kTiltedAxis)), 1.0 - 1e-9);
}

TEST(ObjectSymmetry, SphereMeshHasItsCentre) {
  EXPECT_EQ(object_symmetry(mesh_object(Sphere{{0.0, 0.3, 0.1}, 0.05})).kind,
            ObjectSymmetry::Kind::Point);
}

TEST(ObjectSymmetry, BoxMeshAndBoxPrimitiveHaveNone) {
  const Box cube{{0, 0, 0.05}, {0.1, 0.1, 0.1}, Eigen::Quaterniond::Identity()};
  EXPECT_EQ(object_symmetry(mesh_object(cube)).kind, ObjectSymmetry::Kind::None);
  Object primitive;
  primitive.primitives = {cube};
  EXPECT_EQ(object_symmetry(primitive).kind, ObjectSymmetry::Kind::None);
}

TEST(ObjectSymmetry, RevolvedMeshWithBumpsOfAMillimetreHasNone) {
  Object bumpy = mesh_object(Cylinder{{0, 0, 0.05}, Eigen::Vector3d::UnitZ(), 0.03, 0.1});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> bump(-1e-3, 1e-3);
  for (Eigen::Vector3d& v : bumpy.mesh->mesh.vertices)
    v += Eigen::Vector3d(bump(rng), bump(rng), 0);
  EXPECT_EQ(object_symmetry(bumpy).kind, ObjectSymmetry::Kind::None);
}

TEST(ObjectSymmetry, SpinAboutTheAxisDoesNotCountAndATiltCountsInFull) {
  const ObjectSymmetry s =
      object_symmetry(mesh_object(Cylinder{{0, 0, 0}, kTiltedAxis, 0.03, 0.1}));
  ASSERT_EQ(s.kind, ObjectSymmetry::Kind::Axis);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), tilt(0.0, 1.5);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                                  .normalized()
                                  .toRotationMatrix();
    const double spin = angle(rng), t = tilt(rng);
    const Eigen::Vector3d perpendicular = kTiltedAxis.unitOrthogonal();
    const Eigen::Matrix3d spun = R * Eigen::AngleAxisd(spin, kTiltedAxis).toRotationMatrix();
    const Eigen::Matrix3d tilted = R * Eigen::AngleAxisd(t, perpendicular).toRotationMatrix();
    EXPECT_NEAR(s.turn(R, spun), 0.0, 1e-6);
    EXPECT_NEAR(s.turn(R, tilted), t, 1e-6);
  }
}

}  // namespace
}  // namespace primgrasp
