#pragma once
// Private: the OBB trees of mesh bodies, built once per distinct mesh and shared.
#include <fcl/geometry/bvh/BVH_model.h>

#include <memory>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <string>

#include "mesh_hierarchy.hpp"

namespace primgrasp {

/// Largest |coordinate| (m) of a mesh FCL fits boxes to. FCL's box fitting takes the
/// eigenvectors of the vertices' covariance by Jacobi sweeps; a non-finite covariance (a vertex
/// not finite, or beyond about 1e150 m, where the squares' sums overflow) never converges, and
/// FCL then prints "eigen: too many iterations in Jacobi transform." to std::cerr once per box
/// (32,767 lines for one scaled mesh). Refusing that input is what keeps FCL quiet: std::cerr
/// is process-wide, so redirecting it around FCL calls would race with, and swallow, what
/// other threads of the caller print.
inline constexpr double kMaxFclCoordinate = 1e100;

/// Throws InputError "<what>: vertex <i> is <p>: ..." when a vertex of `mesh` is not finite or
/// beyond kMaxFclCoordinate.
void check_fcl_fittable(const TriangleMesh& mesh, const std::string& what);

/// FCL's bounding volume hierarchy of `mesh` (identity pose = the mesh's frame). Throws
/// InputError for a mesh FCL cannot fit (check_fcl_fittable).
template <typename BV>
std::shared_ptr<fcl::BVHModel<BV>> make_bvh(const TriangleMesh& mesh) {
  check_fcl_fittable(mesh, "collision mesh");
  auto bvh = std::make_shared<fcl::BVHModel<BV>>();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  bvh->addSubModel(vertices, triangles);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

/// The two OBB trees a mesh body collides through: FCL's (collision tests, the root box of
/// the distance lower bound) and its compact copy (the distance descent). Immutable.
struct MeshTrees {
  std::shared_ptr<const fcl::BVHModel<fcl::OBBd>> bvh;
  std::shared_ptr<const MeshHierarchy> hierarchy;
};

/// The trees of `mesh`: built, or those of an equal mesh (the same vertices and triangles, bit
/// for bit) among the last few built in this process, which are the same trees, as building is
/// deterministic. A plan builds its GraspObject afresh, and fitting the mug's 3450 triangles
/// cost 6% of its plan: repeated plans of one object (a service, the benchmarks) fit it once.
/// Thread-safe; the cache holds at most kCachedMeshTrees meshes (least recently used out).
MeshTrees mesh_trees(const TriangleMesh& mesh);

constexpr int kCachedMeshTrees = 4;

}  // namespace primgrasp
