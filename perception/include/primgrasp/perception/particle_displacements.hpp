#pragma once
/// The particle filter's particles (PrimitiveTracker::particles()) as rigid displacements of
/// their object's estimate: the samples of the belief about each object's pose that the robust
/// scoring (planner RobustnessRequest::particles) executes a grasp against.
#include <Eigen/Geometry>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/perception/primitive_tracker.hpp>
#include <vector>

namespace primgrasp::perception {

/// The rigid displacement T (p -> T p) that moves `estimate` onto `particle`, a primitive of
/// the same type: exactly the identity when their poses are equal bit for bit; else the one
/// of the least rotation for what a type leaves free (a sphere: a translation; a cylinder or
/// a cone: the turn of its axis onto the other's, a cylinder's axis taken either way round; a
/// box or a plane patch: its whole frame). Sizes are not a pose: a particle's size is left to
/// its own primitive. Throws InputError when the types differ.
Eigen::Isometry3d displacement_between(const Primitive& estimate, const Primitive& particle);

/// Per object of to_scene(result) (objects without primitives left out, the same order), the
/// particles of its estimate's group (primitives[0]) in `tracker` as displacements of the
/// estimate (displacement_between()), in the tracker's order; equally weighted after the
/// resampling of each view. `tracker`: the one that produced `result` (track_views()).
std::vector<std::vector<Eigen::Isometry3d>> estimate_particle_displacements(
    const TrackingResult& result, const PrimitiveTracker& tracker);

}  // namespace primgrasp::perception
