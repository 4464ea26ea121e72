#pragma once
/// Sizes of the infinite shapes (docs/design.md 3.6, thesis 4.2.6): the bounded primitive that the
/// inliers span.
#include <optional>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/shape_model.hpp>
#include <vector>

namespace primgrasp::perception {

struct SizeOptions {
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  ///< plane normals face it
  std::optional<Table> table;    ///< for extending standing shapes down to it
  double standing_angle = 0.26;  ///< rad; an axis this close to the table normal is standing
  double max_table_gap = 0.02;   ///< m; a standing shape whose lower end is this close reaches it
};

/// Cylinder: height = extent of the inliers along the axis, centre its middle; cone: offset and
/// height from the apex likewise; plane: width/height/centre = extent in its own frame (x_axis
/// the inliers' main direction); sphere as is. Axes of cylinders point away from the table
/// (or, without one, to the viewpoint's side); plane normals point to the viewpoint.
Primitive bounded_primitive(const ShapeModel& shape, const std::vector<Eigen::Vector3d>& inliers,
                            const SizeOptions& options);

}  // namespace primgrasp::perception
