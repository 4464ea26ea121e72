#pragma once
/// Primitives that describe the object their points come from: none larger than the points
/// allow, and a face seen from above as the box standing under it.
#include <Eigen/Core>
#include <optional>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <vector>

namespace primgrasp::perception {

/// True when `primitive` is larger than `object_points` allow (plus `margin` m): a sphere's
/// diameter, or a plane's or cylinder's length, beyond the diagonal of the points' box (a ball
/// half hidden still fits in it); a cylinder's or cone's diameter beyond 1.05 times the points'
/// largest extent across its axis (a camera sees about half of a round body, whose chord is
/// then its diameter). Boxes are bounded by construction.
bool is_phantom(const Primitive& primitive, const std::vector<Eigen::Vector3d>& object_points,
                double margin);

/// The box one seen face belongs to, for an object seen by faces alone: a face seen from above
/// (normal within `standing_angle` rad of the table normal) is its top, a side face (normal
/// within it of horizontal) its front; its other extents are those of `object_points` (robust
/// 0.5-99.5 % percentiles); it reaches down to the table when its points' lowest is within
/// `max_table_gap` m of it (a top face always does: seen from above, the object stands).
/// A slanted face (neither) is the front of the box behind it, in the face's own frame.
std::optional<Box> box_of_face(const PlanePatch& face,
                               const std::vector<Eigen::Vector3d>& object_points,
                               const Table& table, double standing_angle, double max_table_gap);

/// `box` widened across the table, never narrowed, to the robust 0.5-99.5 % extent of
/// `low_points` (the object's points below the object points' floor, as a lying tube's flat
/// end) on each side they overhang by more than 3 mm (less is the noise of its own sides), when
/// it stands on `table` (an axis within `standing_angle` rad of the table normal, its
/// bottom within `max_table_gap` m of the table); its height is kept. Otherwise `box` itself.
Box widened_over_low_points(const Box& box, const std::vector<Eigen::Vector3d>& low_points,
                            const Table& table, double standing_angle, double max_table_gap);

/// The box of `points` standing on `table`, its first axis `across` made horizontal, its
/// vertical axis the table normal; its extents are the points' robust 0.5-99.5 % percentiles,
/// except that `bound` (when given) is its top (bound_is_top) or its far side along `across`
/// (up . x or across . x, m), and that it reaches down to the table when the points' lowest is
/// within `max_table_gap` m of it or its top is bounded. nullopt when it is empty.
std::optional<Box> standing_box(const std::vector<Eigen::Vector3d>& points, const Table& table,
                                const Eigen::Vector3d& across, std::optional<double> bound,
                                bool bound_is_top, double max_table_gap);

/// How far (m) the primitive reaches below the table's surface: its lowest point's depth
/// under it, negative when it stays above. An object rests on the table, so a primitive that
/// reaches well below it (the cylinder of a flat case whose axis lies under the table, a cone
/// tilted into it) does not describe its object.
double depth_below_table(const Primitive& primitive, const Table& table);

/// True when at least `fraction` of `points` lie over the face's rectangle grown by `margin`
/// m and not beyond the face outward by more than `margin`: the rounded edges and slanted
/// sides of the body the face is the front or the top of.
bool within_footprint(const PlanePatch& face, const std::vector<Eigen::Vector3d>& points,
                      double margin, double fraction);

}  // namespace primgrasp::perception
