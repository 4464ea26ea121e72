#include "link_mesh.hpp"

#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/tessellate.hpp>

namespace primgrasp {

TriangleMesh link_mesh(const std::vector<LinkShape>& shapes) {
  TriangleMesh mesh;
  for (const LinkShape& shape : shapes) {
    const Eigen::Vector3d center = shape.origin.translation();
    const Eigen::Vector3d axis = shape.origin.linear().col(2);  // the shape's z
    switch (shape.type) {
      case LinkShape::Type::Box:
        append(mesh, tessellate(Box{center, shape.box_size,
                                    Eigen::Quaterniond(shape.origin.linear()).normalized()}));
        break;
      case LinkShape::Type::Cylinder:
        append(mesh, tessellate(Cylinder{center, axis, shape.radius, shape.length}));
        break;
      case LinkShape::Type::Sphere:
        append(mesh, tessellate(Sphere{center, shape.radius}));
        break;
      case LinkShape::Type::Capsule:
        // Cylinder plus its two end balls: overlapping closed bodies, fine for collision
        // (the mesh is not used for mass properties).
        append(mesh, tessellate(Cylinder{center, axis, shape.radius, shape.length}));
        append(mesh, tessellate(Sphere{center - 0.5 * shape.length * axis, shape.radius}));
        append(mesh, tessellate(Sphere{center + 0.5 * shape.length * axis, shape.radius}));
        break;
    }
  }
  return mesh;
}

}  // namespace primgrasp
