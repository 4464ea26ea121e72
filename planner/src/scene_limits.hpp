#pragma once
// The bounds plan() holds a scene to (primgrasp/objects/limits.hpp), checked before any work:
// a radius of 1e308 or 10,000 primitives would plan for minutes and then run out of memory.
#include <primgrasp/objects/object.hpp>

namespace primgrasp::planner_detail {

/// Smallest extent of an object plan() grasps (m): below it the grasp quality's torque scale
/// (the object's max radius) is not a usable number.
inline constexpr double kMinObjectExtent = 1e-6;

/// Throws InputError "object <i> '<name>': <problem>" for an object with more than
/// kMaxPrimitivesPerObject primitives, or whose geometry reaches beyond kMaxSceneExtent from the
/// origin or spans less than kMinObjectExtent.
void check_object_limits(const Object& object, std::size_t index);

}  // namespace primgrasp::planner_detail
