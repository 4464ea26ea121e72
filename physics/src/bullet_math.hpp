#pragma once
/// Conversions between Eigen (double, primgrasp's types) and Bullet (the single-precision build).
#include <LinearMath/btTransform.h>

#include <Eigen/Geometry>

namespace primgrasp::physics_detail {

inline btVector3 to_bt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}

inline Eigen::Vector3d to_eigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

inline btTransform to_bt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return btTransform(
      btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
      to_bt(Eigen::Vector3d(T.translation())));
}

inline Eigen::Isometry3d to_eigen(const btTransform& T) {
  const btQuaternion q = T.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = to_eigen(T.getOrigin());
  return out;
}

}  // namespace primgrasp::physics_detail
