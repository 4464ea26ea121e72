#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/particle_displacements.hpp>
#include <type_traits>

namespace primgrasp::perception {

namespace {

/// p -> to + R (p - from): a turn R about `from` that carries `from` to `to`.
Eigen::Isometry3d turn_and_shift(const Eigen::Matrix3d& R, const Eigen::Vector3d& from,
                                 const Eigen::Vector3d& to) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = to - R * from;
  return T;
}

/// The least turn of unit `a` onto unit `b`.
Eigen::Matrix3d least_turn(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

/// A plane patch's frame (x_axis, normal x x_axis, normal) as columns.
Eigen::Matrix3d patch_frame(const PlanePatch& p) {
  Eigen::Matrix3d F;
  F.col(0) = p.x_axis;
  F.col(1) = p.normal.cross(p.x_axis);
  F.col(2) = p.normal;
  return F;
}

Eigen::Isometry3d displacement(const Sphere& e, const Sphere& p) {
  return turn_and_shift(Eigen::Matrix3d::Identity(), e.center, p.center);
}
Eigen::Isometry3d displacement(const Cylinder& e, const Cylinder& p) {
  // A cylinder is the same body with its axis reversed: turn onto the nearer direction.
  const Eigen::Vector3d axis = e.axis.dot(p.axis) < 0.0 ? Eigen::Vector3d(-p.axis) : p.axis;
  return turn_and_shift(least_turn(e.axis, axis), e.center, p.center);
}
Eigen::Isometry3d displacement(const Cone& e, const Cone& p) {
  return turn_and_shift(least_turn(e.axis, p.axis), e.apex, p.apex);
}
Eigen::Isometry3d displacement(const Box& e, const Box& p) {
  const Eigen::Matrix3d R = (p.orientation * e.orientation.conjugate()).toRotationMatrix();
  return turn_and_shift(R, e.center, p.center);
}
Eigen::Isometry3d displacement(const PlanePatch& e, const PlanePatch& p) {
  return turn_and_shift(patch_frame(p) * patch_frame(e).transpose(), e.center, p.center);
}

bool same_pose(const Sphere& e, const Sphere& p) { return e.center == p.center; }
bool same_pose(const Cylinder& e, const Cylinder& p) {
  return e.center == p.center && e.axis == p.axis;
}
bool same_pose(const Cone& e, const Cone& p) { return e.apex == p.apex && e.axis == p.axis; }
bool same_pose(const Box& e, const Box& p) {
  return e.center == p.center && e.orientation.coeffs() == p.orientation.coeffs();
}
bool same_pose(const PlanePatch& e, const PlanePatch& p) {
  return e.center == p.center && e.normal == p.normal && e.x_axis == p.x_axis;
}

}  // namespace

Eigen::Isometry3d displacement_between(const Primitive& estimate, const Primitive& particle) {
  if (estimate.index() != particle.index())
    throw InputError("particle displacement: a " + type_name(particle) + " particle of a " +
                     type_name(estimate) + " estimate");
  return std::visit(
      [&](const auto& e) -> Eigen::Isometry3d {
        const auto& p = std::get<std::decay_t<decltype(e)>>(particle);
        return same_pose(e, p) ? Eigen::Isometry3d::Identity() : displacement(e, p);
      },
      estimate);
}

std::vector<std::vector<Eigen::Isometry3d>> estimate_particle_displacements(
    const TrackingResult& result, const PrimitiveTracker& tracker) {
  std::vector<std::vector<Eigen::Isometry3d>> displacements;
  for (const TrackedObject& object : result.objects) {
    if (object.primitives.empty()) continue;  // as to_scene()
    const TrackedPrimitive& estimate = object.primitives.front();
    displacements.emplace_back();
    for (const Primitive& particle : tracker.particles(estimate.group))
      displacements.back().push_back(displacement_between(estimate.primitive, particle));
  }
  return displacements;
}

}  // namespace primgrasp::perception
