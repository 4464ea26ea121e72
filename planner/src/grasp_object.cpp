#include <cmath>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <string>

#include "grasp_object_impl.hpp"

namespace primgrasp {

GraspObject::GraspObject(const Object& object, const GraspObjectRequest& request) {
  if (object.primitives.empty() && !object.mesh)
    throw InputError("GraspObject: object '" + object.name +
                     "': has neither primitives nor a mesh, nothing to collide with");
  auto impl = std::make_shared<Impl>();
  impl->object = object;
  impl->from_primitives = !object.mesh.has_value();
  impl->mesh = collision_mesh(object, request.tessellation);
  if (impl->mesh.empty())
    throw InputError("GraspObject: object '" + object.name + "': collision mesh has no triangles");
  impl->mass = primgrasp::mass_properties(object);
  impl->bounds = primgrasp::bounds(impl->mesh);

  std::vector<fcl::Vector3d> vertices(impl->mesh.vertices.begin(), impl->mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(impl->mesh.triangles.size());
  for (const Eigen::Vector3i& t : impl->mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  impl->bvh.beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  impl->bvh.addSubModel(vertices, triangles);
  impl->bvh.endModel();
  impl->bvh.computeLocalAABB();
  impl_ = std::move(impl);
}

const Object& GraspObject::object() const { return impl_->object; }
const TriangleMesh& GraspObject::mesh() const { return impl_->mesh; }
const MassProperties& GraspObject::mass_properties() const { return impl_->mass; }
const Eigen::AlignedBox3d& GraspObject::bounds() const { return impl_->bounds; }
bool GraspObject::from_primitives() const { return impl_->from_primitives; }

void GraspObject::surface_point_and_normal(const Eigen::Vector3d& p_mesh, int triangle,
                                           Eigen::Vector3d& p_surface,
                                           Eigen::Vector3d& n_surface) const {
  const Impl& m = *impl_;
  if (m.from_primitives) {
    // The primitive whose surface passes nearest to the mesh point: its analytic surface point
    // and normal are exact where the tessellation is only within the chord error.
    const Primitive* nearest = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (const Primitive& primitive : m.object.primitives) {
      const double d = std::abs(signed_distance(primitive, p_mesh));
      if (d < best) {
        best = d;
        nearest = &primitive;
      }
    }
    p_surface = closest_surface_point(*nearest, p_mesh);
    n_surface = outward_normal(*nearest, p_mesh);
    return;
  }
  p_surface = p_mesh;
  if (triangle >= 0 && triangle < static_cast<int>(m.mesh.triangles.size()))
    n_surface = face_normal(m.mesh, triangle);
  else
    n_surface = Eigen::Vector3d::UnitZ();
}

}  // namespace primgrasp
