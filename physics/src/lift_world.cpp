#include "lift_world.hpp"

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>

#include <mutex>

#include "bullet_math.hpp"

namespace primgrasp::physics_detail {

namespace {

constexpr double kGravity = 9.81;          ///< m/s^2
constexpr double kContactDistance = 1e-3;  ///< m: a hand point this close touches the object

/// Bullet calls this for every new contact point involving a body flagged
/// CF_CUSTOM_MATERIAL_CALLBACK (every hand body): a hand-object point takes the friction of the
/// touched link (its compound child) on the object; other points keep Bullet's product.
/// A pure function of its arguments, so worlds on several threads may call it at once.
bool hand_link_friction(btManifoldPoint& point, const btCollisionObjectWrapper* a, int, int index_a,
                        const btCollisionObjectWrapper* b, int, int index_b) {
  const btCollisionObject* oa = a->getCollisionObject();
  const btCollisionObject* ob = b->getCollisionObject();
  const btCollisionObject* hand = nullptr;
  int child = -1;
  if (oa->getUserIndex() == kHandGroup && ob->getUserIndex() == kObjectGroup) {
    hand = oa;
    child = index_a;
  } else if (ob->getUserIndex() == kHandGroup && oa->getUserIndex() == kObjectGroup) {
    hand = ob;
    child = index_b;
  }
  if (hand == nullptr) return false;
  const auto* body = static_cast<const HandBody*>(hand->getUserPointer());
  if (child >= 0 && std::size_t(child) < body->child_mu.size())
    point.m_combinedFriction = btScalar(body->child_mu[std::size_t(child)]);
  return true;
}

void install_friction_callback() {
  static std::once_flag once;
  std::call_once(once, [] { gContactAddedCallback = hand_link_friction; });
}

const HandBody* hand_body(const HandRig& hand, const btCollisionObject* object) {
  return hand.body_of(object);
}

}  // namespace

LiftWorld::LiftWorld(const Scene& truth, std::size_t grasped, double mass,
                     const SolverSettings& solver) {
  install_friction_callback();
  if (solver.cull_compound_children)
    culled_compounds_ = std::make_unique<CulledCompounds>(configuration_, dispatcher_);
  world_ = std::make_unique<btDiscreteDynamicsWorld>(&dispatcher_, &broadphase_, &solver_,
                                                     &configuration_);
  world_->getSolverInfo().m_numIterations = solver.iterations;
  // The solver stops a step's iterations early once the squared impulse change of an
  // iteration falls below this (0: always all of them).
  world_->getSolverInfo().m_leastSquaresResidualThreshold = btScalar(solver.residual);
  // Two friction directions per contact, cached between steps: with one, a can held in a
  // wrap grasp creeps and spins under the lift (measured on the can's top 4 planner grasps,
  // with the full turn as the test: none held with one direction, 3 with two).
  world_->getSolverInfo().m_solverMode |=
      SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
  // Penetration is corrected by split impulse (pseudo-velocities that move the bodies apart
  // without momentum) at every depth, not only below Bullet's default 4 cm: with the default,
  // a 1 mm overlap of the kinematic palm and a bottle is resolved by a velocity of
  // erp * depth / dt = 0.2 m/s, which tipped the trial's bottle over from a touch of 2.5 N
  // (traced). Of the trial's 14 approach failures 2 were such a knock (13 with split impulse,
  // one new); the others are the hand sweeping into the true object.
  world_->getSolverInfo().m_splitImpulse = 1;
  world_->getSolverInfo().m_splitImpulsePenetrationThreshold = 0.0f;
  const Object& object = truth.objects[grasped];
  if (truth.table) up_ = truth.table->normal.normalized();
  world_->setGravity(to_bt(Eigen::Vector3d(-kGravity * up_)));

  if (truth.table) {
    // n . x + d = 0 is Bullet's plane n . x = -d. The table is wood.
    table_shape_ = std::make_unique<btStaticPlaneShape>(to_bt(up_), btScalar(-truth.table->offset));
    table_body_ = make_static(*table_shape_, btTransform::getIdentity(),
                              friction_coefficient(Material::Wood, object.material));
    world_->addRigidBody(table_body_.get(), kTableGroup, kObjectGroup | kHandGroup);
  }
  obstacles_.reserve(truth.objects.size());
  for (std::size_t i = 0; i < truth.objects.size(); ++i) {
    if (i == grasped) continue;
    obstacles_.push_back(make_object_body(truth.objects[i], 1.0));
    const ObjectBody& o = obstacles_.back();
    obstacle_bodies_.push_back(
        make_static(*o.shape, to_bt(o.T_object_body),
                    friction_coefficient(truth.objects[i].material, object.material)));
    world_->addRigidBody(obstacle_bodies_.back().get(), kTableGroup, kObjectGroup | kHandGroup);
  }

  object_ = make_object_body(object, mass);
  object_motion_ = std::make_unique<btDefaultMotionState>(to_bt(object_.T_object_body));
  btRigidBody::btRigidBodyConstructionInfo info(
      btScalar(mass), object_motion_.get(), object_.shape.get(), to_bt(object_.principal_inertia));
  info.m_friction =
      1.0f;  // Bullet multiplies frictions: the table's and the links' carry the pair's value
  object_body_ = std::make_unique<btRigidBody>(info);
  object_body_->setUserIndex(kObjectGroup);
  object_body_->setActivationState(DISABLE_DEACTIVATION);
  if (!truth.table) {
    object_body_->setCollisionFlags(object_body_->getCollisionFlags() |
                                    btCollisionObject::CF_KINEMATIC_OBJECT);
    object_body_->setMassProps(0, btVector3(0, 0, 0));
  }
  world_->addRigidBody(object_body_.get(), kObjectGroup, kTableGroup | kHandGroup);
}

LiftWorld::~LiftWorld() {
  // The caller removes the hand; the rest goes in reverse order of adding.
  world_->removeRigidBody(object_body_.get());
  for (auto& b : obstacle_bodies_) world_->removeRigidBody(b.get());
  if (table_body_) world_->removeRigidBody(table_body_.get());
}

std::unique_ptr<btRigidBody> LiftWorld::make_static(btCollisionShape& shape,
                                                    const btTransform& pose, double friction) {
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, &shape);
  info.m_startWorldTransform = pose;
  info.m_friction = btScalar(friction);
  auto body = std::make_unique<btRigidBody>(info);
  body->setUserIndex(kTableGroup);
  return body;
}

void LiftWorld::step(double dt) {
  // maxSubSteps 0: exactly one internal step of dt (a fixed-step accumulator could drop or add
  // a substep by roundoff of the accumulated time).
  world_->stepSimulation(btScalar(dt), 0);
}

void LiftWorld::release_object() {
  if (!(object_body_->getCollisionFlags() & btCollisionObject::CF_KINEMATIC_OBJECT)) return;
  world_->removeRigidBody(object_body_.get());
  object_body_->setCollisionFlags(object_body_->getCollisionFlags() &
                                  ~btCollisionObject::CF_KINEMATIC_OBJECT);
  object_body_->setMassProps(btScalar(object_.mass), to_bt(object_.principal_inertia));
  object_body_->updateInertiaTensor();
  object_body_->setLinearVelocity(btVector3(0, 0, 0));
  object_body_->setAngularVelocity(btVector3(0, 0, 0));
  world_->addRigidBody(object_body_.get(), kObjectGroup, kTableGroup | kHandGroup);
}

Eigen::Isometry3d LiftWorld::object_pose() const {
  return to_eigen(object_body_->getWorldTransform()) * object_.T_object_body.inverse();
}

bool LiftWorld::object_at_rest(double speed, double angular_speed) const {
  return object_body_->getLinearVelocity().length() < btScalar(speed) &&
         object_body_->getAngularVelocity().length() < btScalar(angular_speed);
}

LiftWorld::SettleOutcome LiftWorld::settle(double dt, int min_steps, int max_steps,
                                           const RestCriterion& rest,
                                           const std::function<void()>& before_step) {
  SettleOutcome outcome;
  int still = 0;
  while (outcome.steps < max_steps && (outcome.steps < min_steps || still < rest.steps)) {
    before_step();
    step(dt);
    ++outcome.steps;
    still = object_at_rest(rest.speed, rest.angular_speed) ? still + 1 : 0;
  }
  outcome.at_rest = still >= rest.steps;
  return outcome;
}

bool LiftWorld::hand_touches_table(const HandRig& hand, double penetration) {
  if (!table_body_) return false;
  // The kinematic palm and the static table make no manifold: ask for their closest points.
  const btScalar depth = btScalar(-penetration);
  struct Touch : btCollisionWorld::ContactResultCallback {
    explicit Touch(btScalar d) : depth(d) {}
    btScalar depth;
    bool touched = false;
    btScalar addSingleResult(btManifoldPoint& p, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      if (p.getDistance() < depth) touched = true;
      return 0;
    }
  } touch(depth);
  world_->contactPairTest(const_cast<btRigidBody*>(&hand.palm_body()), table_body_.get(), touch);
  if (touch.touched) return true;
  for (int m = 0; m < dispatcher_.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher_.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool pair = (a == table_body_.get() && hand_body(hand, b)) ||
                      (b == table_body_.get() && hand_body(hand, a));
    if (!pair) continue;
    for (int i = 0; i < manifold->getNumContacts(); ++i)
      if (manifold->getContactPoint(i).getDistance() < depth) return true;
  }
  return false;
}

std::vector<LiftContact> LiftWorld::hand_contacts(const HandRig& hand, double dt) const {
  std::vector<LiftContact> contacts;
  for (int m = 0; m < dispatcher_.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold =
        const_cast<btCollisionDispatcher&>(dispatcher_).getManifoldByIndexInternal(m);
    const bool object_is_a = manifold->getBody0() == object_body_.get();
    const bool object_is_b = manifold->getBody1() == object_body_.get();
    const HandBody* body =
        hand_body(hand, object_is_a ? manifold->getBody1() : manifold->getBody0());
    if (!(object_is_a || object_is_b) || body == nullptr) continue;
    for (int i = 0; i < manifold->getNumContacts(); ++i) {
      const btManifoldPoint& p = manifold->getContactPoint(i);
      if (p.getDistance() > kContactDistance) continue;
      const int child = object_is_a ? p.m_index1 : p.m_index0;
      LiftContact c;
      const int link = (child >= 0 && std::size_t(child) < body->child_link.size())
                           ? body->child_link[std::size_t(child)]
                           : body->root_link;
      c.link = hand.link_name(link);
      // m_normalWorldOnB points from B towards A.
      c.position = to_eigen(object_is_a ? p.getPositionWorldOnA() : p.getPositionWorldOnB());
      c.normal = to_eigen(object_is_a ? -p.m_normalWorldOnB : p.m_normalWorldOnB).normalized();
      c.force = p.getAppliedImpulse() / dt;
      contacts.push_back(c);
    }
  }
  return contacts;
}

}  // namespace primgrasp::physics_detail
