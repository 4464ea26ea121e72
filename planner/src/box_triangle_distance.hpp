#pragma once
/// The exact distance between a box and a triangle, by closest features: the cheap leaf test
/// of ContactWorld's mesh descent (several times faster than FCL's GJK, and exact rather than
/// within GJK's tolerance).
#include <Eigen/Core>
#include <limits>

namespace primgrasp {

/// The nearest points of a box and a triangle, in the box's frame.
struct BoxTriangleNearest {
  double distance = 0.0;                                  ///< m, >= 0; 0 when they intersect
  Eigen::Vector3d on_box = Eigen::Vector3d::Zero();       ///< box frame
  Eigen::Vector3d on_triangle = Eigen::Vector3d::Zero();  ///< box frame
};

/// A lower bound (m) of the distance between the box [-half, half] (its own frame) and the
/// triangle a b c (the box's frame): the largest gap between their projections on the 13
/// separating axes of the pair (the box's 3 axes, the triangle's normal, the 9 cross products
/// of box axes and triangle edges). <= 0 exactly when they intersect (the separating axis
/// theorem; then some value <= 0, not necessarily the largest); equal to the distance when
/// the nearest features are face-face or edge-edge.
/// `enough`: it returns as soon as some axis shows a gap >= enough (that gap: a lower bound,
/// not necessarily the largest); +inf: always the largest.
double box_triangle_gap(const Eigen::Vector3d& half, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        double enough = std::numeric_limits<double>::infinity());

/// The exact distance and nearest points of the box [-half, half] and the triangle a b c (box
/// frame). When they intersect: distance 0 and both points the triangle's centroid.
BoxTriangleNearest box_triangle_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& a,
                                         const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// The same for a pair already known to be disjoint (box_triangle_gap(...) > 0), skipping the
/// intersection test. A pair that intersects gets a wrong, positive answer.
/// `beyond` (m): when the distance is no less than it, the answer may be any distance no less
/// than it (+inf included), its points meaningless, which spares work on a triangle farther
/// than the nearest found so far; +inf: always exact.
BoxTriangleNearest disjoint_box_triangle_distance(
    const Eigen::Vector3d& half, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
    const Eigen::Vector3d& c, double beyond = std::numeric_limits<double>::infinity());

}  // namespace primgrasp
