#include "convex_hull.hpp"

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

extern "C" {
#include <libqhull_r/libqhull_r.h>
}

namespace primgrasp::physics_detail {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

/// qhull's triangulated facets as outward triangles over `mesh`'s vertex indices.
std::vector<Eigen::Vector3i> outward_facets(qhT* qh, const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3i> triangles;
  facetT* facet = nullptr;
  FORALLfacets {
    Eigen::Vector3i t;
    int corner = 0;
    vertexT* vertex = nullptr;
    vertexT** vertexp = nullptr;
    FOREACHvertex_(facet->vertices) t[corner++] = qh_pointid(qh, vertex->point);
    // qhull's vertex order does not say which side is out; its facet normal does.
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(t[0])];
    const Eigen::Vector3d n =
        (mesh.vertices[std::size_t(t[1])] - a).cross(mesh.vertices[std::size_t(t[2])] - a);
    if (n.dot(Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2])) < 0)
      std::swap(t[1], t[2]);
    triangles.push_back(t);
  }
  return triangles;
}

/// `triangles` over `mesh`'s vertices as a mesh of the vertices they use, in order of first use.
TriangleMesh compacted(const TriangleMesh& mesh, const std::vector<Eigen::Vector3i>& triangles) {
  TriangleMesh hull;
  std::map<int, int> index_of;
  for (const Eigen::Vector3i& t : triangles) {
    Eigen::Vector3i u;
    for (int k = 0; k < 3; ++k) {
      const auto [it, added] = index_of.emplace(t[k], int(hull.vertices.size()));
      if (added) hull.vertices.push_back(mesh.vertices[std::size_t(t[k])]);
      u[k] = it->second;
    }
    hull.triangles.push_back(u);
  }
  return hull;
}

}  // namespace

std::optional<TriangleMesh> convex_hull(const TriangleMesh& mesh) {
  if (mesh.vertices.size() < 4) return std::nullopt;
  std::vector<coordT> points;
  points.reserve(3 * mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) points.insert(points.end(), {v.x(), v.y(), v.z()});

  // qhull reports to a FILE*; an in-memory one per call swallows its messages (a flat mesh's
  // precision report) without a shared file. Messages beyond the buffer are dropped.
  char messages[1024];
  const std::unique_ptr<std::FILE, FileCloser> sink(fmemopen(messages, sizeof messages, "w"));
  if (!sink) return std::nullopt;
  // One reentrant qhull instance per call: no global state, no lock. "Qt" triangulates the
  // facets (a box's square faces come as two triangles each).
  const auto qh_storage = std::make_unique<qhT>();
  qhT* qh = qh_storage.get();
  QHULL_LIB_CHECK
  qh_zero(qh, sink.get());
  std::string command = "qhull Qt";  // qh_new_qhull wants a mutable string
  const int exit_code = qh_new_qhull(qh, 3, int(mesh.vertices.size()), points.data(), False,
                                     command.data(), nullptr, sink.get());
  std::optional<TriangleMesh> hull;
  if (exit_code == 0) hull = compacted(mesh, outward_facets(qh, mesh));
  qh_freeqhull(qh, !qh_ALL);
  int long_blocks = 0;
  int long_bytes = 0;
  qh_memfreeshort(qh, &long_blocks, &long_bytes);
  return hull;
}

}  // namespace primgrasp::physics_detail
