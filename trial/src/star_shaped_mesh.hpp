#pragma once
/// Closed triangle meshes of star-shaped solids: every ray from a centre leaves the solid once,
/// so the surface is a radius per direction, sampled on a subdivided icosahedron.
#include <Eigen/Core>
#include <functional>
#include <primgrasp/objects/triangle_mesh.hpp>

namespace primgrasp::trial {

/// The unit sphere as a subdivided icosahedron: 10 * 4^subdivisions + 2 vertices,
/// 20 * 4^subdivisions triangles, outward. subdivisions in 0..7.
TriangleMesh icosphere(int subdivisions);

/// Distance (m, > 0) from the centre to the surface along a unit direction.
using RadialFunction = std::function<double(const Eigen::Vector3d& direction)>;

/// The star-shaped solid's surface: each vertex of icosphere(subdivisions) moved to
/// center + radius(d) d. Closed and outward because the sphere's triangles keep their order.
/// Throws std::invalid_argument when a radius is not finite and positive.
TriangleMesh star_shaped_mesh(const RadialFunction& radius, const Eigen::Vector3d& center,
                              int subdivisions);

/// Where the ray center + t d (d unit) leaves the convex set {p : inside(p)}, for a centre
/// inside it and t_max outside: bisection to 1e-9 m. For solids without a closed-form ray exit.
double ray_exit_by_bisection(const std::function<bool(const Eigen::Vector3d&)>& inside,
                             const Eigen::Vector3d& center, const Eigen::Vector3d& direction,
                             double t_max);

}  // namespace primgrasp::trial
