#pragma once
/// A robot's positioning error applied to a planned grasp: what the trial adds to the grasp it
/// executes, and what verified selection samples to ask how a grasp fares when the robot
/// misses it.
#include <Eigen/Geometry>
#include <cstdint>
#include <primgrasp/planner/plan.hpp>

namespace primgrasp {

/// The robot's positioning error added to a planned grasp before it is executed: a
/// translation of exactly `distance` along a uniformly random direction and a rotation by
/// exactly `angle` about a uniformly random axis through the palm centre: the error bound a
/// robot of the thesis's accuracy reaches, in its worst direction somewhere among the trials.
struct PositioningError {
  double distance = 0.005;             ///< m, >= 0
  double angle = 0.03490658503988659;  ///< rad (2 deg), >= 0
};

/// The grasp with `error` applied: the palm translated by error.distance along `direction`
/// and rotated by error.angle about `axis` through the palm centre (both unit). The contacts
/// stay where they were planned (they describe the plan, not the execution).
PlannedGrasp with_positioning_error(const PlannedGrasp& grasp, const PositioningError& error,
                                    const Eigen::Vector3d& direction, const Eigen::Vector3d& axis);

/// with_positioning_error() in a direction and about an axis drawn uniformly on the unit
/// sphere from std::mt19937_64(seed) (the direction first): the same grasp for the same seed
/// on every platform (the draw uses the generator's raw bits, not a standard distribution).
PlannedGrasp with_sampled_positioning_error(const PlannedGrasp& grasp,
                                            const PositioningError& error, std::uint64_t seed);

}  // namespace primgrasp
