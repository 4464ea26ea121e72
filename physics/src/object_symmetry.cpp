#include "object_symmetry.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <primgrasp/objects/coaxial_union.hpp>

namespace primgrasp::physics_detail {

namespace {

/// Vertices this close (m) count as one height and one radius about a candidate axis.
constexpr double kBucket = 2e-4;
/// A ring of a solid of revolution repeats a vertex at least this many times around the axis;
/// a box (4), a pentagonal prism (5) or a hexagonal one (6) do not pass as round.
constexpr std::size_t kMinRingVertices = 8;

/// Every vertex farther than kBucket from `axis` (through `center`) lies on a ring of at least
/// kMinRingVertices vertices of the same height and radius: the mesh of a solid of revolution
/// (a revolved profile of straight segments, as a lathe makes it).
bool revolved_about(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector3d& center,
                    const Eigen::Vector3d& axis) {
  std::map<std::pair<long, long>, std::size_t> rings;
  std::vector<std::pair<long, long>> key_of;
  for (const Eigen::Vector3d& v : vertices) {
    const Eigen::Vector3d d = v - center;
    const double h = d.dot(axis);
    const double r = (d - h * axis).norm();
    key_of.emplace_back(std::lround(h / kBucket), std::lround(r / kBucket));
    ++rings[key_of.back()];
  }
  for (const auto& key : key_of)
    if (key.second > 1 && rings[key] < kMinRingVertices) return false;
  return true;
}

/// The symmetry of a mesh body: Axis when it is a revolved profile about a principal axis of
/// its vertices (two equal moments; the third is the axis), Point when it is moreover one
/// distance from their mean everywhere (a tessellated sphere), None otherwise.
ObjectSymmetry mesh_symmetry(const TriangleMesh& mesh) {
  ObjectSymmetry symmetry;
  if (mesh.vertices.size() < kMinRingVertices) return symmetry;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : mesh.vertices) center += v;
  center /= double(mesh.vertices.size());
  double r_min = INFINITY, r_max = 0.0;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    r_min = std::min(r_min, (v - center).norm());
    r_max = std::max(r_max, (v - center).norm());
    scatter += (v - center) * (v - center).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(scatter);
  const Eigen::Vector3d l = principal.eigenvalues();  // ascending
  constexpr double kEqualMoments = 1e-3;              // relative
  for (const int distinct : {2, 0}) {
    const int a = distinct == 2 ? 0 : 1, b = a + 1;
    if (std::abs(l[a] - l[b]) > kEqualMoments * l[2]) continue;
    const Eigen::Vector3d axis = principal.eigenvectors().col(distinct);
    if (revolved_about(mesh.vertices, center, axis)) {
      // Round about an axis and every vertex one distance from the centre: a sphere (the
      // corners of a cube are one distance too, but not on rings).
      symmetry.kind =
          r_max - r_min < kBucket ? ObjectSymmetry::Kind::Point : ObjectSymmetry::Kind::Axis;
      symmetry.axis = axis;
      return symmetry;
    }
  }
  return symmetry;
}

}  // namespace

double ObjectSymmetry::turn(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) const {
  switch (kind) {
    case Kind::Point:
      return 0.0;
    case Kind::Axis: {
      const double c = std::clamp((R_a * axis).dot(R_b * axis), -1.0, 1.0);
      return std::acos(c);
    }
    case Kind::None:
      break;
  }
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

ObjectSymmetry object_symmetry(const Object& object) {
  ObjectSymmetry symmetry;
  if (object.mesh && !object.mesh->mesh.empty()) return mesh_symmetry(object.mesh->mesh);
  if (object.primitives.empty()) return symmetry;
  const std::optional<Line> line = common_axis(object.primitives);
  if (!line) return symmetry;
  const bool concentric_spheres =
      std::all_of(object.primitives.begin(), object.primitives.end(), [&](const Primitive& p) {
        const Sphere* s = std::get_if<Sphere>(&p);
        return s != nullptr &&
               (s->center - std::get<Sphere>(object.primitives.front()).center).norm() < 1e-9;
      });
  symmetry.kind = concentric_spheres ? ObjectSymmetry::Kind::Point : ObjectSymmetry::Kind::Axis;
  symmetry.axis = line->direction.normalized();
  return symmetry;
}

}  // namespace primgrasp::physics_detail
