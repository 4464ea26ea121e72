#include "culled_compound_algorithm.hpp"

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <LinearMath/btAabbUtil2.h>

#include <vector>

namespace primgrasp::physics_detail {

namespace {

/// m added to every child's bound: covers the float rounding of the centre and of Bullet's
/// own AABB (both below a micrometre at these sizes), so the bound never cuts a child that
/// Bullet's test would pass.
constexpr btScalar kSlack = 1e-4f;

std::vector<ChildBound> child_bounds(const btCompoundShape& compound) {
  std::vector<ChildBound> bounds;
  for (int i = 0; i < compound.getNumChildShapes(); ++i)
    bounds.push_back(child_bound(*compound.getChildShape(i), compound.getChildTransform(i)));
  return bounds;
}

struct Aabb {
  btVector3 min, max;
};

class CulledCompoundAlgorithm : public btCompoundCollisionAlgorithm {
 public:
  CulledCompoundAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                          const btCollisionObjectWrapper* body0,
                          const btCollisionObjectWrapper* body1, bool swapped)
      : btCompoundCollisionAlgorithm(ci, body0, body1, swapped) {
    bounds_ = child_bounds(compound_of(swapped ? body1 : body0));
  }

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* out) override {
    const btCollisionObjectWrapper* compound_wrap = m_isSwapped ? body1 : body0;
    const btCollisionObjectWrapper* other = m_isSwapped ? body0 : body1;
    const btCompoundShape& compound = compound_of(compound_wrap);
    // A compound changed since the last call, or one with a tree: Bullet's own path.
    if (compound.getUpdateRevision() != m_compoundShapeRevision ||
        compound.getDynamicAabbTree() != nullptr) {
      btCompoundCollisionAlgorithm::processCollision(body0, body1, info, out);
      bounds_ = child_bounds(compound);
      return;
    }
    if (m_childCollisionAlgorithms.size() == 0) return;
    refresh_manifolds(out);
    // The other body's AABB, which Bullet computes again for every child (the same value).
    Aabb other_box;
    other->getCollisionShape()->getAabb(other->getWorldTransform(), other_box.min, other_box.max);
    const btTransform& T = compound_wrap->getWorldTransform();
    const btScalar d = out->m_closestPointDistanceThreshold;
    overlaps_.assign(std::size_t(m_childCollisionAlgorithms.size()), 0);
    for (int i = 0; i < m_childCollisionAlgorithms.size(); ++i) {
      const btVector3 c = T * bounds_[std::size_t(i)].center;
      const btScalar r = bounds_[std::size_t(i)].radius + d + kSlack;
      const bool apart = c.x() + r < other_box.min.x() || c.x() - r > other_box.max.x() ||
                         c.y() + r < other_box.min.y() || c.y() - r > other_box.max.y() ||
                         c.z() + r < other_box.min.z() || c.z() - r > other_box.max.z();
      if (!apart)
        overlaps_[std::size_t(i)] =
            process_child(compound, i, compound_wrap, other, other_box, info, out);
    }
    release_separated_children(compound, compound_wrap, other_box, d == 0);
  }

 private:
  static const btCompoundShape& compound_of(const btCollisionObjectWrapper* wrap) {
    return *static_cast<const btCompoundShape*>(wrap->getCollisionShape());
  }

  /// Every child manifold with points drops the ones that moved apart, as Bullet does first.
  void refresh_manifolds(btManifoldResult* out) {
    for (int i = 0; i < m_childCollisionAlgorithms.size(); ++i) {
      if (!m_childCollisionAlgorithms[i]) continue;
      manifolds_.resize(0);
      m_childCollisionAlgorithms[i]->getAllContactManifolds(manifolds_);
      for (int m = 0; m < manifolds_.size(); ++m) {
        if (manifolds_[m]->getNumContacts() == 0) continue;
        out->setPersistentManifold(manifolds_[m]);
        out->refreshContactPoints();
        out->setPersistentManifold(nullptr);
      }
    }
    manifolds_.resize(0);
  }

  /// Child `i` against the other body: Bullet's AABB test, then its algorithm (made on the
  /// first overlap) with the result reporting the child's index. Returns the AABB test.
  bool process_child(const btCompoundShape& compound, int i,
                     const btCollisionObjectWrapper* compound_wrap,
                     const btCollisionObjectWrapper* other, const Aabb& other_box,
                     const btDispatcherInfo& info, btManifoldResult* out) {
    const btCollisionShape* child = compound.getChildShape(i);
    const btTransform T_child = compound_wrap->getWorldTransform() * compound.getChildTransform(i);
    btVector3 min0, max0;
    child->getAabb(T_child, min0, max0);
    const btScalar d = out->m_closestPointDistanceThreshold;
    min0 -= btVector3(d, d, d);
    max0 += btVector3(d, d, d);
    const bool overlap = TestAabbAgainstAabb2(min0, max0, other_box.min, other_box.max);
    if (gCompoundChildShapePairCallback &&
        !gCompoundChildShapePairCallback(other->getCollisionShape(), child))
      return overlap;
    if (!overlap) return false;

    btCollisionObjectWrapper child_wrap(compound_wrap, child, compound_wrap->getCollisionObject(),
                                        T_child, -1, i);
    btCollisionAlgorithm* algorithm = nullptr;
    const bool closest_points = d > 0;
    if (closest_points) {
      algorithm =
          m_dispatcher->findAlgorithm(&child_wrap, other, nullptr, BT_CLOSEST_POINT_ALGORITHMS);
    } else {
      if (!m_childCollisionAlgorithms[i])
        m_childCollisionAlgorithms[i] = m_dispatcher->findAlgorithm(
            &child_wrap, other, m_sharedManifold, BT_CONTACT_POINT_ALGORITHMS);
      algorithm = m_childCollisionAlgorithms[i];
    }
    const bool compound_first = out->getBody0Internal() == compound_wrap->getCollisionObject();
    const btCollisionObjectWrapper* saved =
        compound_first ? out->getBody0Wrap() : out->getBody1Wrap();
    if (compound_first) {
      out->setBody0Wrap(&child_wrap);
      out->setShapeIdentifiersA(-1, i);
    } else {
      out->setBody1Wrap(&child_wrap);
      out->setShapeIdentifiersB(-1, i);
    }
    algorithm->processCollision(&child_wrap, other, info, out);
    if (compound_first)
      out->setBody0Wrap(saved);
    else
      out->setBody1Wrap(saved);
    if (closest_points) {
      algorithm->~btCollisionAlgorithm();
      m_dispatcher->freeCollisionAlgorithm(algorithm);
    }
    return true;
  }

  /// Frees, in index order as Bullet does, the algorithm of every child whose AABB no longer
  /// overlaps the other body's (its manifold goes with it). Bullet tests without the closest
  /// point distance: with none, the test of the loop above is that test and is reused (a
  /// child the bound cut fails it too).
  void release_separated_children(const btCompoundShape& compound,
                                  const btCollisionObjectWrapper* compound_wrap,
                                  const Aabb& other_box, bool reuse) {
    for (int i = 0; i < m_childCollisionAlgorithms.size(); ++i) {
      if (!m_childCollisionAlgorithms[i]) continue;
      bool overlap = overlaps_[std::size_t(i)] != 0;
      if (!reuse) {
        const btTransform T_child =
            compound_wrap->getWorldTransform() * compound.getChildTransform(i);
        btVector3 min0, max0;
        compound.getChildShape(i)->getAabb(T_child, min0, max0);
        overlap = TestAabbAgainstAabb2(min0, max0, other_box.min, other_box.max);
      }
      if (overlap) continue;
      m_childCollisionAlgorithms[i]->~btCollisionAlgorithm();
      m_dispatcher->freeCollisionAlgorithm(m_childCollisionAlgorithms[i]);
      m_childCollisionAlgorithms[i] = nullptr;
    }
  }

  std::vector<ChildBound> bounds_;
  std::vector<char> overlaps_;  ///< per child: Bullet's AABB test passed this call
  btManifoldArray manifolds_;
};

struct CulledCreateFunc : btCollisionAlgorithmCreateFunc {
  explicit CulledCreateFunc(bool swapped_) : swapped(swapped_) {}
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override {
    void* memory = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(CulledCompoundAlgorithm));
    return new (memory) CulledCompoundAlgorithm(ci, body0, body1, swapped);
  }
  bool swapped;
};

}  // namespace

ChildBound child_bound(const btCollisionShape& child, const btTransform& T_compound_child) {
  btVector3 lo, hi;
  child.getAabb(btTransform::getIdentity(), lo, hi);
  return {T_compound_child * (0.5f * (lo + hi)), (0.5f * (hi - lo)).length()};
}

btDefaultCollisionConstructionInfo culled_compound_construction_info() {
  btDefaultCollisionConstructionInfo info;
  info.m_customCollisionAlgorithmMaxElementSize = int(sizeof(CulledCompoundAlgorithm));
  return info;
}

CulledCompounds::CulledCompounds(btDefaultCollisionConfiguration& configuration,
                                 btCollisionDispatcher& dispatcher)
    : create_(std::make_unique<CulledCreateFunc>(false)),
      create_swapped_(std::make_unique<CulledCreateFunc>(true)) {
  // The configuration's own functions, found by asking it for representative pairs; every
  // pair it gives one of them gets the culled algorithm the same way round.
  btCollisionAlgorithmCreateFunc* compound =
      configuration.getCollisionAlgorithmCreateFunc(COMPOUND_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE);
  btCollisionAlgorithmCreateFunc* swapped =
      configuration.getCollisionAlgorithmCreateFunc(BOX_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE);
  btCollisionAlgorithmCreateFunc* compound_compound = configuration.getCollisionAlgorithmCreateFunc(
      COMPOUND_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE);
  for (int i = 0; i < MAX_BROADPHASE_COLLISION_TYPES; ++i) {
    for (int j = 0; j < MAX_BROADPHASE_COLLISION_TYPES; ++j) {
      btCollisionAlgorithmCreateFunc* f = configuration.getCollisionAlgorithmCreateFunc(i, j);
      if (f == compound || f == compound_compound)
        dispatcher.registerCollisionCreateFunc(i, j, create_.get());
      else if (f == swapped)
        dispatcher.registerCollisionCreateFunc(i, j, create_swapped_.get());
    }
  }
}

CulledCompounds::~CulledCompounds() = default;

}  // namespace primgrasp::physics_detail
