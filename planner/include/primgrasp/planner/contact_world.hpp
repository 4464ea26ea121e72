#pragma once
/// The FCL scene of one grasp simulation: the hand's links posed from a HandState and a palm
/// pose, the shared object model, and the table. Everything is in the object frame. A
/// ContactWorld is per-call state; the HandCollisionModel and GraspObject it reads are
/// immutable and may be shared between threads.
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/hand_state.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/contact.hpp>
#include <primgrasp/planner/grasp_object.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <vector>

namespace primgrasp {

/// Which FCL geometry stands for a hand link.
enum class LinkGeometry {
  Primitives,  ///< FCL boxes, cylinders, capsules, spheres from HandLink::shapes (default)
  Meshes,      ///< an OBBRSS hierarchy of HandLink::mesh per link
};

/// The immutable FCL geometry of a hand's links (link frames). Cheap to build with
/// LinkGeometry::Primitives; build once and share when using meshes.
class HandCollisionModel {
 public:
  explicit HandCollisionModel(const HandModel& hand,
                              LinkGeometry geometry = LinkGeometry::Primitives);

  const HandModel& hand() const;
  LinkGeometry geometry() const;
  /// False for a link without collision geometry (it never touches anything).
  bool has_geometry(int link) const;
  /// Largest distance (m) of the link's geometry from its frame origin (on its parent joint's
  /// axis): the lever arm of the link's own joint.
  double reach(int link) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

/// The nearest points between one link and the object.
struct LinkObjectDistance {
  /// m, >= 0: FCL's distance between the link and the object's mesh; 0 when they intersect.
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d p_object = Eigen::Vector3d::Zero();  ///< on the object mesh, object frame
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();    ///< on the link, object frame
  int triangle = -1;   ///< object mesh triangle of p_object (mesh bodies)
  int primitive = -1;  ///< object primitive of p_object (exact primitive bodies)
  /// m, a lower bound of the true distance: `distance` itself for an exact query; for one
  /// with a DistanceTolerance, `distance` is the distance of the nearest points found (an
  /// upper bound) and the true distance is no less than this.
  double lower = std::numeric_limits<double>::infinity();
};

/// How far a distance query may stop short of the exact distance: the answer d (the distance
/// of nearest points found) may exceed the true one by relative * (d - exact_below), so the
/// query returns the lower bound d - relative * max(0, d - exact_below) too. Distances below
/// `exact_below` (and any answer below it) are exact. Distances at or beyond `cutoff` need
/// not be resolved at all: on a mesh body the query then stops once its lower bound reaches
/// the cutoff (an answer with `lower` >= cutoff and `distance` possibly +inf), all a caller
/// needs who only looks for something nearer than a distance it already has. The default is
/// exact.
struct DistanceTolerance {
  double relative = 0.0;     ///< in [0, 1): share of the distance beyond exact_below
  double exact_below = 0.0;  ///< m: the query is exact when the distance is below this
  /// m: distances no less than this may be left unresolved; +inf (default): none
  double cutoff = std::numeric_limits<double>::infinity();
};

class ContactWorld {
 public:
  /// `table` is in the object frame (n . x + d = 0, n up); nullopt: no table. `obstacles`
  /// (object frame; null: none) are observed points the hand must not enter, kept alive by
  /// the caller.
  ContactWorld(const GraspObject& object, const HandCollisionModel& hand,
               const std::optional<Table>& table = std::nullopt,
               const ObstacleCloud* obstacles = nullptr);

  const GraspObject& object() const { return *object_; }
  const HandCollisionModel& hand() const { return *hand_; }
  const std::optional<Table>& table() const { return table_; }
  /// True when the world holds observed points (a non-empty ObstacleCloud).
  bool has_obstacles() const { return obstacles_ != nullptr; }

  /// Poses every link: palm frame in the object frame, and the hand's joint values.
  void set_configuration(const Eigen::Isometry3d& T_object_palm, const HandState& state);
  /// Moves the palm, keeping the joint values of the last set_configuration.
  void set_palm_pose(const Eigen::Isometry3d& T_object_palm);
  const Eigen::Isometry3d& palm_pose() const { return T_object_palm_; }
  /// Link frame in the object frame.
  const Eigen::Isometry3d& link_pose(int link) const { return T_object_link_[link]; }

  /// A cheap lower bound (m, >= 0) of distance_to_object(link): the larger of the link's
  /// bounding sphere and its shapes' boxes against the object's bounding box (and a mesh
  /// body's root OBB). +inf for a link without geometry.
  double object_distance_lower_bound(int link) const;
  /// Exact distance and nearest points. +inf for a link without geometry. Against a mesh body
  /// (primitive link shapes): a descent of the object's OBB hierarchy (FCL's OBB tree as a
  /// 4-ary tree of float boxes, whose bounds keep a rounding margin) pruned by box bounds and
  /// started from the link's last nearest triangle; on the triangles left an exact
  /// box-triangle distance for a box link (box_triangle_distance.hpp; FCL's GJK is up to 0.2
  /// mm high on thin triangles), FCL's GJK for other link shapes. Exact
  /// primitive pieces, skipping pieces whose bounds are farther than the best so far: closed
  /// forms where the pair has one (primitive_distance.hpp: box links against boxes, spheres and
  /// cylinders' sides, the palm against spheres), else FCL's shape distances; link meshes go
  /// through FCL's own traversal.
  LinkObjectDistance distance_to_object(int link) const;
  /// The same within `tolerance` on mesh bodies (link meshes are always exact): the descent
  /// also prunes the nodes that could be nearer only by less than the tolerance, which spares
  /// most of its work when a link is not close; on exact primitive pieces the closed forms
  /// take bounds within it where they have no exact answer (a box beside a box's edge, a
  /// cylinder's cap), sparing GJK. The answer's
  /// `lower` bounds the true distance from below; the nearest points are those of `distance`.
  LinkObjectDistance distance_to_object(int link, const DistanceTolerance& tolerance) const;
  /// The same through FCL's own traversal (fcl::distance per body or piece), without pruning
  /// or caching: the reference distance_to_object is tested against.
  LinkObjectDistance fcl_distance_to_object(int link) const;
  /// Signed distance (m) of the link to the table plane: negative when it is below. +inf
  /// without a table or link geometry.
  double distance_to_table(int link) const;
  /// A lower bound (m, >= 0) of the link's distance to the observed points' occupied voxels,
  /// within half a voxel diagonal of it (4.3 mm at 5 mm voxels: the distance to the voxels'
  /// centres less their reach), 0 when it may touch one; at or beyond `cutoff` the answer is
  /// `cutoff`. Link meshes: fcl_distance_to_obstacles. +inf without obstacles or link geometry.
  double distance_to_obstacles(int link,
                               double cutoff = std::numeric_limits<double>::infinity()) const;
  /// The exact distance to the voxels by FCL's shape-octree distance (fcl::OcTree): the
  /// reference distance_to_obstacles is tested against.
  double fcl_distance_to_obstacles(int link) const;
  /// The least distance_to_obstacles over the hand's links as posed (m); +inf without.
  double obstacle_clearance() const;
  /// True when the link intersects the object's surface or lies (partly) inside it.
  bool collides_with_object(int link) const;

  /// The contact of a link at the nearest points `d`: position on the object surface, normal
  /// out of the object, mu from the materials or `mu_override`.
  Contact contact(int link, const LinkObjectDistance& d,
                  const std::optional<double>& mu_override = std::nullopt) const;

 private:
  const GraspObject* object_;
  const HandCollisionModel* hand_;
  std::optional<Table> table_;
  const ObstacleCloud* obstacles_ = nullptr;  ///< null when there are none (or it is empty)
  Eigen::Isometry3d T_object_palm_ = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> T_palm_link_;
  std::vector<Eigen::Isometry3d> T_object_link_;
  /// The joint values T_palm_link_ was posed at (empty before the first set_configuration) and
  /// which links the last one posed again: HandModel::update_link_poses' state. With
  /// T_object_palm_ unchanged (bitwise) only those links' T_object_link_ are recomputed.
  Eigen::VectorXd posed_joints_;
  std::vector<unsigned char> palm_link_moved_;
  /// Per link, the mesh triangle nearest at its last distance query (-1: none): the next
  /// query starts from it, which prunes most of the hierarchy at once. A cache only (the
  /// distance does not depend on it beyond GJK's tolerance; among equally near triangles the
  /// one reported may), and the reason a ContactWorld is not shared between threads.
  mutable std::vector<int> last_triangle_;
};

}  // namespace primgrasp
