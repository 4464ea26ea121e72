#pragma once
/// Volume, centre of mass and torque scale of a body.
#include <Eigen/Core>
#include <primgrasp/objects/triangle_mesh.hpp>

namespace primgrasp {

struct MassProperties {
  double volume = 0.0;                                       ///< m^3
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< uniform density
  /// Largest distance from the centre of mass to the surface (m): GraspIt!'s "max radius",
  /// the torque scale rho of the grasp wrench space.
  double max_radius = 0.0;
};

/// Of a closed, outward-oriented mesh, by the divergence theorem. Throws InputError when the
/// mesh is empty or its signed volume is not positive.
MassProperties mass_properties(const TriangleMesh& mesh);

}  // namespace primgrasp
