#include "ray_scene.hpp"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/object.hpp>

namespace primgrasp::camera_detail {

struct RayScene::Body {
  int label = kHitNone;
  /// The primitives to refine hits onto (the body is their union); nullptr for a mesh body or
  /// the table, whose triangles are the surface.
  const Object* primitive_body = nullptr;
  TriangleMesh mesh;  // scene frame, double: Bullet reads it in place (PHY_DOUBLE)
  std::unique_ptr<btTriangleIndexVertexArray> arrays;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  std::unique_ptr<btCollisionObject> object;
};

namespace {

TriangleMesh table_top_mesh(const Table& table, const TableTopRequest& request,
                            const Eigen::Vector3d& objects_center) {
  const Eigen::Vector3d n = table.normal.normalized();
  const double d = table.offset / table.normal.norm();
  const Eigen::Vector3d wanted = request.center.value_or(objects_center);
  const Eigen::Vector3d center = wanted - (n.dot(wanted) + d) * n;  // on the plane
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n.x() * n;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - n.y() * n;
  x.normalize();
  const Eigen::Vector3d y = n.cross(x);
  TriangleMesh box;
  for (int k = 0; k < 8; ++k) {
    const double sx = (k & 1) ? 0.5 : -0.5, sy = (k & 2) ? 0.5 : -0.5;
    const double sz = (k & 4) ? 0.0 : -1.0;  // top face in the plane, the slab below it
    box.vertices.push_back(center + sx * request.length * x + sy * request.width * y +
                           sz * request.thickness * n);
  }
  // Outward, counter-clockwise: bottom, top, and the four sides.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    box.triangles.emplace_back(f[0], f[1], f[2]);
    box.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return box;
}

/// Collects every triangle the ray crosses (fraction along the ray, triangle index).
struct AllTriangleHits : btCollisionWorld::RayResultCallback {
  explicit AllTriangleHits(std::vector<std::pair<float, int>>& hits) : hits(hits) {}
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& result, bool) override {
    hits.emplace_back(static_cast<float>(result.m_hitFraction),
                      result.m_localShapeInfo ? result.m_localShapeInfo->m_triangleIndex : -1);
    return m_closestHitFraction;  // 1: do not cut the ray short, we want all crossings
  }
  std::vector<std::pair<float, int>>& hits;
};

/// Exact (double) distance along the ray to triangle t, nullopt when the ray misses it:
/// Bullet found the triangle in single precision and with a slack at its edges (so that no
/// ray slips between neighbours); this removes the rounding and the slack.
std::optional<double> triangle_distance(const TriangleMesh& mesh, int t,
                                        const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& direction) {
  const Eigen::Vector3i& tri = mesh.triangles[t];
  const Eigen::Vector3d& a = mesh.vertices[tri[0]];
  const Eigen::Vector3d& b = mesh.vertices[tri[1]];
  const Eigen::Vector3d& c = mesh.vertices[tri[2]];
  const Eigen::Vector3d normal = (b - a).cross(c - a);
  const double along = normal.dot(direction);
  if (along == 0) return std::nullopt;
  const double distance = normal.dot(a - origin) / along;
  const Eigen::Vector3d p = origin + distance * direction;
  // Inside when p is on the inner side of all three edges (relative slack 1e-12).
  const double slack = -1e-12 * normal.squaredNorm();
  if ((b - a).cross(p - a).dot(normal) < slack || (c - b).cross(p - b).dot(normal) < slack ||
      (a - c).cross(p - c).dot(normal) < slack)
    return std::nullopt;
  return distance;
}

/// The first root of the body's signed distance along the ray near the mesh hit t_mesh:
/// the analytic surface of the union of primitives. Sphere tracing (the signed distance is
/// exact outside the body, so a step of f never crosses the surface) with secant steps to
/// converge fast, and Illinois regula falsi once a root is bracketed. nullopt when the ray
/// passes the analytic surface (a grazing ray that only met the tessellation).
std::optional<double> refine_onto_primitives(const Object& object, const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& direction, double t_mesh) {
  // Far more than the tessellation's chord error, so the true surface lies within reach.
  constexpr double kReach = 0.01;
  constexpr double kOnSurface = 1e-11;  // m
  auto f = [&](double t) { return signed_distance(object, origin + t * direction); };
  double t = std::max(0.0, t_mesh - kReach);
  double ft = f(t);
  if (ft <= 0) {  // started inside: go back to the camera, which is outside every object
    t = 0;
    ft = f(t);
    if (ft <= 0) return std::nullopt;
  }
  auto illinois = [&](double a, double fa, double b, double fb) {
    for (int i = 0; i < 80; ++i) {
      const double c = b - fb * (b - a) / (fb - fa);
      const double fc = f(c);
      if (std::abs(fc) < kOnSurface || std::abs(b - a) < 1e-13) return c;
      if ((fc < 0) != (fb < 0)) {
        a = b;
        fa = fb;
      } else {
        fa /= 2;
      }
      b = c;
      fb = fc;
    }
    return b;
  };
  double t_prev = t, f_prev = ft;
  bool have_prev = false;
  for (int i = 0; i < 200; ++i) {
    if (ft < kOnSurface) return t;
    if (t > t_mesh + kReach) return std::nullopt;
    const double safe = t + ft;
    if (have_prev && f_prev > ft) {
      const double secant = t + ft * (t - t_prev) / (f_prev - ft);
      if (secant > safe) {
        const double fs = f(secant);
        if (fs < 0) return illinois(t, ft, secant, fs);
        t_prev = t;
        f_prev = ft;
        t = secant;
        ft = fs;
        continue;
      }
    }
    t_prev = t;
    f_prev = ft;
    t = safe;
    ft = f(t);
    have_prev = true;
  }
  return ft < 1e-8 ? std::optional<double>(t) : std::nullopt;
}

}  // namespace

RayScene::RayScene(const Scene& scene, const RenderRequest& request) {
  Eigen::AlignedBox3d objects_box;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    auto body = std::make_unique<Body>();
    body->label = static_cast<int>(i);
    const Object& object = scene.objects[i];
    body->mesh = collision_mesh(object, request.tessellation);
    if (!object.mesh && !object.primitives.empty()) body->primitive_body = &object;
    if (body->mesh.empty()) continue;
    objects_box.extend(bounds(body->mesh));
    bodies_.push_back(std::move(body));
  }
  if (scene.table) {
    const Eigen::Vector3d center =
        objects_box.isEmpty() ? Eigen::Vector3d(-scene.table->offset * scene.table->normal /
                                                scene.table->normal.squaredNorm())
                              : Eigen::Vector3d(objects_box.center());
    auto body = std::make_unique<Body>();
    body->label = kHitTable;
    body->mesh = table_top_mesh(*scene.table, request.table, center);
    bodies_.push_back(std::move(body));
  }
  for (auto& body : bodies_) {
    btIndexedMesh part;
    part.m_numTriangles = static_cast<int>(body->mesh.triangles.size());
    part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(body->mesh.triangles.data());
    part.m_triangleIndexStride = sizeof(Eigen::Vector3i);
    part.m_numVertices = static_cast<int>(body->mesh.vertices.size());
    part.m_vertexBase = reinterpret_cast<const unsigned char*>(body->mesh.vertices.data());
    part.m_vertexStride = sizeof(Eigen::Vector3d);
    part.m_indexType = PHY_INTEGER;
    part.m_vertexType = PHY_DOUBLE;
    body->arrays = std::make_unique<btTriangleIndexVertexArray>();
    body->arrays->addIndexedMesh(part, PHY_INTEGER);
    body->shape = std::make_unique<btBvhTriangleMeshShape>(body->arrays.get(), true, true);
    body->object = std::make_unique<btCollisionObject>();
    body->object->setCollisionShape(body->shape.get());
  }
}

RayScene::~RayScene() = default;

std::optional<RayHit> RayScene::cast(const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& direction, double t_max,
                                     std::vector<std::pair<float, int>>& scratch) const {
  const Eigen::Vector3d end = origin + t_max * direction;
  btTransform from, to;
  from.setIdentity();
  to.setIdentity();
  from.setOrigin(btVector3(origin.x(), origin.y(), origin.z()));
  to.setOrigin(btVector3(end.x(), end.y(), end.z()));
  std::optional<RayHit> best;
  for (const auto& body : bodies_) {
    scratch.clear();
    AllTriangleHits hits(scratch);
    btCollisionWorld::rayTestSingle(from, to, body->object.get(), body->shape.get(),
                                    body->object->getWorldTransform(), hits);
    if (scratch.empty()) continue;
    std::sort(scratch.begin(), scratch.end());
    for (const auto& [fraction, triangle] : scratch) {
      const double t_bullet = double(fraction) * t_max;
      if (best && t_bullet > best->t + 0.02) break;  // behind what we have already
      std::optional<double> t = triangle >= 0
                                    ? triangle_distance(body->mesh, triangle, origin, direction)
                                    : std::optional<double>(t_bullet);
      if (body->primitive_body) {
        // The tessellation only brought the ray near the analytic surface.
        t = refine_onto_primitives(*body->primitive_body, origin, direction, t ? *t : t_bullet);
      }
      if (!t || *t <= 0) continue;  // grazed the tessellation only: look further
      if (!best || *t < best->t) best = RayHit{*t, body->label};
      break;
    }
  }
  return best;
}

}  // namespace primgrasp::camera_detail
