#include "link_mesh.hpp"

#include <cmath>

namespace primgrasp {

namespace {

// Until the objects module's tessellate() lands, the hand meshes its own simple shapes: boxes
// exactly, round shapes with kSegments around (chord error 0.5 mm at the 44.5 mm palm radius).
constexpr int kSegments = 24;

void add_triangle(TriangleMesh& mesh, int a, int b, int c) { mesh.triangles.emplace_back(a, b, c); }

void add_box(TriangleMesh& mesh, const Eigen::Vector3d& size, const Eigen::Isometry3d& T) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                 (i & 4 ? 0.5 : -0.5) * size.z());
    mesh.vertices.push_back(T * corner);
  }
  // Faces as quads of corner indices, counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    add_triangle(mesh, base + q[0], base + q[1], base + q[2]);
    add_triangle(mesh, base + q[0], base + q[2], base + q[3]);
  }
}

void add_cylinder(TriangleMesh& mesh, double radius, double length, const Eigen::Isometry3d& T) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int s = 0; s < kSegments; ++s) {
    const double a = 2.0 * M_PI * s / kSegments;
    const double x = radius * std::cos(a), y = radius * std::sin(a);
    mesh.vertices.push_back(T * Eigen::Vector3d(x, y, -0.5 * length));
    mesh.vertices.push_back(T * Eigen::Vector3d(x, y, 0.5 * length));
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(T * Eigen::Vector3d(0, 0, -0.5 * length));
  const int top = bottom + 1;
  mesh.vertices.push_back(T * Eigen::Vector3d(0, 0, 0.5 * length));
  for (int s = 0; s < kSegments; ++s) {
    const int n = (s + 1) % kSegments;
    const int b0 = base + 2 * s, t0 = b0 + 1, b1 = base + 2 * n, t1 = b1 + 1;
    add_triangle(mesh, b0, b1, t1);
    add_triangle(mesh, b0, t1, t0);
    add_triangle(mesh, bottom, b1, b0);
    add_triangle(mesh, top, t0, t1);
  }
}

void add_sphere(TriangleMesh& mesh, double radius, const Eigen::Isometry3d& T) {
  const int rings = kSegments / 2;
  const int base = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(T * Eigen::Vector3d(0, 0, -radius));
  for (int r = 1; r < rings; ++r) {
    const double polar = M_PI * r / rings;
    for (int s = 0; s < kSegments; ++s) {
      const double a = 2.0 * M_PI * s / kSegments;
      mesh.vertices.push_back(T * Eigen::Vector3d(radius * std::sin(polar) * std::cos(a),
                                                  radius * std::sin(polar) * std::sin(a),
                                                  -radius * std::cos(polar)));
    }
  }
  const int north = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(T * Eigen::Vector3d(0, 0, radius));
  auto ring = [&](int r, int s) { return base + 1 + (r - 1) * kSegments + (s % kSegments); };
  for (int s = 0; s < kSegments; ++s) {
    add_triangle(mesh, base, ring(1, s + 1), ring(1, s));
    add_triangle(mesh, north, ring(rings - 1, s), ring(rings - 1, s + 1));
    for (int r = 1; r + 1 < rings; ++r) {
      add_triangle(mesh, ring(r, s), ring(r, s + 1), ring(r + 1, s + 1));
      add_triangle(mesh, ring(r, s), ring(r + 1, s + 1), ring(r + 1, s));
    }
  }
}

}  // namespace

TriangleMesh link_mesh(const std::vector<LinkShape>& shapes) {
  TriangleMesh mesh;
  for (const LinkShape& shape : shapes) {
    switch (shape.type) {
      case LinkShape::Type::Box:
        add_box(mesh, shape.box_size, shape.origin);
        break;
      case LinkShape::Type::Cylinder:
        add_cylinder(mesh, shape.radius, shape.length, shape.origin);
        break;
      case LinkShape::Type::Sphere:
        add_sphere(mesh, shape.radius, shape.origin);
        break;
      case LinkShape::Type::Capsule: {
        add_cylinder(mesh, shape.radius, shape.length, shape.origin);
        for (const double end : {-0.5, 0.5})
          add_sphere(mesh, shape.radius,
                     shape.origin * Eigen::Translation3d(0, 0, end * shape.length));
        break;
      }
    }
  }
  return mesh;
}

}  // namespace primgrasp
