#pragma once
/// An object behind a nearer one is seen in parts (a box left and right of a can in front of
/// it; a lying can behind a box): the parts are separate Euclidean clusters with primitives of
/// one body. This finds such pairs so perception can make them one object again.
#include <Eigen/Core>
#include <optional>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/perception.hpp>
#include <utility>
#include <vector>

namespace primgrasp::perception {

/// Whether two primitives describe one body seen in two places: boxes whose axes agree within
/// 10 deg, whose tops lie within 1.5 cm of each other above `table` and which share one
/// vertical face plane (within 1.5 cm); or cylinders whose axes agree within 10 deg and lie on
/// one line (within 1.5 cm or half the radius), radii within 1 cm. Other pairs: false.
bool one_body(const Primitive& a, const Primitive& b, const Table& table);

/// The first pair (a < b) of `objects` that are parts of one body hidden in between: their best
/// primitives are one_body, and every point of the inner three fifths of the line between
/// their nearest points (a's point nearest b's centre, b's point nearest that) is hidden from
/// `viewpoint` by a third object's points. None when no pair is.
std::optional<std::pair<std::size_t, std::size_t>> occluded_parts(
    const Cloud& cloud, const std::vector<DetectedObject>& objects, const Table& table,
    const Eigen::Vector3d& viewpoint);

}  // namespace primgrasp::perception
