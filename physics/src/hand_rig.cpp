#include "hand_rig.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>

#include "bullet_math.hpp"
#include "object_body.hpp"

namespace primgrasp::physics_detail {

namespace {

/// Motor servo: the joint's velocity target is this gain times its lag behind the coupled
/// target (1/s), capped at the joint's maximum speed. At 100/s a finger closing at 1.5 rad/s
/// lags by 0.015 rad, well under the default stall lag (0.05 rad), and a jaw closing at
/// 0.05 m/s by 0.5 mm (stall lag 2 mm), so only a blocked joint stalls; a blocked one asks for
/// the capped speed, so its motor pushes at its full effort limit.
constexpr double kServoGain = 100.0;
constexpr double kMaxJointSpeed = 4.0;   ///< rad/s
constexpr double kMaxSliderSpeed = 0.2;  ///< m/s
/// A link without a mass in the URDF still needs one for Bullet (kg).
constexpr double kMinBodyMass = 0.01;

std::unique_ptr<btCollisionShape> link_shape(const LinkShape& s) {
  std::unique_ptr<btCollisionShape> shape;
  switch (s.type) {
    case LinkShape::Type::Box:
      shape = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(s.box_size / 2)));
      break;
    case LinkShape::Type::Cylinder:
      shape = std::make_unique<btCylinderShapeZ>(
          btVector3(btScalar(s.radius), btScalar(s.radius), btScalar(s.length / 2)));
      break;
    case LinkShape::Type::Capsule:
      shape = std::make_unique<btCapsuleShapeZ>(btScalar(s.radius), btScalar(s.length));
      break;
    case LinkShape::Type::Sphere:
      shape = std::make_unique<btSphereShape>(btScalar(s.radius));
      break;
  }
  if (s.type == LinkShape::Type::Box || s.type == LinkShape::Type::Cylinder)
    shape->setMargin(btScalar(kShapeMargin));
  return shape;
}

/// A rotation whose `frame_axis` (z: Bullet's hinge axis, x: its slider axis) is `axis`.
Eigen::Isometry3d frame_along(const Eigen::Vector3d& frame_axis, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(frame_axis, axis.normalized()).toRotationMatrix();
  return T;
}

}  // namespace

HandRig::HandRig(const HandModel& hand, const Eigen::VectorXd& dofs,
                 const Eigen::Isometry3d& T_world_hand, const std::vector<double>& mu_of_link,
                 const FingerDrive& drive)
    : hand_(hand), drive_(drive), state_(hand, dofs), T_world_hand_(T_world_hand) {
  for (std::size_t d = 0; d < hand.dofs().size(); ++d) {
    dof_command_.push_back(state_.dofs()[Eigen::Index(d)]);
    dof_stalled_.push_back(hand.dofs()[d].closes() ? 0 : 1);
    dof_loaded_time_.push_back(0.0);
  }
  build_bodies(mu_of_link);
  build_hinges();
}

HandRig::~HandRig() = default;

void HandRig::build_bodies(const std::vector<double>& mu_of_link) {
  const auto& links = hand_.links();
  const auto& joints = hand_.joints();
  const std::vector<Eigen::Isometry3d> T_hand_link = hand_.link_poses(state_.joints());
  // A joint no closing DOF moves (fixed, undriven, or the held spread) joins its child to the
  // parent's body: fewer bodies and constraints, and no drift where nothing should move.
  auto rigid = [&](int j) {
    const HandJoint& joint = joints[std::size_t(j)];
    return joint.type == JointType::Fixed || joint.dof < 0 ||
           !hand_.dofs()[std::size_t(joint.dof)].closes();
  };
  group_root_.assign(links.size(), -1);
  body_of_link_root_.assign(links.size(), -1);
  for (std::size_t k = 0; k < links.size(); ++k) {
    const int pj = links[k].parent_joint;
    group_root_[k] = (pj >= 0 && rigid(pj))
                         ? group_root_[std::size_t(joints[std::size_t(pj)].parent_link)]
                         : int(k);
  }
  const int palm_root = group_root_[std::size_t(hand_.palm_link())];
  bodies_.reserve(links.size());
  for (std::size_t k = 0; k < links.size(); ++k) {
    if (group_root_[k] != int(k)) continue;
    HandBody b;
    b.root_link = int(k);
    b.T_hand_root = T_hand_link[k];
    b.shape = std::make_unique<btCompoundShape>(false);
    double mass = 0.0;
    const Eigen::Isometry3d T_root_hand = b.T_hand_root.inverse();
    for (std::size_t l = 0; l < links.size(); ++l) {
      if (group_root_[l] != int(k)) continue;
      mass += links[l].mass;
      for (const LinkShape& s : links[l].shapes) {
        b.children.push_back(link_shape(s));
        b.shape->addChildShape(to_bt(T_root_hand * T_hand_link[l] * s.origin),
                               b.children.back().get());
        b.child_link.push_back(int(l));
        b.child_mu.push_back(mu_of_link[l]);
      }
    }
    const bool palm = int(k) == palm_root;
    mass = palm ? 0.0 : std::max(mass, kMinBodyMass);
    btVector3 inertia(0, 0, 0);
    if (!palm && !b.children.empty()) b.shape->calculateLocalInertia(btScalar(mass), inertia);
    if (!palm && b.children.empty()) inertia.setValue(1e-6f, 1e-6f, 1e-6f);
    b.motion = std::make_unique<btDefaultMotionState>(to_bt(T_world_hand_ * b.T_hand_root));
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), b.motion.get(), b.shape.get(),
                                                  inertia);
    info.m_friction = 1.0f;  // hand-object friction comes from the contact callback, per child
    b.body = std::make_unique<btRigidBody>(info);
    int flags = b.body->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK;
    if (palm) flags |= btCollisionObject::CF_KINEMATIC_OBJECT;
    if (b.children.empty()) flags |= btCollisionObject::CF_NO_CONTACT_RESPONSE;
    b.body->setCollisionFlags(flags);
    b.body->setActivationState(DISABLE_DEACTIVATION);
    b.body->setUserIndex(kHandGroup);
    if (palm) palm_body_ = bodies_.size();
    body_of_link_root_[k] = int(bodies_.size());
    bodies_.push_back(std::move(b));
  }
  for (HandBody& b : bodies_) b.body->setUserPointer(&b);
}

void HandRig::build_hinges() {
  const auto& joints = hand_.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const HandJoint& joint = joints[j];
    const int root_a = group_root_[std::size_t(joint.parent_link)];
    if (joint.child_link < 0 || group_root_[std::size_t(joint.child_link)] != joint.child_link ||
        root_a == joint.child_link)
      continue;  // rigid: inside one body
    HandBody& a = bodies_[std::size_t(body_of_link_root_[std::size_t(root_a)])];
    HandBody& b = bodies_[std::size_t(body_of_link_root_[std::size_t(joint.child_link)])];
    const std::vector<Eigen::Isometry3d> T_hand_link = hand_.link_poses(state_.joints());
    // The joint frame with Bullet's axis along the joint's, in A at the parent's side and in B
    // at the child's (where the child link frame is the joint frame moved by the joint value).
    const bool prismatic = joint.type == JointType::Prismatic;
    const Eigen::Vector3d frame_axis =
        prismatic ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    const Eigen::Isometry3d frame_a = a.T_hand_root.inverse() *
                                      T_hand_link[std::size_t(joint.parent_link)] * joint.origin *
                                      frame_along(frame_axis, joint.axis);
    const Eigen::Isometry3d frame_b = frame_along(frame_axis, joint.axis);
    FingerJoint h;
    h.joint = int(j);
    h.dof = joint.dof;
    const HandDof& dof = hand_.dofs()[std::size_t(joint.dof)];
    h.direction = dof.closing_sign * (joint.multiplier < 0 ? -1.0 : 1.0);
    if (prismatic) {
      h.max_effort = drive_.finger_force;
      h.stall_lag = drive_.linear_stall_lag;
      h.max_speed = kMaxSliderSpeed;
      // useLinearReferenceFrameA: the position is B's offset from A along the axis, the
      // joint value. The jaw turns about nothing: the angular range is closed.
      auto slider = std::make_unique<btSliderConstraint>(*a.body, *b.body, to_bt(frame_a),
                                                         to_bt(frame_b), true);
      slider->setLowerLinLimit(btScalar(joint.lower));
      slider->setUpperLinLimit(btScalar(joint.upper));
      slider->setLowerAngLimit(0.0f);
      slider->setUpperAngLimit(0.0f);
      h.slider = slider.get();
      h.constraint = std::move(slider);
    } else {
      h.max_effort = dof.joints.front() == int(j) ? drive_.proximal_torque : drive_.distal_torque;
      h.stall_lag = drive_.stall_lag;
      h.max_speed = kMaxJointSpeed;
      // useReferenceFrameA: the hinge angle is B's turn relative to A about the axis, the
      // joint value's sign.
      auto hinge = std::make_unique<btHingeConstraint>(*a.body, *b.body, to_bt(frame_a),
                                                       to_bt(frame_b), true);
      hinge->setLimit(btScalar(joint.lower), btScalar(joint.upper));
      h.hinge = hinge.get();
      h.constraint = std::move(hinge);
    }
    hinges_.push_back(std::move(h));
  }
}

void HandRig::add_to(btDiscreteDynamicsWorld& world) {
  for (HandBody& b : bodies_)
    world.addRigidBody(b.body.get(), kHandGroup, kTableGroup | kObjectGroup);
  for (FingerJoint& h : hinges_) world.addConstraint(h.constraint.get(), true);
}

void HandRig::remove_from(btDiscreteDynamicsWorld& world) {
  for (FingerJoint& h : hinges_) world.removeConstraint(h.constraint.get());
  for (HandBody& b : bodies_) world.removeRigidBody(b.body.get());
}

void HandRig::move_palm(const Eigen::Isometry3d& T_world_hand) {
  T_world_hand_ = T_world_hand;
  HandBody& palm = bodies_[palm_body_];
  palm.motion->setWorldTransform(to_bt(T_world_hand_ * palm.T_hand_root));
}

double HandRig::FingerJoint::value() const {
  return hinge ? double(hinge->getHingeAngle()) : double(slider->getLinearPos());
}

void HandRig::FingerJoint::drive(double velocity, double dt) {
  if (hinge) {
    // Bullet caps a hinge motor's impulse per step.
    hinge->enableAngularMotor(true, btScalar(velocity), btScalar(max_effort * dt));
  } else {
    // ... and a slider motor's force.
    slider->setPoweredLinMotor(true);
    slider->setTargetLinMotorVelocity(btScalar(velocity));
    slider->setMaxLinMotorForce(btScalar(max_effort));
  }
}

void HandRig::drive_hinges(double dt) {
  for (FingerJoint& h : hinges_) {
    const double target = state_.joints()[h.joint];
    h.drive(std::clamp(kServoGain * (target - h.value()), -h.max_speed, h.max_speed), dt);
  }
}

void HandRig::hold(double dt) { drive_hinges(dt); }

void HandRig::close(double dt, const std::vector<ObjectPush>& pushes) {
  const auto& joints = hand_.joints();
  for (std::size_t d = 0; d < hand_.dofs().size(); ++d) {
    if (dof_stalled_[d]) continue;
    const HandDof& dof = hand_.dofs()[d];
    if (drive_.senses_load()) {
      const bool loaded = closing_load(d, pushes) > drive_.stall_torque;
      dof_loaded_time_[d] = loaded ? dof_loaded_time_[d] + dt : 0.0;
      if (loaded && dof_loaded_time_[d] >= drive_.stall_time - 1e-9) {
        stall_loaded(d);
        continue;
      }
    }
    bool all_done = true;
    bool prismatic = false;
    for (const FingerJoint& h : hinges_) {
      if (h.dof != int(d)) continue;
      const HandJoint& joint = joints[std::size_t(h.joint)];
      prismatic = prismatic || h.slider != nullptr;
      const double target = state_.joints()[h.joint];
      const double lag = h.direction * (target - h.value());
      const bool blocked = lag > h.stall_lag;
      if (blocked && joint.breakaway && !state_.latched(h.joint)) state_.latch(hand_, h.joint);
      const double closed_end = h.direction > 0 ? joint.upper : joint.lower;
      all_done = all_done && (blocked || std::abs(target - closed_end) < 1e-12);
    }
    if (all_done) {
      dof_stalled_[d] = 1;
      continue;
    }
    const double speed = prismatic ? drive_.linear_closing_speed : drive_.closing_speed;
    const double next =
        std::clamp(dof_command_[d] + dof.closing_sign * speed * dt, dof.lower, dof.upper);
    if (next == dof_command_[d]) dof_stalled_[d] = 1;
    dof_command_[d] = next;
    state_.set_dof(hand_, int(d), next);
  }
  drive_hinges(dt);
}

double HandRig::closing_load(std::size_t d, const std::vector<ObjectPush>& pushes) const {
  const HandDof& dof = hand_.dofs()[d];
  if (dof.joints.empty()) return 0.0;
  const auto first = std::find_if(hinges_.begin(), hinges_.end(), [&](const FingerJoint& h) {
    return h.joint == dof.joints.front();
  });
  if (first == hinges_.end() || first->hinge == nullptr) return 0.0;
  const btTransform frame =
      first->hinge->getRigidBodyA().getCenterOfMassTransform() * first->hinge->getAFrame();
  const Eigen::Vector3d origin = to_eigen(frame.getOrigin());
  const Eigen::Vector3d axis = to_eigen(frame.getBasis().getColumn(2));
  double load = 0.0;
  for (const ObjectPush& push : pushes) {
    const bool moved_by_dof = std::any_of(dof.joints.begin(), dof.joints.end(), [&](int j) {
      return hand_.joints()[std::size_t(j)].child_link == push.link;
    });
    if (moved_by_dof) load -= first->direction * (push.point - origin).cross(push.force).dot(axis);
  }
  return load;
}

void HandRig::stall_loaded(std::size_t d) {
  const HandDof& dof = hand_.dofs()[d];
  dof_command_[d] =
      std::clamp(dof_command_[d] + dof.closing_sign * drive_.stall_lag, dof.lower, dof.upper);
  state_.set_dof(hand_, int(d), dof_command_[d]);
  dof_stalled_[d] = 1;
}

bool HandRig::all_stalled() const {
  return std::all_of(dof_stalled_.begin(), dof_stalled_.end(), [](char s) { return s != 0; });
}

const HandBody* HandRig::body_of(const btCollisionObject* object) const {
  if (object == nullptr || object->getUserIndex() != kHandGroup) return nullptr;
  return static_cast<const HandBody*>(object->getUserPointer());
}

std::vector<ObjectPush> object_pushes(btDispatcher& dispatcher, const HandRig& hand, double dt) {
  std::vector<ObjectPush> pushes;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const bool object_is_a = manifold->getBody0()->getUserIndex() == kObjectGroup;
    const bool object_is_b = manifold->getBody1()->getUserIndex() == kObjectGroup;
    if (object_is_a == object_is_b) continue;
    const HandBody* body = hand.body_of(object_is_a ? manifold->getBody1() : manifold->getBody0());
    if (body == nullptr) continue;
    for (int i = 0; i < manifold->getNumContacts(); ++i) {
      const btManifoldPoint& p = manifold->getContactPoint(i);
      if (p.getAppliedImpulse() <= 0) continue;
      const int child = object_is_a ? p.m_index1 : p.m_index0;
      ObjectPush push;
      push.link = (child >= 0 && std::size_t(child) < body->child_link.size())
                      ? body->child_link[std::size_t(child)]
                      : body->root_link;
      // m_normalWorldOnB points from B towards A: into the hand when the object is B.
      const Eigen::Vector3d into_hand = to_eigen(p.m_normalWorldOnB) * (object_is_a ? -1.0 : 1.0);
      push.point = to_eigen(object_is_a ? p.getPositionWorldOnB() : p.getPositionWorldOnA());
      push.force = into_hand * (double(p.getAppliedImpulse()) / dt);
      pushes.push_back(push);
    }
  }
  return pushes;
}

}  // namespace primgrasp::physics_detail
