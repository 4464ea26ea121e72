#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/mass_properties.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <vector>

#include "support/random_primitives.hpp"

namespace primgrasp {
namespace {

using ::testing::HasSubstr;
using testing::kPrimitiveKinds;
using testing::random_primitive;

double body_volume(const Primitive& p) {
  if (const auto* plane = std::get_if<PlanePatch>(&p)) return volume(plane_patch_slab(*plane));
  return volume(p);
}

TEST(Tessellate, EveryPrimitiveIsClosedOrientedAndGenusZero) {
  std::mt19937_64 rng(11);
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 8; ++i) {
      const Primitive p = random_primitive(kind, rng);
      const TriangleMesh mesh = tessellate(p);
      SCOPED_TRACE(type_name(p) + " kind " + std::to_string(kind));
      EXPECT_TRUE(is_closed(mesh));
      const int v = static_cast<int>(mesh.vertices.size());
      const int f = static_cast<int>(mesh.triangles.size());
      EXPECT_EQ(v - count_edges(mesh) + f, 2);  // Euler characteristic of a sphere
      EXPECT_GT(signed_volume(mesh), 0.0);
    }
}

TEST(Tessellate, ClosedMeshesStopBeingClosedWhenAnyTriangleIsFlippedDroppedOrRepeated) {
  // is_closed: every directed edge once, and its reverse once. Each break of that, at a
  // seeded random triangle of a closed tessellation, must be seen; relabelling the vertices
  // must not matter.
  std::mt19937_64 rng(13);
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 4; ++i) {
      const TriangleMesh mesh = tessellate(random_primitive(kind, rng));
      SCOPED_TRACE("kind " + std::to_string(kind) + " sample " + std::to_string(i));
      ASSERT_TRUE(is_closed(mesh));
      std::uniform_int_distribution<std::size_t> pick(0, mesh.triangles.size() - 1);
      const std::size_t t = pick(rng);
      TriangleMesh flipped = mesh, dropped = mesh, repeated = mesh, relabelled = mesh;
      std::swap(flipped.triangles[t][1], flipped.triangles[t][2]);
      dropped.triangles.erase(dropped.triangles.begin() + static_cast<std::ptrdiff_t>(t));
      repeated.triangles.push_back(mesh.triangles[t]);
      EXPECT_FALSE(is_closed(flipped));
      EXPECT_FALSE(is_closed(dropped));
      EXPECT_FALSE(is_closed(repeated));
      std::vector<int> label(mesh.vertices.size());
      std::iota(label.begin(), label.end(), 0);
      std::shuffle(label.begin(), label.end(), rng);
      for (Eigen::Vector3i& tri : relabelled.triangles)
        for (int k = 0; k < 3; ++k) tri[k] = label[static_cast<std::size_t>(tri[k])];
      EXPECT_TRUE(is_closed(relabelled));
    }
}

TEST(Tessellate, FaceNormalsPointAwayFromAnInteriorPoint) {
  // Every primitive is convex: each face's normal points away from the centroid.
  std::mt19937_64 rng(12);
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 6; ++i) {
      const Primitive p = random_primitive(kind, rng);
      const TriangleMesh mesh = tessellate(p);
      const Eigen::Vector3d inside = std::holds_alternative<PlanePatch>(p)
                                         ? centroid(plane_patch_slab(std::get<PlanePatch>(p)))
                                         : centroid(p);
      int wrong = 0;
      for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
        const auto& tri = mesh.triangles[t];
        const Eigen::Vector3d c =
            (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
        if (face_normal(mesh, t).dot(c - inside) <= 0.0) ++wrong;
      }
      EXPECT_EQ(wrong, 0) << type_name(p);
    }
}

TEST(Tessellate, VolumeWithinHalfPercentAtDefaultResolution) {
  std::mt19937_64 rng(13);
  for (int kind = 0; kind < kPrimitiveKinds; ++kind)
    for (int i = 0; i < 40; ++i) {
      const Primitive p = random_primitive(kind, rng);
      const double analytic = body_volume(p);
      const double meshed = signed_volume(tessellate(p));
      EXPECT_NEAR(meshed / analytic, 1.0, 5e-3) << type_name(p) << " " << analytic;
    }
}

TEST(Tessellate, SmallestShapesKeepTheirVolumeToo) {
  const TessellationRequest request;
  for (double r : {0.005, 0.007, 0.01}) {
    EXPECT_NEAR(
        signed_volume(tessellate(Sphere{{0, 0, 0}, r}, request)) / volume(Sphere{{0, 0, 0}, r}),
        1.0, 5e-3);
    const Cylinder c{{0, 0, 0}, {0, 0, 1}, r, 0.01};
    EXPECT_NEAR(signed_volume(tessellate(c)) / volume(c), 1.0, 5e-3);
    const Cone cone{{0, 0, 0}, {0, 0, 1}, 0.4, 0.0, r};
    EXPECT_NEAR(signed_volume(tessellate(cone)) / volume(cone), 1.0, 5e-3);
  }
}

TEST(Tessellate, VerticesWithinChordErrorOfTheSurface) {
  std::mt19937_64 rng(14);
  for (const double chord : {2e-4, 1e-3}) {
    TessellationRequest request;
    request.max_chord_error = chord;
    for (int kind = 0; kind < kPrimitiveKinds; ++kind)
      for (int i = 0; i < 6; ++i) {
        const Primitive p = random_primitive(kind, rng);
        const TriangleMesh mesh = tessellate(p, request);
        double worst = 0.0;
        for (const auto& v : mesh.vertices)
          worst = std::max(worst, std::abs(signed_distance(p, v)));
        // Rounding in the sweep: a few 1e-15 m.
        EXPECT_LE(worst, chord + 1e-12) << type_name(p);
      }
  }
}

TEST(Tessellate, EverySphereTriangleStaysWithinChordErrorInsideTheSurface) {
  // The resolution search looks at one longitude sector; this checks every triangle.
  for (const double r : {0.005, 0.03, 0.11, 0.5, 2.0, 20.0}) {
    const Sphere s{{0.1, -0.2, 0.3}, r};
    const TessellationRequest request;
    const TriangleMesh mesh = tessellate(s, request);
    double deepest = r;
    for (const auto& t : mesh.triangles)
      deepest =
          std::min(deepest, (closest_point_on_triangle(mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                       mesh.vertices[t[2]], s.center) -
                             s.center)
                                .norm());
    EXPECT_LE(r - deepest, request.max_chord_error * (1.0 + 1e-9)) << r;
    EXPECT_GT(r - deepest, 0.0) << r;  // chords do cut inside: the check can fail
  }
}

TEST(Tessellate, HugeRadiiStopAtMaxSegmentsClosedAndWithTheirVolume) {
  const TessellationRequest request;
  const int n = request.max_segments;
  const Sphere sphere{{0, 0, 0}, 1e6};
  const Cylinder cylinder{{0, 0, 0}, {0, 0, 1}, 1e9, 1.0};
  const Cone cone{{0, 0, 0}, {0, 0, 1}, 0.5, 0.0, 1e9};
  const TriangleMesh s = tessellate(sphere, request);
  const TriangleMesh c = tessellate(cylinder, request);
  const TriangleMesh k = tessellate(cone, request);
  // A sphere of m bands has 2m longitudes: (m - 1) rings of 2m vertices and two tips.
  EXPECT_EQ(s.vertices.size(), static_cast<std::size_t>((n / 2 - 1) * n + 2));
  EXPECT_EQ(c.vertices.size(), static_cast<std::size_t>(2 * n + 2));
  EXPECT_EQ(k.vertices.size(), static_cast<std::size_t>(n + 2));
  for (const TriangleMesh* mesh : {&s, &c, &k}) EXPECT_TRUE(is_closed(*mesh));
  EXPECT_NEAR(signed_volume(s) / volume(sphere), 1.0, 1e-9);
  EXPECT_NEAR(signed_volume(c) / volume(cylinder), 1.0, 1e-9);
  EXPECT_NEAR(signed_volume(k) / volume(cone), 1.0, 1e-9);
  // Below the cap the chord error decides: a 1 m sphere has fewer longitudes than the cap.
  EXPECT_LT(tessellate(Sphere{{0, 0, 0}, 1.0}, request).vertices.size(), s.vertices.size());
}

TEST(Tessellate, FullConeHasOneApexVertexAndNoDegenerateTriangle) {
  const Cone cone{{0.1, 0.2, 0.3}, {0, 0, 1}, 0.5, 0.0, 0.1};
  const TriangleMesh mesh = tessellate(cone);
  int at_apex = 0;
  for (const auto& v : mesh.vertices)
    if ((v - cone.apex).norm() < 1e-12) ++at_apex;
  EXPECT_EQ(at_apex, 1);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    EXPECT_GT((b - a).cross(c - a).norm(), 1e-12);
  }
}

TEST(Tessellate, FinerChordErrorGivesMoreTriangles) {
  const Sphere s{{0, 0, 0}, 0.1};
  TessellationRequest coarse, fine;
  coarse.max_chord_error = 1e-3;
  fine.max_chord_error = 1e-4;
  EXPECT_LT(tessellate(s, coarse).triangles.size(), tessellate(s, fine).triangles.size());
}

TEST(Tessellate, RejectsBadRequestAndPrimitive) {
  TessellationRequest request;
  request.max_chord_error = 0.0;
  EXPECT_THAT(
      [&] {
        tessellate(Sphere{{0, 0, 0}, 0.1}, request);
      },
      ::testing::ThrowsMessage<InputError>(
          HasSubstr("max_chord_error: must be finite and positive, got 0")));
  TessellationRequest inverted;
  inverted.max_segments = inverted.min_segments - 1;
  EXPECT_THAT(
      [&] {
        tessellate(Sphere{{0, 0, 0}, 0.1}, inverted);
      },
      ::testing::ThrowsMessage<InputError>(
          HasSubstr("max_segments: must be in [min_segments (16), 100000], got 15")));
  EXPECT_THAT(
      [&] {
        tessellate(Sphere{{0, 0, 0}, -0.1});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("radius: must be positive, got -0.1")));
}

TEST(MassProperties, SolidConeCentreOfMassAtAQuarterHeightFromItsBase) {
  const double h = 0.12;
  const Cone cone{{0, 0, 0.2}, {0, 0, -1}, 0.3, 0.0, h};  // apex up, base at z = 0.08
  const MassProperties mp = mass_properties(tessellate(cone));
  const double base_z = 0.2 - h;
  EXPECT_NEAR(mp.center_of_mass.z(), base_z + h / 4, 1e-5);
  EXPECT_NEAR(centroid(cone).z(), base_z + h / 4, 1e-12);
  EXPECT_NEAR(mp.center_of_mass.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(mp.volume / volume(cone), 1.0, 1e-3);
}

TEST(MassProperties, BoxExact) {
  const Box box{{0.1, -0.2, 0.3}, {0.06, 0.08, 0.10}, Eigen::Quaterniond::Identity()};
  const MassProperties mp = mass_properties(tessellate(box));
  EXPECT_NEAR(mp.volume, 0.06 * 0.08 * 0.10, 1e-15);
  EXPECT_LT((mp.center_of_mass - box.center).norm(), 1e-12);
  EXPECT_NEAR(mp.max_radius, 0.5 * std::sqrt(0.06 * 0.06 + 0.08 * 0.08 + 0.1 * 0.1), 1e-12);
}

TEST(MassProperties, RejectsEmptyAndInvertedMeshes) {
  EXPECT_THAT([] { mass_properties(TriangleMesh{}); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no triangles")));
  TriangleMesh inverted = tessellate(Sphere{{0, 0, 0}, 0.05});
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  EXPECT_THAT([&] { mass_properties(inverted); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no positive volume")));
}

}  // namespace
}  // namespace primgrasp
