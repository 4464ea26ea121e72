#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <primgrasp/objects/material.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <type_traits>

#include "box_triangle_distance.hpp"
#include "grasp_object_impl.hpp"
#include "mesh_tree_cache.hpp"
#include "obstacle_cloud_impl.hpp"
#include "piece_distance.hpp"
#include "quad_box_gaps.hpp"

namespace primgrasp {
namespace {

struct ShapeGeometry {
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  /// A mesh shape's BVH for fcl::collide against a mesh object: FCL collides two BVH models
  /// only when they share their bounding-volume type, and the object's is OBB (fcl, OBBRSS,
  /// is what FCL's BVH distance needs). Null for primitives.
  std::shared_ptr<fcl::CollisionGeometryd> fcl_obb;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape frame in link frame
  LinkShape shape;  ///< for the analytic table distance (Primitives only)
  bool mesh = false;
  /// Half extents of the box around the shape, centred on its frame (Primitives only).
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

/// An oriented box in the object frame: the centre, the axes (columns) and half extents.
struct OrientedBox {
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

/// A lower bound of the distance between two oriented boxes (0 when they may overlap): the
/// largest gap between their projections on the six face normals. Projecting on a unit axis
/// shortens no distance, so every such gap is a lower bound.
double box_box_gap(const Eigen::Matrix3d& a_axes, const Eigen::Vector3d& a_centre,
                   const Eigen::Vector3d& a_half, const Eigen::Matrix3d& b_axes,
                   const Eigen::Vector3d& b_centre, const Eigen::Vector3d& b_half) {
  const Eigen::Vector3d t = b_centre - a_centre;
  const Eigen::Matrix3d R = (a_axes.transpose() * b_axes).cwiseAbs();
  const Eigen::Vector3d ta = (a_axes.transpose() * t).cwiseAbs();
  const Eigen::Vector3d tb = (b_axes.transpose() * t).cwiseAbs();
  const Eigen::Vector3d gap_a = ta - a_half - R * b_half;
  const Eigen::Vector3d gap_b = tb - b_half - R.transpose() * a_half;
  return std::max(0.0, std::max(gap_a.maxCoeff(), gap_b.maxCoeff()));
}

/// The exact distance between one convex link shape and a triangle mesh in the object frame,
/// by depth-first descent of the mesh's hierarchy (MeshHierarchy: FCL's OBB tree as a 4-ary
/// tree of float boxes): a node's slots nearest first by their float bounds (quad_box_gaps,
/// four at once), a slot skipped when its bound less the rounding margin is no less than the
/// prune threshold (the best distance so far, less the tolerance), and the leaves' triangles
/// by the exact box-triangle distance in double (box links) or FCL's GJK (round links). The
/// pruning bounds are lower bounds, so the answer is the nearest triangle's distance; seeding
/// `best` with any triangle's distance (the link's last nearest) only prunes more.
template <typename Shape>
class MeshDistance {
 public:
  MeshDistance(const MeshHierarchy& tree, const Shape& shape,
               const fcl::Transform3d& T_object_shape, const OrientedBox& box,
               const DistanceTolerance& tolerance)
      : tree_(tree),
        shape_(shape),
        T_(T_object_shape),
        box_(box),
        box_rotation_t_(box.axes.transpose()),
        tolerance_(tolerance),
        prune_(tolerance.cutoff),
        query_(tree, box_rotation_t_, box.centre, box.half) {
    update_prune_bits();
  }

  /// Distance to triangle `t`; updates the best when nearer.
  void triangle(int t) {
    const MeshHierarchy::Triangle& tri = tree_.triangles[t];
    const Eigen::Vector3d& a = tri.v[0];
    const Eigen::Vector3d& b = tri.v[1];
    const Eigen::Vector3d& c = tri.v[2];
    // In the shape's box frame: the separating-axis gap is a lower bound, <= 0 exactly when
    // the triangle meets the box.
    const Eigen::Matrix3d& Rt = box_rotation_t_;
    const Eigen::Vector3d va = Rt * (a - box_.centre), vb = Rt * (b - box_.centre),
                          vc = Rt * (c - box_.centre);
    const double gap = box_triangle_gap(box_.half, va, vb, vc, prune_);
    if (gap >= prune_) return;
    if constexpr (!std::is_same_v<Shape, fcl::Boxd>) {
      // The shape lies in the box: the box's exact distance is a lower bound, tighter than
      // the gap and far cheaper than GJK.
      if (gap > 0.0 &&
          disjoint_box_triangle_distance(box_.half, va, vb, vc, prune_).distance >= prune_)
        return;
    }
    double d = 0.0;
    Eigen::Vector3d p_shape, p_triangle;
    if constexpr (std::is_same_v<Shape, fcl::Boxd>) {
      // The box is the shape itself: the exact distance by closest features.
      if (gap <= 0.0) {
        p_triangle = p_shape = (a + b + c) / 3.0;
      } else {
        const BoxTriangleNearest nearest =
            disjoint_box_triangle_distance(box_.half, va, vb, vc, best_.distance);
        d = nearest.distance;
        if (d >= best_.distance) return;
        p_shape = box_.axes * nearest.on_box + box_.centre;
        p_triangle = box_.axes * nearest.on_triangle + box_.centre;
      }
    } else if (!solver().shapeTriangleDistance(shape_, T_, a, b, c, &d, &p_shape, &p_triangle)) {
      // Intersecting: distance 0, the triangle's centroid as the (surface) point.
      d = 0.0;
      p_triangle = (a + b + c) / 3.0;
      p_shape = p_triangle;
    } else {
      // FCL 0.7 returns this overload's points in the shape's frame (its comment says world).
      p_shape = T_ * p_shape;
      p_triangle = T_ * p_triangle;
    }
    d = std::max(0.0, d);
    if (d < best_.distance) {
      best_.distance = d;
      best_.p_object = p_triangle;
      best_.p_link = p_shape;
      best_.triangle = t;
      prune_ = std::min(tolerance_.cutoff,
                        d - tolerance_.relative * std::max(0.0, d - tolerance_.exact_below));
      update_prune_bits();
    }
  }

  void descend() {
    if (root_gap() >= prune_) return;
    if (tree_.root_below < 0) {
      triangle(-tree_.root_below - 1);
      return;
    }
    visit(tree_.root_below);
  }

  /// The answer: every node or triangle skipped had a lower bound no less than the prune
  /// threshold of its time, which only falls, so the last one bounds the true distance.
  LinkObjectDistance best() const {
    LinkObjectDistance b = best_;
    b.lower = std::min(b.distance, prune_);
    return b;
  }

 private:
  static const fcl::detail::GJKSolver_indep<double>& solver() {
    static const fcl::detail::GJKSolver_indep<double> s;
    return s;
  }

  /// A lower bound of the distance from the shape's box to the root's box, in double.
  double root_gap() const {
    return node_box_gap(box_rotation_t_, box_.centre, box_.half, tree_.root);
  }

  /// After prune_ or best_ changed: the float threshold of the node tests (none passes once a
  /// triangle meets the shape).
  void update_prune_bits() {
    prune_bits_ = best_.distance <= 0.0 ? 0u : prune_bits(prune_, query_.margin);
  }

  /// Descends into the slots of a node that was not pruned, nearest first; once one is
  /// pruned (its bound against the threshold of the time, which only falls) so are the rest.
  void visit(int quad) {
    std::uint32_t keys[4];
    quad_box_gaps(query_, tree_.quads[quad]).store_sorted_keys(keys);
    for (const std::uint32_t key : keys) {
      if (key >= prune_bits_) break;
      const int below = tree_.below[quad][key & 3u];
      if (below >= 0)
        visit(below);
      else if (below != MeshHierarchy::kEmpty)
        triangle(-below - 1);
    }
  }

  const MeshHierarchy& tree_;
  const Shape& shape_;
  const fcl::Transform3d& T_;
  const OrientedBox& box_;
  const Eigen::Matrix3d box_rotation_t_;  ///< object frame to the box's
  const DistanceTolerance tolerance_;
  LinkObjectDistance best_;
  /// Nodes and triangles whose lower bound is no less than this are skipped: the best
  /// distance less the tolerance, and never more than the cutoff.
  double prune_;
  const QuadBoxQuery query_;  ///< the shape's box in float, for the node tests
  std::uint32_t prune_bits_;  ///< prune_ for the float node tests (prune_bits)
};

template <typename Shape>
LinkObjectDistance mesh_distance(const MeshHierarchy& tree, const fcl::CollisionGeometryd& shape,
                                 const fcl::Transform3d& T, const OrientedBox& box,
                                 int seed_triangle, const DistanceTolerance& tolerance) {
  MeshDistance<Shape> query(tree, static_cast<const Shape&>(shape), T, box, tolerance);
  if (seed_triangle >= 0 && seed_triangle < static_cast<int>(tree.triangles.size()))
    query.triangle(seed_triangle);
  query.descend();
  return query.best();
}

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

const fcl::DistanceRequestd& distance_request() {
  static const fcl::DistanceRequestd request = [] {
    fcl::DistanceRequestd r;
    r.enable_nearest_points = true;
    r.enable_signed_distance = false;
    r.gjk_solver_type = fcl::GST_INDEP;
    return r;
  }();
  return request;
}

/// How far a primitive piece's surface may lie outside the bounds of its tessellation (the
/// tessellation's chord error is 0.1 mm by default; GraspObject pads the whole body by 1 mm).
constexpr double kPieceBoundsPad = 1e-3;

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
      ShapeGeometry g;
      g.fcl = make_bvh<fcl::OBBRSSd>(link.mesh);
      g.fcl_obb = make_bvh<fcl::OBBd>(link.mesh);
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
          g.half_extents = 0.5 * s.box_size;
          break;
        case LinkShape::Type::Cylinder:
          g.fcl = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
          g.half_extents = Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length);
          break;
        case LinkShape::Type::Capsule:
          g.fcl = std::make_shared<fcl::Capsuled>(s.radius, s.length);
          g.half_extents = Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length + s.radius);
          break;
        case LinkShape::Type::Sphere:
          g.fcl = std::make_shared<fcl::Sphered>(s.radius);
          g.half_extents = Eigen::Vector3d::Constant(s.radius);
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
                           const std::optional<Table>& table, const ObstacleCloud* obstacles)
    : object_(&object),
      hand_(&hand),
      table_(table),
      obstacles_(obstacles && !obstacles->empty() ? obstacles : nullptr) {
  if (table_) {
    // Keep the plane's normal unit so distances are metres.
    const double norm = table_->normal.norm();
    table_->normal /= norm;
    table_->offset /= norm;
  }
  const size_t n = hand.impl().links.size();
  T_palm_link_.assign(n, Eigen::Isometry3d::Identity());
  T_object_link_.assign(n, Eigen::Isometry3d::Identity());
  last_triangle_.assign(n, -1);
}

void ContactWorld::set_configuration(const Eigen::Isometry3d& T_object_palm,
                                     const HandState& state) {
  // A closing step moves one finger: only its links are posed again (into the buffers, no
  // allocation), by the same operations as a full pass, so every pose keeps its bits.
  const int moved = hand_->hand().update_link_poses(state.joints(), posed_joints_, T_palm_link_,
                                                    palm_link_moved_);
  if (std::memcmp(T_object_palm.data(), T_object_palm_.data(), sizeof(double) * 16) != 0) {
    set_palm_pose(T_object_palm);
    return;
  }
  if (moved == 0) return;
  for (size_t l = 0; l < T_palm_link_.size(); ++l)
    if (palm_link_moved_[l] != 0) T_object_link_[l] = T_object_palm_ * T_palm_link_[l];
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
  const double sphere = std::max(0.0, outside - lc.sphere_radius);
  // Each shape's box against the object's bounds and, for a mesh body, the root OBB of its
  // hierarchy: the link is the union of its shapes, so the least of these bounds it.
  const GraspObject::Impl& body = object_->impl();
  double shapes = std::numeric_limits<double>::infinity();
  for (const ShapeGeometry& g : lc.shapes) {
    if (g.mesh) return sphere;
    const Eigen::Isometry3d T = T_object_link_[link] * g.origin;
    // On the bounds' own axes only (cheap): the shape's box reaches |R| h along them.
    const Eigen::Vector3d reach = T.linear().cwiseAbs() * g.half_extents;
    double gap =
        ((T.translation() - box.center()).cwiseAbs() - 0.5 * box.sizes() - reach).maxCoeff();
    if (body.pieces.empty()) {
      const fcl::OBBd& root = body.bvh->getBV(0).bv;
      gap = std::max(gap, box_box_gap(T.linear(), T.translation(), g.half_extents, root.axis,
                                      root.To, root.extent));
    }
    shapes = std::min(shapes, std::max(0.0, gap));
  }
  return std::max(sphere, shapes);
}

LinkObjectDistance ContactWorld::distance_to_object(int link) const {
  return distance_to_object(link, DistanceTolerance{});
}

LinkObjectDistance ContactWorld::distance_to_object(int link,
                                                    const DistanceTolerance& tolerance) const {
  LinkObjectDistance best;
  const LinkCollision& lc = hand_->impl().links[link];
  const GraspObject::Impl& body = object_->impl();
  for (const ShapeGeometry& g : lc.shapes) {
    const fcl::Transform3d T = T_object_link_[link] * g.origin;
    if (g.mesh) return fcl_distance_to_object(link);  // link meshes: FCL's own traversal
    const OrientedBox box{T.linear(), T.translation(), g.half_extents};
    if (body.pieces.empty()) {
      const MeshHierarchy& bvh = *body.hierarchy;
      const int seed = last_triangle_[link];
      LinkObjectDistance d;
      switch (g.shape.type) {
        case LinkShape::Type::Box:
          d = mesh_distance<fcl::Boxd>(bvh, *g.fcl, T, box, seed, tolerance);
          break;
        case LinkShape::Type::Cylinder:
          d = mesh_distance<fcl::Cylinderd>(bvh, *g.fcl, T, box, seed, tolerance);
          break;
        case LinkShape::Type::Capsule:
          d = mesh_distance<fcl::Capsuled>(bvh, *g.fcl, T, box, seed, tolerance);
          break;
        case LinkShape::Type::Sphere:
          d = mesh_distance<fcl::Sphered>(bvh, *g.fcl, T, box, seed, tolerance);
          break;
      }
      if (d.distance < best.distance) {
        const double lower = std::min(best.lower, d.lower);
        best = d;
        best.lower = lower;
      } else {
        best.lower = std::min(best.lower, d.lower);
      }
      continue;
    }
    for (size_t k = 0; k < body.pieces.size(); ++k) {
      const GraspObject::Impl::Piece& piece = body.pieces[k];
      // A piece whose padded bounds are no nearer than the best so far cannot be nearer.
      if (body.pieces.size() > 1 && best.distance < std::numeric_limits<double>::infinity() &&
          box_box_gap(box.axes, box.centre, box.half, Eigen::Matrix3d::Identity(),
                      piece.bounds.center(),
                      0.5 * piece.bounds.sizes() + Eigen::Vector3d::Constant(kPieceBoundsPad)) >=
              best.distance)
        continue;
      // A closed form where the pair has one (boxes, spheres, a box link's nearest point on a
      // cylinder's side; within the tolerance on its caps), else FCL's GJK.
      const std::optional<ShapePairNearest> closed = closed_form_piece_distance(
          g.shape.type, g.half_extents, T, *piece.geometry, piece.pose, tolerance);
      double d = 0.0, lower = 0.0;
      Eigen::Vector3d p_object, p_link;
      if (closed) {
        d = closed->distance;
        lower = closed->lower;
        p_object = closed->on_second;
        p_link = closed->on_first;
      } else {
        fcl::DistanceResultd result;
        fcl::distance(piece.geometry.get(), piece.pose, g.fcl.get(), T, distance_request(), result);
        d = lower = std::max(0.0, result.min_distance);
        p_object = result.nearest_points[0];
        p_link = result.nearest_points[1];
      }
      if (d < best.distance) {
        best.distance = d;
        best.p_object = p_object;
        best.p_link = p_link;
        best.triangle = -1;
        best.primitive = static_cast<int>(k);
      }
      best.lower = std::min(best.lower, lower);
    }
  }
  if (best.triangle >= 0) last_triangle_[link] = best.triangle;
  return best;
}

LinkObjectDistance ContactWorld::fcl_distance_to_object(int link) const {
  LinkObjectDistance best;
  const LinkCollision& lc = hand_->impl().links[link];
  const GraspObject::Impl& body = object_->impl();
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  for (const ShapeGeometry& g : lc.shapes) {
    const fcl::Transform3d T = T_object_link_[link] * g.origin;
    auto consider = [&](const fcl::DistanceResultd& result, int triangle, int primitive) {
      const double d = std::max(0.0, result.min_distance);
      if (d < best.distance) {
        best.distance = best.lower = d;
        best.p_object = result.nearest_points[0];
        best.p_link = result.nearest_points[1];
        best.triangle = triangle;
        best.primitive = primitive;
      }
    };
    if (body.pieces.empty()) {
      fcl::DistanceResultd result;
      fcl::distance(&body.reference_bvh(), identity, g.fcl.get(), T, distance_request(), result);
      consider(result, static_cast<int>(result.b1), -1);
      continue;
    }
    for (size_t k = 0; k < body.pieces.size(); ++k) {
      const GraspObject::Impl::Piece& piece = body.pieces[k];
      fcl::DistanceResultd result;
      fcl::distance(piece.geometry.get(), piece.pose, g.fcl.get(), T, distance_request(), result);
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

double ContactWorld::distance_to_obstacles(int link, double cutoff) const {
  const LinkCollision& lc = hand_->impl().links[link];
  if (!obstacles_ || lc.shapes.empty()) return std::numeric_limits<double>::infinity();
  double d = cutoff;
  for (const ShapeGeometry& g : lc.shapes) {
    if (g.mesh) return std::min(cutoff, fcl_distance_to_obstacles(link));
    d = obstacles_->impl().voxels.distance(g.shape, T_object_link_[link] * g.origin, d);
  }
  return d;
}

double ContactWorld::fcl_distance_to_obstacles(int link) const {
  const LinkCollision& lc = hand_->impl().links[link];
  if (!obstacles_ || lc.shapes.empty()) return std::numeric_limits<double>::infinity();
  const fcl::OcTreed& tree = *obstacles_->impl().tree;
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  double d = std::numeric_limits<double>::infinity();
  for (const ShapeGeometry& g : lc.shapes) {
    fcl::DistanceResultd result;
    fcl::distance(&tree, identity, g.fcl.get(), T_object_link_[link] * g.origin, request, result);
    d = std::min(d, std::max(0.0, result.min_distance));
  }
  return d;
}

double ContactWorld::obstacle_clearance() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!obstacles_) return kInf;
  const int n = static_cast<int>(T_object_link_.size());
  // Most hands end within a few centimetres of some point: a short query first.
  constexpr double kNear = 0.02;
  double d = kInf;
  for (int l = 0; l < n; ++l) d = std::min(d, distance_to_obstacles(l, std::min(d, kNear)));
  if (d < kNear) return d;
  d = kInf;
  for (int l = 0; l < n; ++l) d = std::min(d, distance_to_obstacles(l, d));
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
      const fcl::CollisionGeometryd* shape = g.fcl_obb ? g.fcl_obb.get() : g.fcl.get();
      if (fcl::collide(body.bvh.get(), identity, shape, T, request, result) > 0) return true;
    } else {
      for (const GraspObject::Impl::Piece& piece : body.pieces)
        if (fcl::collide(piece.geometry.get(), piece.pose, g.fcl.get(), T, request, result) > 0)
          return true;
    }
    // A shape wholly inside a mesh crosses no triangle: test its centre.
    const Eigen::Vector3d centre =
        g.mesh ? Eigen::Vector3d(T * lc.sphere_center) : Eigen::Vector3d(T.translation());
    if (object_->bounds().contains(centre) && signed_distance(object_->object(), centre) < 0.0)
      return true;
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
