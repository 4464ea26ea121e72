// FCL prints "eigen: too many iterations in Jacobi transform." to std::cerr for every box it
// cannot fit; a scaled mesh printed 32,767 lines before primgrasp's one. The planner refuses
// the meshes that make it print (planner/src/mesh_tree_cache.hpp says why that and not a
// redirected std::cerr), and FCL stays quiet on every mesh it is given.
#include <fcl/geometry/bvh/BVH_model.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <primgrasp/objects/object.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <string>
#include <vector>

#include "mesh_tree_cache.hpp"
#include "support/input_error_message.hpp"

namespace primgrasp {
namespace {

using ::testing::HasSubstr;

/// A tetrahedron with corners at 0 and `size` on each axis, moved by `offset` along x.
TriangleMesh tetrahedron(double size, double offset = 0.0) {
  TriangleMesh mesh;
  mesh.vertices = {{offset, 0, 0}, {offset + size, 0, 0}, {offset, size, 0}, {offset, 0, size}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

/// What FCL itself prints while fitting its OBB tree to `mesh` (no primgrasp check between).
std::string fcl_output_fitting(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  ::testing::internal::CaptureStderr();
  fcl::BVHModel<fcl::OBBd> bvh;
  bvh.beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  bvh.addSubModel(vertices, triangles);
  bvh.endModel();
  return ::testing::internal::GetCapturedStderr();
}

Object mesh_object(const std::string& name, const TriangleMesh& mesh) {
  Object object;
  object.name = name;
  object.mesh = MeshBody{};
  object.mesh->mesh = mesh;
  return object;
}

TEST(FclConsole, FclPrintsJacobiFailuresForTheMeshesThePlannerRefuses) {
  // The reference for the check: these are the inputs FCL cannot fit.
  EXPECT_THAT(fcl_output_fitting(tetrahedron(1e160)), HasSubstr("eigen: too many iterations"));
  EXPECT_THAT(fcl_output_fitting(tetrahedron(0.05, 1e200)),
              HasSubstr("eigen: too many iterations"));
}

TEST(FclConsole, FclIsQuietOnMeshesUpToTheCoordinateLimit) {
  for (const double size : {1e-300, 1e-9, 0.05, 1e3, 1e50, kMaxFclCoordinate}) {
    EXPECT_EQ(fcl_output_fitting(tetrahedron(size)), "") << size;
    EXPECT_EQ(fcl_output_fitting(tetrahedron(size * 1e-3, kMaxFclCoordinate - size * 1e-3)), "")
        << size;
  }
}

TEST(FclConsole, AMeshFclCannotFitIsRefusedInOneLineAndFclPrintsNothing) {
  for (const TriangleMesh& mesh : {tetrahedron(1e160), tetrahedron(0.05, 1e200)}) {
    ::testing::internal::CaptureStderr();
    const std::string message =
        testing::input_error_message([&] { GraspObject(mesh_object("scaled", mesh)); });
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    EXPECT_THAT(message, HasSubstr("GraspObject: object 'scaled': vertex "));
    EXPECT_THAT(message, HasSubstr("collision meshes need finite coordinates within 1e+100 m"));
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace primgrasp
