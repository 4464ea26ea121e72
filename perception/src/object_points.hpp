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

/// The spread of the table's own points about its plane (m): 1.4826 x the median absolute height
/// of the table samples, the standard deviation of Gaussian noise, robust to the few object
/// points among the samples. 0 without samples.
double table_height_spread(const Cloud& cloud, const TableDetection& table);

/// Per object of `objects` (cloud indices), the valid points between `floor` and `ceiling` m
/// above the table that a chain of steps of at most `step` m links to that object's points: the
/// parts of an object lower than the object points' floor (the flat crimped end of a lying
/// tube), which are too few and too flat for a shape but show how far the object reaches. A
/// point within reach of two objects goes to the one whose points or chain reach it in fewer
/// steps (the nearer object's points on the first step). Indices ascending.
std::vector<std::vector<int>> low_points_of_objects(const Cloud& cloud,
                                                    const std::vector<int>& valid,
                                                    const Table& table,
                                                    const std::vector<std::vector<int>>& objects,
                                                    double floor, double ceiling, double step);

}  // namespace primgrasp::perception
