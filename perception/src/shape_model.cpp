#include <primgrasp/perception/shape_model.hpp>

namespace primgrasp::perception {

std::string shape_type_name(ShapeType type) {
  switch (type) {
    case ShapeType::Plane:
      return "plane";
    case ShapeType::Sphere:
      return "sphere";
    case ShapeType::Cylinder:
      return "cylinder";
    case ShapeType::Cone:
      return "cone";
  }
  return "unknown";
}

double signed_distance(const ShapeModel& shape, const Eigen::Vector3d& p) {
  return std::visit([&](const auto& model) { return signed_distance(model, p); }, shape);
}

Eigen::Vector3d surface_normal(const ShapeModel& shape, const Eigen::Vector3d& p) {
  return std::visit([&](const auto& model) { return surface_normal(model, p); }, shape);
}

ShapeModel transformed(const ShapeModel& shape, const Eigen::Isometry3d& T_new_old) {
  const Eigen::Matrix3d R = T_new_old.linear();
  struct Visitor {
    const Eigen::Isometry3d& T;
    const Eigen::Matrix3d& R;
    ShapeModel operator()(const PlaneModel& m) const {
      PlaneModel out;
      out.normal = R * m.normal;
      out.offset = m.offset - out.normal.dot(T.translation());
      return out;
    }
    ShapeModel operator()(const SphereModel& m) const {
      return SphereModel{T * m.center, m.radius};
    }
    ShapeModel operator()(const CylinderModel& m) const {
      return CylinderModel{T * m.point, R * m.axis, m.radius};
    }
    ShapeModel operator()(const ConeModel& m) const {
      return ConeModel{T * m.apex, R * m.axis, m.half_angle};
    }
  };
  return std::visit(Visitor{T_new_old, R}, shape);
}

}  // namespace primgrasp::perception
