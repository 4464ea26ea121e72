#pragma once
// Seeded random grasps (contact sets and their wrench-space request) for the property tests of
// the grasp wrench space: the one generator of the wrench-space, hull-volume and min-norm tests.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <primgrasp/planner/wrench_space.hpp>
#include <random>
#include <vector>

#include "support/random_primitives.hpp"

namespace primgrasp::testing {

/// Where the contacts of a random grasp lie; normals point outwards.
enum class GraspShape {
  /// On a sphere of radius 5 cm about the origin, the centre of mass 1 cm off the centre (so
  /// the lever arms p - c are not along the normals).
  Sphere,
  /// On the side of a cylinder (radius 3.5 cm, height 10 cm, axis z): horizontal normals.
  CylinderSide,
  /// On random faces of a 6 x 4 x 10 cm box.
  Box,
  /// On the four side faces of that box at height 0: coplanar normals (degenerate hulls).
  BoxInOnePlane,
  /// On the circle of radius 3.5 cm at height 0 (a cylinder grasped in one plane).
  Ring,
  /// On that circle, every second contact raised or lowered by up to 2 cm.
  StaggeredRing,
};

/// The shapes in declaration order, for cycling through them: kGraspShapes[trial % 4].
inline constexpr std::array<GraspShape, 6> kGraspShapes = {
    GraspShape::Sphere,        GraspShape::CylinderSide, GraspShape::Box,
    GraspShape::BoxInOnePlane, GraspShape::Ring,         GraspShape::StaggeredRing};

struct RandomGrasp {
  std::vector<Contact> contacts;
  WrenchSpaceRequest request;  ///< centre of mass and max_radius of the shape, else defaults
};

/// `count` contacts with friction `mu` on `shape`, drawn from `rng`.
inline RandomGrasp random_grasp(std::mt19937_64& rng, GraspShape shape, int count, double mu) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d half(0.03, 0.02, 0.05);  // the box
  RandomGrasp grasp;
  for (int i = 0; i < count; ++i) {
    Contact contact;
    contact.mu = mu;
    switch (shape) {
      case GraspShape::Sphere:
        contact.normal = random_unit(rng);
        contact.position = 0.05 * contact.normal;
        break;
      case GraspShape::CylinderSide: {
        const double angle = 2.0 * M_PI * unit(rng);
        contact.normal = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
        contact.position =
            0.035 * contact.normal + Eigen::Vector3d(0.0, 0.0, 0.1 * unit(rng) - 0.05);
        break;
      }
      case GraspShape::Box:
      case GraspShape::BoxInOnePlane: {
        const bool in_plane = shape == GraspShape::BoxInOnePlane;
        const int face = in_plane ? i % 4 : static_cast<int>(6 * unit(rng)) % 6;
        const int axis = in_plane ? (face / 2 == 0 ? 0 : 1) : face / 2;
        const double sign = face % 2 == 0 ? 1.0 : -1.0;
        contact.normal = sign * Eigen::Vector3d::Unit(axis);
        for (int d = 0; d < 3; ++d) contact.position(d) = half(d) * (2.0 * unit(rng) - 1.0);
        if (in_plane) contact.position.z() = 0.0;
        contact.position(axis) = sign * half(axis);
        break;
      }
      case GraspShape::Ring:
      case GraspShape::StaggeredRing: {
        const double angle = 2.0 * M_PI * unit(rng);
        contact.normal = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
        const double height =
            shape == GraspShape::StaggeredRing ? 0.04 * (unit(rng) - 0.5) * (i % 2) : 0.0;
        contact.position = 0.035 * contact.normal + Eigen::Vector3d(0.0, 0.0, height);
        break;
      }
    }
    grasp.contacts.push_back(contact);
  }
  switch (shape) {
    case GraspShape::Sphere:
      grasp.request.center_of_mass = 0.01 * random_unit(rng);
      grasp.request.max_radius = 0.06;
      break;
    case GraspShape::CylinderSide:
      grasp.request.max_radius = std::hypot(0.035, 0.05);
      break;
    case GraspShape::Box:
    case GraspShape::BoxInOnePlane:
      grasp.request.max_radius = half.norm();
      break;
    case GraspShape::Ring:
    case GraspShape::StaggeredRing:
      grasp.request.max_radius = 0.05;
      break;
  }
  return grasp;
}

}  // namespace primgrasp::testing
