#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <primgrasp/objects/material.hpp>
#include <primgrasp/planner/contact_world.hpp>

#include "grasp_object_impl.hpp"

namespace primgrasp {

namespace {

struct ShapeGeometry {
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape frame in link frame
  LinkShape shape;  ///< for the analytic table distance (Primitives only)
  bool mesh = false;
};

struct LinkCollision {
  std::vector<ShapeGeometry> shapes;
  Eigen::Vector3d sphere_center = Eigen::Vector3d::Zero();  ///< link frame
  double sphere_radius = 0.0;
  double reach = 0.0;
  std::vector<Eigen::Vector3d> mesh_vertices;  ///< link frame (table distance of meshes)
  Material material = Material::Plastic;
};

/// Points of a shape's surface that bound it: its support in any direction is the max over
/// these plus `round` (the capsule/sphere radius).
void shape_support_points(const LinkShape& s, std::vector<Eigen::Vector3d>& points, double& round) {
  points.clear();
  round = 0.0;
  switch (s.type) {
    case LinkShape::Type::Box:
      for (int i = 0; i < 8; ++i)
        points.push_back(s.origin * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * s.box_size.x(),
                                                    (i & 2 ? 0.5 : -0.5) * s.box_size.y(),
                                                    (i & 4 ? 0.5 : -0.5) * s.box_size.z()));
      break;
    case LinkShape::Type::Capsule:
      points.push_back(s.origin * Eigen::Vector3d(0, 0, 0.5 * s.length));
      points.push_back(s.origin * Eigen::Vector3d(0, 0, -0.5 * s.length));
      round = s.radius;
      break;
    case LinkShape::Type::Sphere:
      points.push_back(s.origin.translation());
      round = s.radius;
      break;
    case LinkShape::Type::Cylinder:
      // The caps' rims: handled analytically in shape_plane_distance; here the bounding points.
      for (int i = 0; i < 8; ++i) {
        const double a = i * M_PI / 4.0;
        const double r = s.radius / std::cos(M_PI / 8.0);  // octagon around the circle
        for (double z : {-0.5 * s.length, 0.5 * s.length})
          points.push_back(s.origin * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z));
      }
      break;
  }
}

/// Signed distance of a shape (posed by T_object_link) to the plane n . x + d = 0.
double shape_plane_distance(const LinkShape& s, const Eigen::Isometry3d& T_object_link,
                            const Table& table) {
  const Eigen::Isometry3d T = T_object_link * s.origin;
  const Eigen::Vector3d& n = table.normal;
  const double centre = n.dot(T.translation()) + table.offset;
  const Eigen::Matrix3d& R = T.linear();
  switch (s.type) {
    case LinkShape::Type::Box: {
      const Eigen::Vector3d local = R.transpose() * n;
      return centre -
             0.5 * (std::abs(local.x()) * s.box_size.x() + std::abs(local.y()) * s.box_size.y() +
                    std::abs(local.z()) * s.box_size.z());
    }
    case LinkShape::Type::Sphere:
      return centre - s.radius;
    case LinkShape::Type::Capsule:
      return centre - 0.5 * s.length * std::abs(n.dot(R.col(2))) - s.radius;
    case LinkShape::Type::Cylinder: {
      const double c = std::abs(n.dot(R.col(2)));
      return centre - 0.5 * s.length * c - s.radius * std::sqrt(std::max(0.0, 1.0 - c * c));
    }
  }
  return centre;
}

fcl::DistanceRequestd distance_request() {
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = false;
  request.gjk_solver_type = fcl::GST_INDEP;
  return request;
}

}  // namespace

struct HandCollisionModel::Impl {
  HandModel hand;
  LinkGeometry geometry = LinkGeometry::Primitives;
  std::vector<LinkCollision> links;
};

HandCollisionModel::HandCollisionModel(const HandModel& hand, LinkGeometry geometry) {
  auto impl = std::make_shared<Impl>();
  impl->hand = hand;
  impl->geometry = geometry;
  const std::vector<HandLink>& links = hand.links();
  impl->links.resize(links.size());
  std::vector<Eigen::Vector3d> points;
  for (size_t l = 0; l < links.size(); ++l) {
    const HandLink& link = links[l];
    LinkCollision& lc = impl->links[l];
    lc.material = link.material;
    if (link.shapes.empty() && link.mesh.empty()) continue;
    // Bounding points of the whole link: every shape's support points (with its rounding).
    std::vector<std::pair<Eigen::Vector3d, double>> bounding;
    for (const LinkShape& s : link.shapes) {
      double round = 0.0;
      shape_support_points(s, points, round);
      for (const Eigen::Vector3d& p : points) bounding.emplace_back(p, round);
    }
    for (const Eigen::Vector3d& v : link.mesh.vertices) bounding.emplace_back(v, 0.0);
    Eigen::AlignedBox3d box;
    for (const auto& [p, r] : bounding) {
      box.extend(p + Eigen::Vector3d::Constant(r));
      box.extend(p - Eigen::Vector3d::Constant(r));
    }
    lc.sphere_center = box.center();
    for (const auto& [p, r] : bounding) {
      lc.sphere_radius = std::max(lc.sphere_radius, (p - lc.sphere_center).norm() + r);
      lc.reach = std::max(lc.reach, p.norm() + r);
    }
    lc.mesh_vertices = link.mesh.vertices;

    const bool use_mesh = geometry == LinkGeometry::Meshes || link.shapes.empty();
    if (use_mesh && !link.mesh.empty()) {
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> vertices(link.mesh.vertices.begin(), link.mesh.vertices.end());
      std::vector<fcl::Triangle> triangles;
      for (const Eigen::Vector3i& t : link.mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
      bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
      bvh->addSubModel(vertices, triangles);
      bvh->endModel();
      bvh->computeLocalAABB();
      ShapeGeometry g;
      g.fcl = bvh;
      g.mesh = true;
      lc.shapes.push_back(std::move(g));
      continue;
    }
    for (const LinkShape& s : link.shapes) {
      ShapeGeometry g;
      g.origin = s.origin;
      g.shape = s;
      switch (s.type) {
        case LinkShape::Type::Box:
          g.fcl = std::make_shared<fcl::Boxd>(s.box_size);
          break;
        case LinkShape::Type::Cylinder:
          g.fcl = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
          break;
        case LinkShape::Type::Capsule:
          g.fcl = std::make_shared<fcl::Capsuled>(s.radius, s.length);
          break;
        case LinkShape::Type::Sphere:
          g.fcl = std::make_shared<fcl::Sphered>(s.radius);
          break;
      }
      g.fcl->computeLocalAABB();
      lc.shapes.push_back(std::move(g));
    }
  }
  impl_ = std::move(impl);
}

const HandModel& HandCollisionModel::hand() const { return impl_->hand; }
LinkGeometry HandCollisionModel::geometry() const { return impl_->geometry; }
bool HandCollisionModel::has_geometry(int link) const { return !impl_->links[link].shapes.empty(); }
double HandCollisionModel::reach(int link) const { return impl_->links[link].reach; }

ContactWorld::ContactWorld(const GraspObject& object, const HandCollisionModel& hand,
                           const std::optional<Table>& table)
    : object_(&object), hand_(&hand), table_(table) {
  if (table_) {
    // Keep the plane's normal unit so distances are metres.
    const double norm = table_->normal.norm();
    table_->normal /= norm;
    table_->offset /= norm;
  }
  const size_t n = hand.impl().links.size();
  T_palm_link_.assign(n, Eigen::Isometry3d::Identity());
  T_object_link_.assign(n, Eigen::Isometry3d::Identity());
}

void ContactWorld::set_configuration(const Eigen::Isometry3d& T_object_palm,
                                     const HandState& state) {
  T_palm_link_ = hand_->hand().link_poses(state.joints());
  set_palm_pose(T_object_palm);
}

void ContactWorld::set_palm_pose(const Eigen::Isometry3d& T_object_palm) {
  T_object_palm_ = T_object_palm;
  for (size_t l = 0; l < T_palm_link_.size(); ++l)
    T_object_link_[l] = T_object_palm_ * T_palm_link_[l];
}

double ContactWorld::object_distance_lower_bound(int link) const {
  const LinkCollision& lc = hand_->impl().links[link];
  if (lc.shapes.empty()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d c = T_object_link_[link] * lc.sphere_center;
  const Eigen::AlignedBox3d& box = object_->bounds();
  const double outside = (c - c.cwiseMax(box.min()).cwiseMin(box.max())).norm();
  return std::max(0.0, outside - lc.sphere_radius);
}

LinkObjectDistance ContactWorld::distance_to_object(int link) const {
  LinkObjectDistance best;
  const LinkCollision& lc = hand_->impl().links[link];
  static const fcl::DistanceRequestd request = distance_request();
  const GraspObject::Impl& body = object_->impl();
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  for (const ShapeGeometry& g : lc.shapes) {
    const fcl::Transform3d T = T_object_link_[link] * g.origin;
    auto consider = [&](const fcl::DistanceResultd& result, int triangle, int primitive) {
      const double d = std::max(0.0, result.min_distance);
      if (d < best.distance) {
        best.distance = d;
        best.p_object = result.nearest_points[0];
        best.p_link = result.nearest_points[1];
        best.triangle = triangle;
        best.primitive = primitive;
      }
    };
    if (body.pieces.empty()) {
      fcl::DistanceResultd result;
      fcl::distance(body.bvh.get(), identity, g.fcl.get(), T, request, result);
      consider(result, static_cast<int>(result.b1), -1);
      continue;
    }
    for (size_t k = 0; k < body.pieces.size(); ++k) {
      const GraspObject::Impl::Piece& piece = body.pieces[k];
      fcl::DistanceResultd result;
      fcl::distance(piece.geometry.get(), piece.pose, g.fcl.get(), T, request, result);
      consider(result, -1, static_cast<int>(k));
    }
  }
  return best;
}

double ContactWorld::distance_to_table(int link) const {
  const LinkCollision& lc = hand_->impl().links[link];
  if (!table_ || lc.shapes.empty()) return std::numeric_limits<double>::infinity();
  double d = std::numeric_limits<double>::infinity();
  const Eigen::Isometry3d& T = T_object_link_[link];
  for (const ShapeGeometry& g : lc.shapes) {
    if (g.mesh) {
      for (const Eigen::Vector3d& v : lc.mesh_vertices)
        d = std::min(d, table_->normal.dot(T * v) + table_->offset);
    } else {
      d = std::min(d, shape_plane_distance(g.shape, T, *table_));
    }
  }
  return d;
}

bool ContactWorld::collides_with_object(int link) const {
  const LinkCollision& lc = hand_->impl().links[link];
  if (lc.shapes.empty() || object_distance_lower_bound(link) > 0.0) return false;
  const GraspObject::Impl& body = object_->impl();
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  fcl::CollisionRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  for (const ShapeGeometry& g : lc.shapes) {
    const fcl::Transform3d T = T_object_link_[link] * g.origin;
    fcl::CollisionResultd result;
    if (body.pieces.empty()) {
      if (fcl::collide(body.bvh.get(), identity, g.fcl.get(), T, request, result) > 0) return true;
    } else {
      for (const GraspObject::Impl::Piece& piece : body.pieces)
        if (fcl::collide(piece.geometry.get(), piece.pose, g.fcl.get(), T, request, result) > 0)
          return true;
    }
    // A shape wholly inside a mesh crosses no triangle: test its centre.
    const Eigen::Vector3d centre =
        g.mesh ? Eigen::Vector3d(T * lc.sphere_center) : Eigen::Vector3d(T.translation());
    if (signed_distance(object_->object(), centre) < 0.0) return true;
  }
  return false;
}

Contact ContactWorld::contact(int link, const LinkObjectDistance& d,
                              const std::optional<double>& mu_override) const {
  Contact c;
  c.link = hand_->hand().links()[link].name;
  object_->surface_point_and_normal(d.p_object, d.triangle, d.primitive, c.position, c.normal);
  c.mu = mu_override
             ? *mu_override
             : friction_coefficient(hand_->impl().links[link].material, object_->object().material);
  return c;
}

}  // namespace primgrasp
