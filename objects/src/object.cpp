#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <primgrasp/objects/coaxial_union.hpp>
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
// (n(x) - 1)+ with n(x) the number of bodies containing x, over the region where two bodies'
// bounds meet. Cubes are subdivided only where a body's surface may pass through them (every
// signed distance is exact, so 1-Lipschitz: a cube of circumradius r whose centre is farther
// than r from a surface lies wholly on one side). At the finest cubes each body's share is its
// signed distance ramped over one cube width, which makes the sum accurate to second order.
class OverlapIntegrator {
 public:
  OverlapIntegrator(const std::vector<Primitive>& bodies, double leaf)
      : bodies_(bodies), leaf_(leaf), distances_(bodies.size()) {}

  void integrate(const Eigen::Vector3d& centre, double size, Moments& out) {
    const double reach = 0.5 * size * std::sqrt(3.0) + 0.5 * leaf_;
    int inside = 0, undecided = 0;
    for (size_t b = 0; b < bodies_.size(); ++b) {
      const double d = signed_distance(bodies_[b], centre);
      distances_[b] = d;
      if (d < -reach)
        ++inside;
      else if (d <= reach)
        ++undecided;
    }
    if (inside + undecided < 2) return;
    const double cube = size * size * size;
    if (undecided == 0) {
      out.volume += (inside - 1) * cube;
      out.first += (inside - 1) * cube * centre;
      return;
    }
    if (size <= leaf_ * 1.000001) {
      double sum = 0.0, largest = 0.0;
      for (size_t b = 0; b < bodies_.size(); ++b) {
        const double share = std::clamp(0.5 - distances_[b] / leaf_, 0.0, 1.0);
        sum += share;
        largest = std::max(largest, share);
      }
      out.volume += (sum - largest) * cube;
      out.first += (sum - largest) * cube * centre;
      return;
    }
    const double q = 0.25 * size;
    for (int i = 0; i < 8; ++i)
      integrate(centre + q * Eigen::Vector3d((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1),
                0.5 * size, out);
  }

 private:
  const std::vector<Primitive>& bodies_;
  double leaf_;
  std::vector<double> distances_;  // scratch, overwritten at every cube
};

Moments overlap_excess(const std::vector<Primitive>& bodies) {
  Eigen::AlignedBox3d region;  // empty
  std::vector<Eigen::AlignedBox3d> bounds;
  for (const Primitive& b : bodies) bounds.push_back(bounding_box(b));
  for (size_t i = 0; i < bodies.size(); ++i)
    for (size_t j = i + 1; j < bodies.size(); ++j) {
      const Eigen::AlignedBox3d both = bounds[i].intersection(bounds[j]);
      // Bounds that only touch (e.g. two parts meeting at a face) hold no overlap volume.
      if (!both.isEmpty() && both.sizes().minCoeff() > 1e-9) region.extend(both);
    }
  Moments excess;
  if (region.isEmpty()) return excess;
  const Eigen::Vector3d size = region.sizes();
  // Finest cubes: 1/128 of the longest side, and at least 16 across the thinnest.
  const double leaf = std::min(size.maxCoeff() / 128.0, size.minCoeff() / 16.0);
  const double top = leaf * 16.0;  // top cubes of 16^3 leaves, refined only near surfaces
  const Eigen::Array3i n = (size.array() / top).ceil().max(1.0).cast<int>();
  OverlapIntegrator integrator(bodies, leaf);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k)
        integrator.integrate(region.min() + top * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5), top,
                             excess);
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

namespace {

std::array<Eigen::Vector3d, 8> corners_of(const Box& b) {
  const Eigen::Matrix3d R = b.orientation.normalized().toRotationMatrix();
  std::array<Eigen::Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    corners[i] = b.center + R * s.cwiseProduct(b.size);
  }
  return corners;
}

// True when the body `inner` lies wholly inside the body `outer` (both convex; plane patches
// already as their slabs), decided exactly where that is cheap and false where it is not
// (a cylinder or cone inside a cylinder or cone: the coaxial path covers the common case).
// `slack` (m) absorbs rounding, e.g. two identical bodies.
bool contains(const Primitive& outer, const Primitive& inner, double slack) {
  // A ball is inside a convex body when its centre is at least its radius deep.
  if (const auto* s = std::get_if<Sphere>(&inner))
    return signed_distance(outer, s->center) <= slack - s->radius;
  // A convex body is inside a convex body when its extreme points are: a box's corners.
  if (const auto* b = std::get_if<Box>(&inner)) {
    for (const Eigen::Vector3d& c : corners_of(*b))
      if (signed_distance(outer, c) > slack) return false;
    return true;
  }
  // Inside a ball: the farthest point from its centre is no farther than its radius.
  if (const auto* s = std::get_if<Sphere>(&outer))
    return max_distance_to_surface(inner, s->center) <= s->radius + slack;
  // Inside a box: the inner body's tight bounds in the box frame lie within the box.
  if (const auto* b = std::get_if<Box>(&outer)) {
    Eigen::Isometry3d T_box_object = Eigen::Isometry3d::Identity();
    T_box_object.linear() = b->orientation.normalized().toRotationMatrix().transpose();
    T_box_object.translation() = -(T_box_object.linear() * b->center);
    const Eigen::AlignedBox3d in_box = bounding_box(transformed(inner, T_box_object));
    const Eigen::Vector3d h = 0.5 * b->size + Eigen::Vector3d::Constant(slack);
    return (in_box.min().array() >= -h.array()).all() && (in_box.max().array() <= h.array()).all();
  }
  return false;
}

// The bodies less those inside another one (of two identical bodies, one is kept).
std::vector<Primitive> without_contained(const std::vector<Primitive>& bodies) {
  Eigen::AlignedBox3d extent;
  for (const Primitive& b : bodies) extent.extend(bounding_box(b));
  const double slack = 1e-12 * extent.diagonal().norm();
  std::vector<bool> dropped(bodies.size(), false);
  for (size_t i = 0; i < bodies.size(); ++i)
    for (size_t j = 0; j < bodies.size() && !dropped[i]; ++j)
      if (j != i && !dropped[j] && contains(bodies[j], bodies[i], slack)) dropped[i] = true;
  std::vector<Primitive> kept;
  for (size_t i = 0; i < bodies.size(); ++i)
    if (!dropped[i]) kept.push_back(bodies[i]);
  return kept;
}

// Volume and first moment of the union of bodies: the analytic sums less the overlap excess.
Moments integrated_union(const std::vector<Primitive>& bodies) {
  Moments total;
  for (const Primitive& b : bodies) {
    const double v = volume(b);
    total.volume += v;
    total.first += v * centroid(b);
  }
  const Moments excess = overlap_excess(bodies);
  total.volume -= excess.volume;
  total.first -= excess.first;
  return total;
}

enum class UnionMethod { Fastest, OverlapIntegration };

MassProperties mass_properties_of(const Object& object, UnionMethod method) {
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
  for (const Primitive& p : object.primitives) bodies.push_back(body_of(p));
  Moments total;
  if (method == UnionMethod::OverlapIntegration) {
    total = integrated_union(bodies);
  } else {
    // Exact where possible: drop what lies inside another body, then one body is its own
    // analytic self and a coaxial union of solids of revolution a 1-D integral; only the rest
    // (boxes, tilted axes) goes to the overlap integrator.
    const std::vector<Primitive> kept = without_contained(bodies);
    if (kept.size() == 1) {
      total.volume = volume(kept.front());
      total.first = total.volume * centroid(kept.front());
    } else if (const std::optional<SolidMoments> coaxial = coaxial_union_moments(kept)) {
      total.volume = coaxial->volume;
      total.first = coaxial->volume * coaxial->centroid;
    } else {
      total = integrated_union(kept);
    }
  }
  mp.volume = total.volume;
  mp.center_of_mass = total.first / mp.volume;
  if (object.center_of_mass) mp.center_of_mass = *object.center_of_mass;
  // The farthest point of a union is the farthest point of one of its members.
  for (const Primitive& b : bodies)
    mp.max_radius = std::max(mp.max_radius, max_distance_to_surface(b, mp.center_of_mass));
  return mp;
}

}  // namespace

MassProperties mass_properties(const Object& object) {
  return mass_properties_of(object, UnionMethod::Fastest);
}

MassProperties mass_properties_by_overlap_integration(const Object& object) {
  return mass_properties_of(object, UnionMethod::OverlapIntegration);
}

double signed_distance(const Object& object, const Eigen::Vector3d& p) {
  if (object.mesh) return signed_distance(object.mesh->mesh, p);
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& prim : object.primitives) best = std::min(best, signed_distance(prim, p));
  return best;
}

}  // namespace primgrasp
