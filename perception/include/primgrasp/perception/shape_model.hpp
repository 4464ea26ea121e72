#pragma once
/// One infinite shape of the shape search, whichever its type, and what all types share:
/// distance, normal, support (thesis 4.2.1) and rigid motion.
#include <Eigen/Geometry>
#include <primgrasp/perception/cone_model.hpp>
#include <primgrasp/perception/cylinder_model.hpp>
#include <primgrasp/perception/plane_model.hpp>
#include <primgrasp/perception/sphere_model.hpp>
#include <string>
#include <variant>

namespace primgrasp::perception {

/// Ordered by complexity (number of parameters): a later type must explain clearly more
/// points to replace an earlier one (PerceptionRequest::complexity_margin).
using ShapeModel = std::variant<PlaneModel, SphereModel, CylinderModel, ConeModel>;

enum class ShapeType { Plane = 0, Sphere = 1, Cylinder = 2, Cone = 3 };

inline ShapeType shape_type(const ShapeModel& shape) {
  return static_cast<ShapeType>(shape.index());
}
std::string shape_type_name(ShapeType type);

double signed_distance(const ShapeModel& shape, const Eigen::Vector3d& p);
Eigen::Vector3d surface_normal(const ShapeModel& shape, const Eigen::Vector3d& p);

/// Thesis 4.2.1: p supports the shape when |distance| < inlier_distance and the angle between its
/// normal n and the surface normal (either sign: PCA normals have no reliable side) is below
/// alpha, given as cos_alpha = cos(alpha).
template <typename Model>
inline bool supports(const Model& model, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                     double inlier_distance, double cos_alpha) {
  if (std::abs(signed_distance(model, p)) >= inlier_distance) return false;
  return std::abs(surface_normal(model, p).dot(n)) >= cos_alpha;
}

/// The same shape moved by the rigid transform T_new_old.
ShapeModel transformed(const ShapeModel& shape, const Eigen::Isometry3d& T_new_old);

}  // namespace primgrasp::perception
