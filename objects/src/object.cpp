#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/tessellate.hpp>

namespace primgrasp {
namespace {

// The body a primitive stands for: itself, or the slab of a plane patch.
Primitive body_of(const Primitive& p) {
  if (const auto* plane = std::get_if<PlanePatch>(&p)) return plane_patch_slab(*plane);
  return p;
}

struct Moments {
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // integral of x over the solid
};

// The part counted more than once when the primitives' volumes are summed: the integral of
// (n(x) - 1)+ with n(x) the number of bodies containing x. Only cells where two bodies' bounds
// meet can hold any. Each cell's share of a body is its signed distance ramped over one cell
// width, which makes the sum accurate to second order in the cell size.
Moments overlap_excess(const std::vector<Primitive>& bodies) {
  std::vector<Eigen::AlignedBox3d> bounds;
  for (const Primitive& b : bodies) bounds.push_back(bounding_box(b));
  Eigen::AlignedBox3d region;  // empty
  for (size_t i = 0; i < bodies.size(); ++i)
    for (size_t j = i + 1; j < bodies.size(); ++j) {
      const Eigen::AlignedBox3d both = bounds[i].intersection(bounds[j]);
      if (!both.isEmpty()) region.extend(both);
    }
  Moments excess;
  if (region.isEmpty()) return excess;
  const Eigen::Vector3d size = region.sizes();
  // About 80 cells along the longest side and at least 16 across the thinnest, at most ~2M.
  double h = std::min(size.maxCoeff() / 80.0, std::max(size.minCoeff(), 1e-6) / 16.0);
  auto cells = [&](double cell) {
    return ((size / cell).array().ceil().max(1.0)).cast<long>().eval();
  };
  while (cells(h).prod() > 2000000) h *= 1.25;
  const Eigen::Array<long, 3, 1> n = cells(h);
  const double cell_volume = h * h * h;
  for (long i = 0; i < n[0]; ++i)
    for (long j = 0; j < n[1]; ++j)
      for (long k = 0; k < n[2]; ++k) {
        const Eigen::Vector3d x = region.min() + h * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        double sum = 0.0, largest = 0.0;
        for (size_t b = 0; b < bodies.size(); ++b) {
          if (bounds[b].exteriorDistance(x) > h) continue;
          const double share = std::clamp(0.5 - signed_distance(bodies[b], x) / h, 0.0, 1.0);
          sum += share;
          largest = std::max(largest, share);
        }
        const double extra = sum - largest;
        if (extra <= 0.0) continue;
        excess.volume += extra * cell_volume;
        excess.first += extra * cell_volume * x;
      }
  return excess;
}

}  // namespace

MassProperties mass_properties_of_open_mesh(const TriangleMesh& mesh) {
  if (mesh.empty()) throw InputError("mass properties: the mesh has no triangles");
  double area = 0.0;
  Eigen::Vector3d area_centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]],
                          &c = mesh.vertices[t[2]];
    const double ta = 0.5 * (b - a).cross(c - a).norm();
    area += ta;
    area_centroid += ta * (a + b + c) / 3.0;
  }
  area_centroid = area > 0.0 ? Eigen::Vector3d(area_centroid / area) : mesh.vertices.front();
  double six_volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - area_centroid;
    const Eigen::Vector3d b = mesh.vertices[t[1]] - area_centroid;
    const Eigen::Vector3d c = mesh.vertices[t[2]] - area_centroid;
    const double six_v = a.dot(b.cross(c));
    six_volume += six_v;
    moment += six_v * (a + b + c);
  }
  MassProperties mp;
  mp.volume = std::abs(six_volume) / 6.0;
  // A flat or nearly flat patch sweeps (almost) no volume: its area centroid is the best guess.
  const double scale = bounds(mesh).sizes().maxCoeff();
  mp.center_of_mass = std::abs(six_volume) > 1e-12 * std::pow(scale, 3)
                          ? Eigen::Vector3d(area_centroid + moment / (4.0 * six_volume))
                          : area_centroid;
  for (const Eigen::Vector3d& v : mesh.vertices)
    mp.max_radius = std::max(mp.max_radius, (v - mp.center_of_mass).norm());
  return mp;
}

TriangleMesh collision_mesh(const Object& object, const TessellationRequest& request) {
  if (object.mesh) return object.mesh->mesh;
  TriangleMesh mesh;
  for (const Primitive& p : object.primitives) append(mesh, tessellate(p, request));
  return mesh;
}

MassProperties mass_properties(const Object& object) {
  MassProperties mp;
  if (object.mesh) {
    const TriangleMesh& mesh = object.mesh->mesh;
    if (mesh.empty())
      throw InputError("object \"" + object.name + "\": its mesh " + object.mesh->file.string() +
                       " has no triangles");
    mp = is_closed(mesh) && signed_volume(mesh) > 0.0 ? mass_properties(mesh)
                                                      : mass_properties_of_open_mesh(mesh);
    if (object.center_of_mass) {
      mp.center_of_mass = *object.center_of_mass;
      mp.max_radius = 0.0;
      for (const Eigen::Vector3d& v : mesh.vertices)
        mp.max_radius = std::max(mp.max_radius, (v - mp.center_of_mass).norm());
    }
    return mp;
  }
  if (object.primitives.empty())
    throw InputError("object \"" + object.name + "\": has neither primitives nor a mesh");
  std::vector<Primitive> bodies;
  Moments total;
  for (const Primitive& p : object.primitives) {
    bodies.push_back(body_of(p));
    const double v = volume(bodies.back());
    total.volume += v;
    total.first += v * centroid(bodies.back());
  }
  const Moments excess = overlap_excess(bodies);
  mp.volume = total.volume - excess.volume;
  mp.center_of_mass = (total.first - excess.first) / mp.volume;
  if (object.center_of_mass) mp.center_of_mass = *object.center_of_mass;
  // The farthest point of a union is the farthest point of one of its members.
  for (const Primitive& b : bodies)
    mp.max_radius = std::max(mp.max_radius, max_distance_to_surface(b, mp.center_of_mass));
  return mp;
}

double signed_distance(const Object& object, const Eigen::Vector3d& p) {
  if (object.mesh) return signed_distance(object.mesh->mesh, p);
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& prim : object.primitives) best = std::min(best, signed_distance(prim, p));
  return best;
}

}  // namespace primgrasp
