#pragma once
/// Exact volume moments of a union of coaxial solids of revolution: spheres centred on one
/// line, cylinders and cone frusta along it (the bottle, the cuddly toy, the creme tube).
/// Such a union is itself a solid of revolution with the radius profile r(z) = max_i r_i(z)
/// along the line, so its moments are 1-D integrals over z. Every member's r(z)^2 is a
/// quadratic in z (a cylinder's a constant, a cone's the square of a line, a sphere's
/// R^2 - (z - z_c)^2), so between the breakpoints (where members start, end or their profiles
/// cross) every integrand is a polynomial of degree at most 4, which 3-point Gauss-Legendre
/// integrates exactly.
#include <Eigen/Core>
#include <optional>
#include <primgrasp/objects/primitives.hpp>
#include <vector>

namespace primgrasp {

/// Volume moments of a solid of unit density.
struct SolidMoments {
  double volume = 0.0;                                 ///< m^3
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< m
  /// Inertia tensor about the centroid per unit density (m^5): times mass / volume gives
  /// kg m^2.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// A line in space.
struct Line {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< unit
};

/// How far off one line the members of a coaxial union may lie, relative to the size of the
/// union (the diagonal of its bounds): every axis end of a cylinder or cone and every sphere
/// centre within this times the size of the common axis. Off-axis by that much changes the
/// volume by about that relative amount, far below the overlap integrator's 2e-5.
inline constexpr double kCoaxialTolerance = 1e-9;

/// The line every primitive is a solid of revolution about, when each is a sphere, a cylinder
/// or a cone and all lie on one line within kCoaxialTolerance; std::nullopt otherwise (any
/// box or plane patch, a tilted or shifted axis, no primitive). Spheres alone: the line
/// through their centres (along z when they share one centre).
std::optional<Line> common_axis(const std::vector<Primitive>& primitives);

/// The exact moments of the union of `primitives` (overlaps counted once), when common_axis()
/// finds their axis; std::nullopt otherwise.
std::optional<SolidMoments> coaxial_union_moments(const std::vector<Primitive>& primitives);

}  // namespace primgrasp
