#pragma once
/// Object points (docs/design.md 3.3, thesis 4.1.2): the points inside the polygonal prism over the
/// convex hull of the table, between a minimum and a maximum height above it.
#include <vector>

#include "table_plane.hpp"

namespace primgrasp::perception {

/// Cloud indices of the valid points above the table (pcl::ConvexHull of the table samples,
/// pcl::ExtractPolygonalPrismData), heights in metres along the table normal.
std::vector<int> points_above_table(const Cloud& cloud, const std::vector<int>& valid,
                                    const TableDetection& table, double min_height,
                                    double max_height);

}  // namespace primgrasp::perception
