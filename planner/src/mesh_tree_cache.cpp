#include "mesh_tree_cache.hpp"

#include <cmath>
#include <cstring>
#include <list>
#include <mutex>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>

namespace primgrasp {
namespace {

bool same_mesh(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::memcmp(a.vertices.data(), b.vertices.data(),
                     a.vertices.size() * sizeof(Eigen::Vector3d)) == 0 &&
         std::memcmp(a.triangles.data(), b.triangles.data(),
                     a.triangles.size() * sizeof(Eigen::Vector3i)) == 0;
}

struct Cached {
  TriangleMesh mesh;
  MeshTrees trees;
};

}  // namespace

void check_fcl_fittable(const TriangleMesh& mesh, const std::string& what) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& p = mesh.vertices[i];
    if (p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxFclCoordinate) continue;
    throw InputError(what + ": vertex " + std::to_string(i) + " is " + format_vector(p) +
                     ": collision meshes need finite coordinates within " +
                     format_number(kMaxFclCoordinate) + " m");
  }
}

MeshTrees mesh_trees(const TriangleMesh& mesh) {
  static std::mutex mutex;
  static std::list<Cached> cache;  // most recently used first
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (auto it = cache.begin(); it != cache.end(); ++it)
      if (same_mesh(it->mesh, mesh)) {
        cache.splice(cache.begin(), cache, it);
        return cache.front().trees;
      }
  }
  // Built outside the lock: plans of other objects need not wait (two threads building the
  // same mesh at once both build it, and one copy stays).
  MeshTrees trees;
  auto bvh = make_bvh<fcl::OBBd>(mesh);
  trees.hierarchy = std::make_shared<const MeshHierarchy>(*bvh);
  trees.bvh = std::move(bvh);
  const std::lock_guard<std::mutex> lock(mutex);
  cache.push_front(Cached{mesh, trees});
  if (cache.size() > static_cast<size_t>(kCachedMeshTrees)) cache.pop_back();
  return trees;
}

}  // namespace primgrasp
