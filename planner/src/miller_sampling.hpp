#pragma once
/// The sampling units of Miller's candidates that the candidate generators share: lengths
/// floored in GraspIt!'s millimetre units, the azimuth count of a solid of revolution and its
/// azimuth-0 direction.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace primgrasp {

/// floor(length in mm / unit_mm), GraspIt!'s (int)(x / unit) on millimetres. The 1e-9 keeps a
/// length such as 0.1 m from flooring to 0 through roundoff.
int floor_mm(double length_m, double unit_mm);

/// Miller's azimuth count S of a solid of revolution of `radius` (m) at density `mode` 1, 2
/// or 3 (CandidateRequest's table): 4 per 100 mm + 4, 8 per 100 mm + 8, 16 per 50 mm + 16.
int azimuth_steps(int mode, double radius);

/// The sampling frame's x projected perpendicular to the unit axis (its y when x is within
/// about 25 deg of the axis): the azimuth-0 direction of solids of revolution.
Eigen::Vector3d azimuth_zero(const Eigen::Matrix3d& frame, const Eigen::Vector3d& axis);

}  // namespace primgrasp
