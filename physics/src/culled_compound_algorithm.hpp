#pragma once
/// Bullet's compound collision algorithm with a cheap bound in front of its per-child AABB
/// test, giving Bullet's result bit for bit.
///
/// Why: a compound body meets another body child by child. Without an AABB tree Bullet
/// transforms every child's AABB and the other body's AABB for every child of every
/// overlapping pair, every step, twice; on GraspIt!'s mug (255 HACD pieces, 7 hand bodies
/// within the broadphase's 2 cm pad) that is about 3500 AABB computations a step, most of them
/// for pieces nowhere near the hand. Bullet's AABB tree in the compound avoids them but visits
/// the children in tree order, which creates the children's contact manifolds in another order
/// and so feeds the solver its rows in another order: the outcome moves (measured:
/// physics/README.md, "One check's step"). This algorithm keeps Bullet's construction (every child
/// algorithm preallocated, in index order) and Bullet's per-child test and processing, in index
/// order; it only skips a child whose centre is provably too far from the other body's AABB for
/// that test to pass (a child's world AABB lies within its local AABB's half diagonal of its
/// centre, at any turn). `CulledCompounds.*` in tests/physics keeps Bullet's algorithm as the
/// reference.
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <LinearMath/btTransform.h>

#include <memory>

namespace primgrasp::physics_detail {

/// What the culling knows of one compound child: the centre of its local AABB in the compound
/// frame and that AABB's half diagonal. At any world transform T of the compound, Bullet's
/// AABB of the child (centre +- |R| half extents) lies within `radius` of T * center on every
/// axis.
struct ChildBound {
  btVector3 center;
  btScalar radius = 0;
};
ChildBound child_bound(const btCollisionShape& child, const btTransform& T_compound_child);

/// Construction info for a collision configuration whose algorithm pool also fits the culled
/// compound algorithm (Bullet pools every algorithm at one element size).
btDefaultCollisionConstructionInfo culled_compound_construction_info();

/// While it lives, `dispatcher` runs the culled compound algorithm wherever `configuration`
/// runs Bullet's compound one (a compound against any shape, either way round, and a compound
/// against a compound without AABB trees, where Bullet falls back to the same algorithm).
/// `configuration` must come from culled_compound_construction_info(); keep this as long as
/// the dispatcher.
class CulledCompounds {
 public:
  CulledCompounds(btDefaultCollisionConfiguration& configuration,
                  btCollisionDispatcher& dispatcher);
  ~CulledCompounds();
  CulledCompounds(const CulledCompounds&) = delete;
  CulledCompounds& operator=(const CulledCompounds&) = delete;

 private:
  std::unique_ptr<btCollisionAlgorithmCreateFunc> create_, create_swapped_;
};

}  // namespace primgrasp::physics_detail
