#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cone.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <cmath>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <string>

#include "grasp_object_impl.hpp"
#include "mesh_tree_cache.hpp"

namespace primgrasp {

namespace {

/// A convex tessellation (a cone frustum's) as an FCL convex polytope: one GJK query against
/// its vertices instead of a descent through a triangle hierarchy with a GJK per triangle
/// (the same surface, 5-10x cheaper per distance query).
std::shared_ptr<fcl::Convexd> make_convex(const TriangleMesh& mesh) {
  auto vertices =
      std::make_shared<std::vector<fcl::Vector3d>>(mesh.vertices.begin(), mesh.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(mesh.triangles.size()), faces);
}

/// A frame whose z is `axis` (unit), at `origin`.
Eigen::Isometry3d frame_along(const Eigen::Vector3d& axis, const Eigen::Vector3d& origin) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  T.translation() = origin;
  return T;
}

/// The FCL shape of a primitive (geometry frame in the object frame); a frustum, which FCL has
/// no shape for, as the convex polytope of its tessellation. The bounds: a ball's and a box's
/// (a slab's) analytic ones, which tessellating a ball would cost more than a tenth of a plan
/// to match; a cylinder's and a cone's those of its tessellation (a few dozen vertices, cheap),
/// as before: they feed the distance lower bounds, and with them the closing steps, so other
/// bounds would move the ranked grasps (by 1e-3 in epsilon on the can), not make them better.
GraspObject::Impl::Piece piece_of(const Primitive& primitive, const TessellationRequest& tess) {
  GraspObject::Impl::Piece piece;
  if (const auto* s = std::get_if<Sphere>(&primitive)) {
    piece.geometry = std::make_shared<fcl::Sphered>(s->radius);
    piece.pose.translation() = s->center;
  } else if (const auto* c = std::get_if<Cylinder>(&primitive)) {
    piece.geometry = std::make_shared<fcl::Cylinderd>(c->radius, c->height);
    piece.pose = frame_along(c->axis, c->center);
  } else if (const auto* b = std::get_if<Box>(&primitive)) {
    piece.geometry = std::make_shared<fcl::Boxd>(b->size);
    piece.pose.linear() = b->orientation.normalized().toRotationMatrix();
    piece.pose.translation() = b->center;
  } else if (const auto* p = std::get_if<PlanePatch>(&primitive)) {
    // The slab behind the face (kPlanePatchThickness), as tessellate() makes it.
    piece.geometry = std::make_shared<fcl::Boxd>(p->width, p->height, kPlanePatchThickness);
    piece.pose.linear().col(0) = p->x_axis;
    piece.pose.linear().col(1) = p->normal.cross(p->x_axis);
    piece.pose.linear().col(2) = p->normal;
    piece.pose.translation() = p->center - 0.5 * kPlanePatchThickness * p->normal;
  } else if (const auto* k = std::get_if<Cone>(&primitive); k && k->offset == 0.0) {
    // FCL's cone: apex at +lz/2 on its z, base at -lz/2; ours points from the apex inwards.
    piece.geometry = std::make_shared<fcl::Coned>(std::tan(k->half_angle) * k->height, k->height);
    piece.pose = frame_along(-k->axis, k->apex + 0.5 * k->height * k->axis);
  } else if (std::holds_alternative<Cone>(primitive)) {
    const TriangleMesh mesh = tessellate(primitive, tess);
    piece.geometry = make_convex(mesh);  // a frustum is convex
    piece.bounds = primgrasp::bounds(mesh);
    return piece;
  }
  const bool round =
      std::holds_alternative<Cylinder>(primitive) || std::holds_alternative<Cone>(primitive);
  piece.bounds = round ? primgrasp::bounds(tessellate(primitive, tess)) : bounding_box(primitive);
  return piece;
}

}  // namespace

const TriangleMesh& GraspObject::Impl::mesh() const {
  if (object.mesh) return object.mesh->mesh;
  std::call_once(tessellated_,
                 [this] { tessellated_mesh_ = collision_mesh(object, tessellation); });
  return tessellated_mesh_;
}

const fcl::BVHModel<fcl::OBBRSSd>& GraspObject::Impl::reference_bvh() const {
  std::call_once(reference_built_, [this] { reference_bvh_ = make_bvh<fcl::OBBRSSd>(mesh()); });
  return *reference_bvh_;
}

GraspObject::GraspObject(const Object& object, const GraspObjectRequest& request) {
  if (object.primitives.empty() && !object.mesh)
    throw InputError("GraspObject: object '" + object.name +
                     "': has neither primitives nor a mesh, nothing to collide with");
  auto impl = std::make_shared<Impl>();
  impl->object = object;
  impl->tessellation = request.tessellation;
  impl->from_primitives = !object.mesh.has_value();
  if (object.mesh && object.mesh->mesh.empty())
    throw InputError("GraspObject: object '" + object.name + "': collision mesh has no triangles");
  impl->mass = primgrasp::mass_properties(object);

  if (impl->from_primitives && request.exact_primitives) {
    // Exact pieces: no collision mesh (tessellating every primitive cost more than a tenth of
    // a plan on a sphere); the bounds are the primitives' analytic ones.
    for (const Primitive& primitive : object.primitives) {
      impl->pieces.push_back(piece_of(primitive, request.tessellation));
      impl->bounds.extend(impl->pieces.back().bounds);
    }
    // The pad the bounds had when they were the tessellation's (which lies up to a chord error
    // inside the surface): kept, so the distance lower bounds, and with them the closing
    // steps, stay as they were.
    impl->bounds.extend(impl->bounds.min() - Eigen::Vector3d::Constant(1e-3));
    impl->bounds.extend(impl->bounds.max() + Eigen::Vector3d::Constant(1e-3));
  } else {
    if (impl->mesh().empty())
      throw InputError("GraspObject: object '" + object.name +
                       "': collision mesh has no triangles");
    check_fcl_fittable(impl->mesh(), "GraspObject: object '" + object.name + "'");
    impl->bounds = primgrasp::bounds(impl->mesh());
    // Only a body without exact pieces collides as the mesh: fitting the hierarchy costs
    // milliseconds on a tessellated object, a good part of a whole plan.
    // Shared with other GraspObjects of the same mesh (mesh_trees).
    MeshTrees trees = mesh_trees(impl->mesh());
    impl->bvh = std::move(trees.bvh);
    impl->hierarchy = std::move(trees.hierarchy);
  }
  impl_ = std::move(impl);
}

const Object& GraspObject::object() const { return impl_->object; }
const TriangleMesh& GraspObject::mesh() const { return impl_->mesh(); }
const MassProperties& GraspObject::mass_properties() const { return impl_->mass; }
const Eigen::AlignedBox3d& GraspObject::bounds() const { return impl_->bounds; }
bool GraspObject::from_primitives() const { return impl_->from_primitives; }
bool GraspObject::exact_primitives() const { return !impl_->pieces.empty(); }

void GraspObject::surface_point_and_normal(const Eigen::Vector3d& p_mesh, int triangle,
                                           int primitive, Eigen::Vector3d& p_surface,
                                           Eigen::Vector3d& n_surface) const {
  const Impl& m = *impl_;
  if (m.from_primitives && primitive >= 0 &&
      primitive < static_cast<int>(m.object.primitives.size())) {
    p_surface = closest_surface_point(m.object.primitives[primitive], p_mesh);
    n_surface = outward_normal(m.object.primitives[primitive], p_mesh);
    return;
  }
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
  const TriangleMesh& mesh = m.mesh();
  if (triangle >= 0 && triangle < static_cast<int>(mesh.triangles.size()))
    n_surface = face_normal(mesh, triangle);
  else
    n_surface = Eigen::Vector3d::UnitZ();
}

}  // namespace primgrasp
