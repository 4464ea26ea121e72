#include "mesh_tree_cache.hpp"

#include <cstring>
#include <list>
#include <mutex>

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
