#pragma once
/// A grasp's numbers and orientation as the tables of `plan` and `compare` print them: without
/// rounding noise, and with the roll that tells apart grasps of the same approach.
#include <Eigen/Geometry>
#include <optional>
#include <primgrasp/objects/scene.hpp>
#include <string>

namespace primgrasp::cli {

/// Epsilon with 4 decimals; a positive epsilon below 1e-4 as "< 1e-4" (never "0.0000" beside
/// force closure), zero as "0".
std::string epsilon_text(double epsilon);

/// A hull volume with 3 significant digits ("2.31e-06"), zero as "0".
std::string volume_text(double volume);

/// The palm's roll about its approach (+z), degrees in (-180, 180]: the angle from the scene's
/// "up" (the table normal, else the frame's +z) projected across the approach to the palm's +x,
/// positive about the approach; for a vertical approach the reference is the frame's +x.
double roll_degrees(const Eigen::Isometry3d& palm_pose, const std::optional<Table>& table);

/// roll_degrees() with one decimal, without a negative zero ("0.0", never "-0.0").
std::string roll_text(const Eigen::Isometry3d& palm_pose, const std::optional<Table>& table);

}  // namespace primgrasp::cli
