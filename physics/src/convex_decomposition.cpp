#include "convex_decomposition.hpp"

#include <HACD/hacdHACD.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <primgrasp/objects/error.hpp>

#include "convex_hull.hpp"

namespace primgrasp::physics_detail {

namespace {

/// FNV-1a over the mesh's bytes: the cache key (a collision only costs a wrong shape if the
/// vertex and triangle counts also agree, which the key includes too).
std::uint64_t content_hash(const TriangleMesh& mesh) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  for (const Eigen::Vector3d& v : mesh.vertices) mix(v.data(), 3 * sizeof(double));
  for (const Eigen::Vector3i& t : mesh.triangles) mix(t.data(), 3 * sizeof(int));
  return h;
}

using Key = std::tuple<std::uint64_t, std::size_t, std::size_t>;

/// HACD's convex pieces of `mesh`.
std::vector<TriangleMesh> hacd_pieces(const TriangleMesh& mesh) {
  std::vector<HACD::Vec3<HACD::Real>> points;
  points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<HACD::Vec3<long>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(t.x(), t.y(), t.z());

  HACD::HACD hacd;
  hacd.SetPoints(points.data());
  hacd.SetNPoints(points.size());
  hacd.SetTriangles(triangles.data());
  hacd.SetNTriangles(triangles.size());
  // Bullet's own HACD demo settings, except the concavity and the hull size. HACD's
  // concavity is relative to the mesh's size; 0.01 keeps the pieces along a mug's walls (on
  // GraspIt!'s mug: 255 pieces whose volumes add up to 1.09 times the solid's), where 0.1 to
  // 100 already fill the cup (2.9 to 3 times the solid). 32 vertices per piece bound the cost
  // of every contact query.
  hacd.SetCompacityWeight(0.1);
  hacd.SetVolumeWeight(0.0);
  hacd.SetNClusters(2);
  hacd.SetNVerticesPerCH(32);
  hacd.SetConcavity(0.01);
  hacd.SetAddExtraDistPoints(false);
  hacd.SetAddNeighboursDistPoints(false);
  hacd.SetAddFacesPoints(false);
  hacd.Compute();

  std::vector<TriangleMesh> hulls;
  for (std::size_t c = 0; c < hacd.GetNClusters(); ++c) {
    std::vector<HACD::Vec3<HACD::Real>> hull_points(hacd.GetNPointsCH(c));
    std::vector<HACD::Vec3<long>> hull_triangles(hacd.GetNTrianglesCH(c));
    if (hull_points.size() < 4 || !hacd.GetCH(c, hull_points.data(), hull_triangles.data()))
      continue;
    TriangleMesh hull;
    for (const auto& p : hull_points) hull.vertices.emplace_back(p.X(), p.Y(), p.Z());
    for (const auto& t : hull_triangles)
      hull.triangles.emplace_back(int(t.X()), int(t.Y()), int(t.Z()));
    hulls.push_back(std::move(hull));
  }
  return hulls;
}

/// A closed mesh whose volume is within this fraction of its hull's is its hull: one piece.
/// A convex surface tessellated by a triangulation not made for it (the sponge, a rounded box
/// meshed from a subdivided sphere) has valleys along some edges: the sponge's hull holds
/// 0.51 % more (at most 0.9 mm above the mesh), where HACD's 7 pieces hold 17 % more (its
/// pieces overfill every trial mesh: GraspIt!'s mug by 6 %, the creme tube by 6 %). So the hull
/// is the closer body there, and a thousand times cheaper. Real concavities start 5 times
/// higher: the bottle's neck leaves 5.4 % of its hull empty, the massage ball's bumps 7.5 %, the
/// creme tube's flat end 20 %, the cuddly toy 28 %, the mug 63 %: they go to HACD.
constexpr double kConvexVolumeTolerance = 0.01;

/// The convex pieces of `mesh`: its hull when the mesh is closed and fills it (within
/// kConvexVolumeTolerance), else HACD's pieces. An open mesh (a scan) has no volume to compare.
std::vector<TriangleMesh> decompose(const TriangleMesh& mesh) {
  if (is_closed(mesh)) {
    std::optional<TriangleMesh> hull = convex_hull(mesh);
    if (hull && signed_volume(mesh) >= (1.0 - kConvexVolumeTolerance) * signed_volume(*hull))
      return {std::move(*hull)};
  }
  return hacd_pieces(mesh);
}

/// One cache entry per mesh content: filled once, by decompose() or by a registered
/// rigid motion of another mesh's pieces (share_moved_decomposition()).
struct Entry {
  std::once_flag once;
  std::shared_ptr<const std::vector<TriangleMesh>> hulls;
};

/// The entry of `mesh`, made on the first call for its content.
std::shared_ptr<Entry> entry_of(const TriangleMesh& mesh) {
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<Entry>> cache;
  const Key key{content_hash(mesh), mesh.vertices.size(), mesh.triangles.size()};
  const std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<Entry>& slot = cache[key];
  if (!slot) slot = std::make_shared<Entry>();
  return slot;
}

}  // namespace

std::shared_ptr<const std::vector<TriangleMesh>> convex_decomposition(const TriangleMesh& mesh) {
  if (mesh.empty()) throw InputError("convex_decomposition: the mesh has no triangles");
  // The entry is made under the cache's lock; its HACD runs outside it, once, so that meshes
  // decompose in parallel (the trial settles its objects on several threads: one lock around
  // HACD made the other threads wait for the slowest mesh, about 2 s for the sponge).
  const std::shared_ptr<Entry> entry = entry_of(mesh);
  std::call_once(entry->once, [&] {
    entry->hulls = std::make_shared<const std::vector<TriangleMesh>>(decompose(mesh));
  });
  if (entry->hulls->empty())
    throw InputError("convex_decomposition: HACD found no convex piece in a mesh of " +
                     std::to_string(mesh.triangles.size()) + " triangles");
  return entry->hulls;
}

void share_moved_decomposition(const TriangleMesh& given, const Eigen::Isometry3d& T_moved_given,
                               const TriangleMesh& moved) {
  const std::shared_ptr<const std::vector<TriangleMesh>> pieces = convex_decomposition(given);
  const std::shared_ptr<Entry> entry = entry_of(moved);
  std::call_once(entry->once, [&] {
    std::vector<TriangleMesh> moved_pieces;
    moved_pieces.reserve(pieces->size());
    for (const TriangleMesh& piece : *pieces)
      moved_pieces.push_back(transformed(piece, T_moved_given));
    entry->hulls = std::make_shared<const std::vector<TriangleMesh>>(std::move(moved_pieces));
  });
}

}  // namespace primgrasp::physics_detail
