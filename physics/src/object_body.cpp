#include "object_body.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/overloaded.hpp>

#include "bullet_math.hpp"
#include "convex_decomposition.hpp"

namespace primgrasp::physics_detail {

namespace {

/// One convex piece before it joins the compound: its shape with its own frame at its centre.
struct Piece {
  std::unique_ptr<btCollisionShape> shape;
  Eigen::Isometry3d T_object_piece = Eigen::Isometry3d::Identity();
  double volume = 0.0;  ///< m^3
};

/// A frame at `center` whose z is `axis`.
Eigen::Isometry3d frame_along(const Eigen::Vector3d& center, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized())
                   .toRotationMatrix();
  T.translation() = center;
  return T;
}

/// A hull piece of `points` (object frame), its frame at their mean so that Bullet's inertia of
/// the hull (its bounding box about the shape origin) is taken about the piece's middle.
Piece hull_piece(const std::vector<Eigen::Vector3d>& points, double volume) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= double(points.size());
  auto hull = std::make_unique<btConvexHullShape>();
  for (const Eigen::Vector3d& p : points) hull->addPoint(to_bt(Eigen::Vector3d(p - mean)), false);
  hull->recalcLocalAabb();
  hull->setMargin(btScalar(kShapeMargin));
  Piece piece;
  piece.shape = std::move(hull);
  piece.T_object_piece.translation() = mean;
  piece.volume = volume;
  return piece;
}

Piece cone_piece(const Cone& cone) {
  constexpr int kRimPoints = 48;
  const Eigen::Isometry3d T = frame_along(cone.apex, cone.axis);
  std::vector<Eigen::Vector3d> points;
  const double t_near = cone.offset, t_far = cone.offset + cone.height;
  const double r_near = t_near * std::tan(cone.half_angle),
               r_far = t_far * std::tan(cone.half_angle);
  for (int i = 0; i < kRimPoints; ++i) {
    const double a = 2.0 * M_PI * i / kRimPoints;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    if (r_near > 0.0)
      points.push_back(T * Eigen::Vector3d(r_near * radial + t_near * Eigen::Vector3d::UnitZ()));
    points.push_back(T * Eigen::Vector3d(r_far * radial + t_far * Eigen::Vector3d::UnitZ()));
  }
  if (r_near <= 0.0) points.push_back(cone.apex);
  const double volume =
      M_PI * cone.height / 3.0 * (r_near * r_near + r_near * r_far + r_far * r_far);
  return hull_piece(points, volume);
}

Piece primitive_piece(const Primitive& primitive) {
  return std::visit(
      Overloaded{
          [](const Sphere& s) {
            Piece p;
            p.shape = std::make_unique<btSphereShape>(btScalar(s.radius));
            p.T_object_piece.translation() = s.center;
            p.volume = 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
            return p;
          },
          [](const Cylinder& c) {
            Piece p;
            p.shape = std::make_unique<btCylinderShapeZ>(
                btVector3(btScalar(c.radius), btScalar(c.radius), btScalar(c.height / 2)));
            p.shape->setMargin(btScalar(kShapeMargin));
            p.T_object_piece = frame_along(c.center, c.axis);
            p.volume = M_PI * c.radius * c.radius * c.height;
            return p;
          },
          [](const Cone& c) { return cone_piece(c); },
          [](const Box& b) {
            Piece p;
            p.shape = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(b.size / 2)));
            p.shape->setMargin(btScalar(kShapeMargin));
            p.T_object_piece.linear() = b.orientation.normalized().toRotationMatrix();
            p.T_object_piece.translation() = b.center;
            p.volume = b.size.prod();
            return p;
          },
          [](const PlanePatch& patch) {
            // The slab behind the face, as objects/ makes it a body.
            Piece p;
            const Eigen::Vector3d size(patch.width, patch.height, kPlanePatchThickness);
            p.shape = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(size / 2)));
            p.shape->setMargin(btScalar(kShapeMargin));
            p.T_object_piece.linear().col(0) = patch.x_axis;
            p.T_object_piece.linear().col(1) = patch.normal.cross(patch.x_axis);
            p.T_object_piece.linear().col(2) = patch.normal;
            p.T_object_piece.translation() =
                patch.center - patch.normal * (kPlanePatchThickness / 2);
            p.volume = size.prod();
            return p;
          },
      },
      primitive);
}

std::vector<Piece> mesh_pieces(const TriangleMesh& mesh) {
  std::vector<Piece> pieces;
  for (const TriangleMesh& hull : *convex_decomposition(mesh))
    pieces.push_back(hull_piece(hull.vertices, std::abs(signed_volume(hull))));
  return pieces;
}

/// Inertia of the pieces about `center` (object frame): each piece's own (Bullet's, about its
/// frame) rotated into the object frame plus its parallel-axis term.
Eigen::Matrix3d inertia_about(const std::vector<Piece>& pieces, const std::vector<double>& masses,
                              const Eigen::Vector3d& center) {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    btVector3 local(0, 0, 0);
    pieces[i].shape->calculateLocalInertia(btScalar(masses[i]), local);
    const Eigen::Matrix3d R = pieces[i].T_object_piece.linear();
    const Eigen::Vector3d r = pieces[i].T_object_piece.translation() - center;
    inertia += R * to_eigen(local).asDiagonal() * R.transpose() +
               masses[i] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  return inertia;
}

}  // namespace

double body_volume(const Object& object) { return mass_properties(object).volume; }

double object_mass(const Object& object, std::optional<double> density, double default_density) {
  if (density) return body_volume(object) * *density;
  if (object.mass > 0.0) return object.mass;
  return body_volume(object) * default_density;
}

ObjectBody make_object_body(const Object& object, double mass) {
  std::vector<Piece> pieces;
  if (object.mesh && !object.mesh->mesh.empty()) {
    pieces = mesh_pieces(object.mesh->mesh);
  } else {
    for (const Primitive& primitive : object.primitives)
      pieces.push_back(primitive_piece(primitive));
  }
  if (pieces.empty())
    throw InputError("check_grasp: object '" + object.name +
                     "': has neither primitives nor a mesh");

  double total_volume = 0.0;
  for (const Piece& p : pieces) total_volume += p.volume;
  std::vector<double> masses;
  for (const Piece& p : pieces) masses.push_back(mass * p.volume / total_volume);

  ObjectBody body;
  body.mass = mass;
  const Eigen::Vector3d center = mass_properties(object).center_of_mass;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(
      inertia_about(pieces, masses, center));
  Eigen::Matrix3d axes = principal.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  body.principal_inertia = principal.eigenvalues();
  body.T_object_body.linear() = axes;
  body.T_object_body.translation() = center;

  body.shape = std::make_unique<btCompoundShape>(false, int(pieces.size()));
  const Eigen::Isometry3d T_body_object = body.T_object_body.inverse();
  for (Piece& p : pieces) {
    body.shape->addChildShape(to_bt(T_body_object * p.T_object_piece), p.shape.get());
    body.children.push_back(std::move(p.shape));
  }
  return body;
}

}  // namespace primgrasp::physics_detail
