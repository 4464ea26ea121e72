#include <cmath>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/trial/thesis_objects.hpp>
#include <utility>

#include "star_shaped_mesh.hpp"
#include "swept_mesh.hpp"

namespace primgrasp::trial {

namespace {

using Eigen::Vector3d;

// Coarse on purpose: the physics check decomposes a mesh body into convex pieces (HACD), whose
// cost grows faster than the triangle count (minutes for 5000 triangles on this machine).
constexpr int kSegments = 24;         // around a solid of revolution: 1.1 % of the area lost
constexpr int kStarSubdivisions = 3;  // 642 vertices, 1280 triangles: about 8 deg apart

/// The mesh moved to rest on z = 0, centred on the z axis (its bounding box's centre).
TriangleMesh standing(const TriangleMesh& mesh) {
  const Eigen::AlignedBox3d box = bounds(mesh);
  const Vector3d shift(-box.center().x(), -box.center().y(), -box.min().z());
  return transformed(mesh, Eigen::Isometry3d(Eigen::Translation3d(shift)));
}

/// Bottle: a revolved profile (z, radius): flat bottom with a 3 mm chamfer, body r 35 mm to
/// 140 mm, a quarter-ellipse shoulder to the neck r 13 mm at 180 mm, neck to 200 mm, a screw
/// cap r 15 mm to 220 mm.
TriangleMesh bottle() {
  std::vector<EllipseStation> s = {{0.0, 0, 0}, {0.0, 0.032, 0.032}, {0.003, 0.035, 0.035}};
  for (int k = 0; k <= 8; ++k) {
    const double phi = M_PI / 2 * k / 8;
    const double r = 0.013 + 0.022 * std::cos(phi);
    s.push_back({0.14 + 0.04 * std::sin(phi), r, r});
  }
  for (const auto& [z, r] : std::vector<std::pair<double, double>>{
           {0.20, 0.013}, {0.20, 0.015}, {0.22, 0.015}, {0.22, 0.0}})
    s.push_back({z, r, r});
  return sweep_ellipses(s, Vector3d::Zero(), Vector3d::UnitZ(), Vector3d::UnitX(), kSegments);
}

/// An ellipsoid with semi-axes `semi` along the columns of `R`, centred at `c`.
struct Ellipsoid {
  Vector3d c;
  Vector3d semi;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();

  /// t > 0 where the ray o + t d (o inside) leaves it.
  double exit(const Vector3d& o, const Vector3d& d) const {
    const Vector3d p = (R.transpose() * (o - c)).cwiseQuotient(semi);
    const Vector3d q = (R.transpose() * d).cwiseQuotient(semi);
    const double a = q.squaredNorm(), b = p.dot(q), c0 = p.squaredNorm() - 1.0;
    return (-b + std::sqrt(b * b - a * c0)) / a;
  }
};

/// A limb from just behind `from` to `tip`, `thickness` semi-axis across.
Ellipsoid limb(const Vector3d& from, const Vector3d& tip, double thickness) {
  const Vector3d axis = (tip - from).normalized();
  const Vector3d start = from - 0.01 * axis;  // s strictly inside, so the union stays star-shaped
  Eigen::Matrix3d R;
  R.col(0) = axis;
  R.col(1) = axis.cross(Vector3d::UnitZ()).normalized();
  if (!R.col(1).allFinite() || R.col(1).norm() < 0.5)
    R.col(1) = axis.cross(Vector3d::UnitX()).normalized();
  R.col(2) = axis.cross(R.col(1));
  return {0.5 * (start + tip), Vector3d(0.5 * (tip - start).norm(), thickness, thickness), R};
}

/// Cuddly toy: a sitting teddy, the union of a body ellipsoid, a head, two ears, two arms and
/// two legs, every one of which contains the point s at the neck: so the union is star-shaped
/// about s and its surface is one radius per direction (the farthest exit of the ray).
TriangleMesh cuddly_toy() {
  const Vector3d s(0, 0, 0.12);
  std::vector<Ellipsoid> parts = {{Vector3d(0, 0, 0.065), Vector3d(0.05, 0.055, 0.065)},
                                  {Vector3d(0.005, 0, 0.16), Vector3d(0.045, 0.045, 0.042)}};
  for (const double side : {-1.0, 1.0}) {
    parts.push_back(limb(s, Vector3d(0, side * 0.04, 0.205), 0.016));      // ear
    parts.push_back(limb(s, Vector3d(0.035, side * 0.075, 0.055), 0.02));  // arm
    parts.push_back(limb(s, Vector3d(0.075, side * 0.04, 0.018), 0.024));  // leg
  }
  const RadialFunction radius = [&](const Vector3d& d) {
    double r = 0.0;
    for (const Ellipsoid& e : parts) r = std::max(r, e.exit(s, d));
    return r;
  };
  return standing(star_shaped_mesh(radius, s, kStarSubdivisions));
}

/// Massage ball: a sphere r 35 mm with 32 round bumps 3 mm high, 16 deg in angular radius,
/// centred on the vertices and face centres of an icosahedron (37 to 42 deg apart: no overlap).
TriangleMesh massage_ball() {
  const TriangleMesh ico = icosphere(0);
  std::vector<Vector3d> bumps = ico.vertices;
  for (const Eigen::Vector3i& t : ico.triangles)
    bumps.push_back((ico.vertices[t[0]] + ico.vertices[t[1]] + ico.vertices[t[2]]).normalized());
  const double cos_alpha = std::cos(16.0 * M_PI / 180.0);
  const RadialFunction radius = [&](const Vector3d& d) {
    double r = 0.035;
    for (const Vector3d& b : bumps) {
      const double w = (d.dot(b) - cos_alpha) / (1.0 - cos_alpha);
      if (w > 0.0) r += 0.003 * w * w * (3.0 - 2.0 * w);  // smoothstep: no crease at the rim
    }
    return r;
  };
  return standing(star_shaped_mesh(radius, Vector3d::Zero(), kStarSubdivisions));
}

/// Wooden pentagon: a pentagonal prism standing on a face, circumradius 40 mm, height 150 mm.
TriangleMesh wooden_pentagon() {
  auto pentagon = [](double z) {
    Ring ring;
    for (int k = 0; k < 5; ++k) {
      const double t = M_PI / 2 + 2 * M_PI * k / 5;
      ring.emplace_back(0.04 * std::cos(t), 0.04 * std::sin(t), z);
    }
    return ring;
  };
  return standing(
      sweep_rings({{Vector3d(0, 0, 0)}, pentagon(0.0), pentagon(0.15), {Vector3d(0, 0, 0.15)}}));
}

/// Spectacle case: a capsule of elliptic cross-section lying flat along x: 160 mm long,
/// 60 mm wide, 36 mm high (semi-axes 30 and 18 mm), its ends half-ellipsoids 25 mm long.
/// Its top is flatter than a circle of its height: a cylinder fitted to the visible top has
/// the top's radius of curvature, 30^2 / 18 = 50 mm, and its axis 14 mm below the table.
TriangleMesh spectacle_case() {
  const double a = 0.03, b = 0.018, end = 0.025, half_middle = 0.08 - end;
  std::vector<EllipseStation> s;
  constexpr int kEndStations = 6;
  for (int k = 0; k <= kEndStations; ++k) {
    const double theta = M_PI / 2 * k / kEndStations;
    const double f = std::sin(theta);
    s.push_back({-half_middle - end * std::cos(theta), a * f, b * f, b});
  }
  for (int k = kEndStations; k >= 0; --k) {
    const double theta = M_PI / 2 * k / kEndStations;
    const double f = std::sin(theta);
    s.push_back({half_middle + end * std::cos(theta), a * f, b * f, b});
  }
  return sweep_ellipses(s, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), kSegments);
}

/// Sponge: a box 90 x 60 x 40 mm with its edges and corners rounded to 8 mm (the Minkowski sum
/// of a box 74 x 44 x 24 mm and a ball r 8 mm), convex, so star-shaped about its centre.
TriangleMesh sponge() {
  const Vector3d core(0.037, 0.022, 0.012);
  const double r = 0.008;
  const Vector3d center(0, 0, 0.02);
  auto inside = [&](const Vector3d& p) {
    return ((p - center).cwiseAbs() - core).cwiseMax(0.0).norm() <= r;
  };
  const RadialFunction radius = [&](const Vector3d& d) {
    return ray_exit_by_bisection(inside, center, d, 0.1);
  };
  return standing(star_shaped_mesh(radius, center, kStarSubdivisions));
}

/// Creme tube lying along x, flattened towards its crimped end: a screw cap r 12 mm, 15 mm
/// long, a shoulder to the round body r 20 mm, which flattens (smoothstep) to an elliptic
/// section 56 x 4 mm at 150 mm and a crimp seam 56 x 3 mm to 160 mm. Each section's bottom
/// rests on z = 0 (the tube lies on its flat side); the cap stays on the body's axis.
TriangleMesh creme_tube() {
  const double body = 0.02;
  std::vector<EllipseStation> s = {{0.0, 0, 0, body},
                                   {0.0, 0.012, 0.012, body},
                                   {0.015, 0.012, 0.012, body},
                                   {0.015, 0.016, 0.016, body},
                                   {0.022, body, body, body}};
  constexpr int kBodyStations = 8;
  for (int k = 1; k <= kBodyStations; ++k) {
    const double u = static_cast<double>(k) / kBodyStations;
    const double f = u * u * (3.0 - 2.0 * u);
    const double half_width = body + f * (0.028 - body), half_height = body + f * (0.002 - body);
    s.push_back({0.022 + u * (0.15 - 0.022), half_width, half_height, half_height});
  }
  s.push_back({0.16, 0.028, 0.0015, 0.0015});
  s.push_back({0.16, 0.0, 0.0, 0.0015});
  return standing(
      sweep_ellipses(s, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), kSegments));
}

ThesisObject primitive_object(const std::string& name, Primitive primitive, double mass,
                              Material material, const std::string& shape) {
  Object object;
  object.name = name;
  object.primitives = {std::move(primitive)};
  object.mass = mass;
  object.material = material;
  return {object, shape};
}

ThesisObject mesh_object(const std::string& name, TriangleMesh mesh, double mass, Material material,
                         const std::string& shape) {
  Object object;
  object.name = name;
  MeshBody body;
  body.file = name + ".ply";
  body.mesh = std::move(mesh);
  object.mesh = std::move(body);
  object.mass = mass;
  object.material = material;
  return {object, shape};
}

}  // namespace

std::vector<ThesisObject> thesis_objects() {
  Box box;
  box.center = Vector3d(0, 0, 0.05);
  box.size = Vector3d(0.06, 0.08, 0.10);
  return {
      primitive_object("soccer_ball", Sphere{Vector3d(0, 0, 0.11), 0.11}, 0.43, Material::Rubber,
                       "sphere"),
      mesh_object("bottle", bottle(), 0.4, Material::Plastic,
                  "revolved profile: body, shoulder, neck, cap"),
      primitive_object("box", box, 0.15, Material::Wood, "box, standing"),
      mesh_object("cuddly_toy", cuddly_toy(), 0.25, Material::Rubber,
                  "union of 8 ellipsoids (body, head, ears, arms, legs)"),
      mesh_object("massage_ball", massage_ball(), 0.05, Material::Rubber, "sphere with 42 bumps"),
      mesh_object("wooden_pentagon", wooden_pentagon(), 0.3, Material::Wood,
                  "pentagonal prism, standing"),
      mesh_object("spectacle_case", spectacle_case(), 0.08, Material::Plastic,
                  "capsule of elliptic section, lying"),
      mesh_object("sponge", sponge(), 0.01, Material::Rubber, "rounded box"),
      mesh_object("creme_tube", creme_tube(), 0.08, Material::Plastic,
                  "tube flattened to a crimp, lying"),
  };
}

Scene thesis_objects_scene() {
  Scene scene;
  scene.frame = "table";
  scene.table = Table{};
  const std::vector<ThesisObject> objects = thesis_objects();
  const double first = -0.5 * kThesisObjectSpacing * static_cast<double>(objects.size() - 1);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Eigen::Isometry3d place(
        Eigen::Translation3d(0.0, first + kThesisObjectSpacing * static_cast<double>(i), 0.0));
    Object object = objects[i].object;
    for (Primitive& p : object.primitives) p = transformed(p, place);
    if (object.mesh) {
      object.mesh->pose = place;
      object.mesh->mesh = transformed(object.mesh->mesh, place);
    }
    scene.objects.push_back(std::move(object));
  }
  return scene;
}

void write_thesis_objects(const std::filesystem::path& dir) {
  for (const ThesisObject& t : thesis_objects())
    if (t.object.mesh) save_mesh(t.object.mesh->mesh, dir / t.object.mesh->file, "plyb");
  save_scene(thesis_objects_scene(), dir / "thesis_objects.json");
}

}  // namespace primgrasp::trial
