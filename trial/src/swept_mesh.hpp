#pragma once
/// Closed triangle meshes swept through a sequence of cross-sections (rings): solids of
/// revolution, prisms, tubes whose section changes along their length.
#include <Eigen/Core>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <vector>

namespace primgrasp::trial {

/// One cross-section of a swept solid: a closed polygon (counter-clockwise seen from the
/// side the sweep continues to, i.e. about the sweep direction by the right-hand rule), or a
/// single point, a pole, that closes the solid at an end.
using Ring = std::vector<Eigen::Vector3d>;

/// The solid through `rings` in order: consecutive full rings are joined by quads (two
/// triangles), a pole by a fan. The first and the last ring must be poles, every other ring
/// must be a full ring with the same number of points (>= 3), and no two consecutive rings may
/// be poles. The result is closed and outward-oriented (checked: the signed volume must come
/// out positive). Throws std::invalid_argument naming the rule broken.
TriangleMesh sweep_rings(const std::vector<Ring>& rings);

/// An ellipse of `segments` points about `center` in the plane spanned by the unit vectors
/// `u` and `v`: center + a cos(t) u + b sin(t) v, t = 2 pi k / segments (counter-clockwise
/// about u x v). a, b > 0.
Ring ellipse_ring(const Eigen::Vector3d& center, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                  double a, double b, int segments);

/// A station of a solid of revolution about +z, or of a tube with elliptic sections.
struct EllipseStation {
  double t = 0.0;     ///< position along the sweep axis (m)
  double a = 0.0;     ///< semi-axis along the section's first axis (m); a = b = 0: a pole
  double b = 0.0;     ///< semi-axis along the section's second axis (m)
  double lift = 0.0;  ///< offset of the section's centre along its second axis (m)
};

/// The solid swept along `axis` through `stations` (t not decreasing: two stations at one t
/// make a flat annulus or, with a pole, a flat cap; first and last a pole):
/// each station an ellipse centred at origin + t axis + lift v with semi-axes a along `u`
/// and b along `v`, where (u, v, axis) is right-handed. Throws std::invalid_argument as
/// sweep_rings does, or when t decreases.
TriangleMesh sweep_ellipses(const std::vector<EllipseStation>& stations,
                            const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                            const Eigen::Vector3d& u, int segments);

}  // namespace primgrasp::trial
