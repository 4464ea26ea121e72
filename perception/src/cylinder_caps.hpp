#pragma once
/// The flat end of a can is the cap of its cylinder, not a separate plane (docs/design.md 3.5, the
/// choice between competing shapes): a plane patch normal to a cylinder's axis, centred on the
/// axis within the radius, at one end of the cylinder, joins it.
#include <primgrasp/objects/primitives.hpp>
#include <vector>

namespace primgrasp::perception {

/// True when `patch` is a cap of `cylinder`: normal within `angle` (rad) of the axis, centre
/// within the radius of the axis, and within `gap` (m) of one end along the axis.
bool is_cylinder_cap(const Cylinder& cylinder, const PlanePatch& patch, double angle, double gap);

/// True when `patch` (its inlier `points`) is a cap of `cylinder` of which something standing on
/// it hides a part (a tin stacked on a tin): normal within `angle` of the axis, within `gap` of
/// one end, spanning at least 0.7 of the diameter, and at least 95 % of its points within the
/// radius + `gap` of the axis (a lid does not reach beyond its can).
bool is_hidden_cylinder_cap(const Cylinder& cylinder, const PlanePatch& patch,
                            const std::vector<Eigen::Vector3d>& points, double angle, double gap);

/// The cylinder extended along its axis to reach the cap (height and centre; axis and radius
/// unchanged).
Cylinder with_cap(const Cylinder& cylinder, const PlanePatch& cap);

}  // namespace primgrasp::perception
