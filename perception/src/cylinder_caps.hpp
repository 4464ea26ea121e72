#pragma once
/// The flat end of a can is the cap of its cylinder, not a separate plane (docs/design.md 3.5, the
/// choice between competing shapes): a plane patch normal to a cylinder's axis, centred on the
/// axis within the radius, at one end of the cylinder, joins it.
#include <primgrasp/objects/primitives.hpp>

namespace primgrasp::perception {

/// True when `patch` is a cap of `cylinder`: normal within `angle` (rad) of the axis, centre
/// within the radius of the axis, and within `gap` (m) of one end along the axis.
bool is_cylinder_cap(const Cylinder& cylinder, const PlanePatch& patch, double angle, double gap);

/// The cylinder extended along its axis to reach the cap (height and centre; axis and radius
/// unchanged).
Cylinder with_cap(const Cylinder& cylinder, const PlanePatch& cap);

}  // namespace primgrasp::perception
