// Why extreme points and not a soft-finger contact (GraspIt!'s SoftContact: one contact whose
// wrench cone has a torsional component mu_t = mu r, r the patch's size). Measured on the
// gripper's side grasp of the example can at mu 0.5, the pads' contacts alone
// (PadContacts.ExtremePointsScoreAtLeastTheSoftFingerContactOfTheSamePatch):
//   one point per pad (before):                       no force closure, epsilon 0
//   soft finger per pad, r = the patch's half length:  force closure, epsilon 0.061
//   extreme points, 4 per pad:                         force closure, epsilon 0.106
// Both give force closure. A soft contact's torsion resists a twist about each pad's normal
// only; the patch's length along the can's axis gives no resistance to tilting the can about
// the other tangent, which the extreme points carry as lever arms, as a rigid pad pressing
// along a strip does (its pressure may shift to either end). They are point contacts, so the
// wrench space, its congruence classes and the result format stay as they are; the cost is
// 8 cone edges per extreme point (32 per pad where the soft contact has 10), within the
// expanding polytope's reach (contacts of other hands have as many).
#include "pad_contacts.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/planner/grasp_object.hpp>

namespace primgrasp {
namespace {

/// A point of the patch: on the object's surface, with its outward normal there.
struct PatchPoint {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
};

/// The point of the object's surface nearest to `q` among its primitives (the one `q` is
/// deepest in, or nearest to), with the signed distance of `q` to it.
struct SurfaceHit {
  double distance = std::numeric_limits<double>::infinity();
  const Primitive* primitive = nullptr;
};

SurfaceHit nearest_primitive(const Object& object, const Eigen::Vector3d& q) {
  SurfaceHit hit;
  for (const Primitive& primitive : object.primitives) {
    const double d = signed_distance(primitive, q);
    if (d < hit.distance) {
      hit.distance = d;
      hit.primitive = &primitive;
    }
  }
  return hit;
}

/// The patch points on triangle (a, b, c) of the pad (object frame), sampled on a barycentric
/// grid at about request.spacing.
void sample_triangle(const Object& object, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& c, const Eigen::Vector3d& n_contact,
                     const PadPatchRequest& request, std::vector<PatchPoint>& patch) {
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  const int k = std::clamp(static_cast<int>(std::ceil(longest / request.spacing)), 1, 200);
  const double min_cos = std::cos(request.max_normal_turn);
  for (int i = 0; i <= k; ++i) {
    for (int j = 0; i + j <= k; ++j) {
      const Eigen::Vector3d q =
          a + (static_cast<double>(i) / k) * (b - a) + (static_cast<double>(j) / k) * (c - a);
      const SurfaceHit hit = nearest_primitive(object, q);
      if (!hit.primitive || hit.distance > request.compliance) continue;
      const Eigen::Vector3d normal = outward_normal(*hit.primitive, q);
      if (normal.dot(n_contact) < min_cos) continue;
      patch.push_back({closest_surface_point(*hit.primitive, q), normal});
    }
  }
}

/// The patch of the pad's faces that face the object in the plane through p_link.
std::vector<PatchPoint> pad_patch(const ContactWorld& world, int link, const Contact& nearest,
                                  const Eigen::Vector3d& p_link, const PadPatchRequest& request) {
  const TriangleMesh& mesh = world.hand().hand().links()[static_cast<std::size_t>(link)].mesh;
  const Eigen::Isometry3d& T_object_link = world.link_pose(link);
  const Eigen::Vector3d n = nearest.normal.normalized();
  const double min_cos = std::cos(request.max_normal_turn);
  std::vector<PatchPoint> patch;
  for (const auto& triangle : mesh.triangles) {
    const Eigen::Vector3d a = T_object_link * mesh.vertices[triangle[0]];
    const Eigen::Vector3d b = T_object_link * mesh.vertices[triangle[1]];
    const Eigen::Vector3d c = T_object_link * mesh.vertices[triangle[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() < 1e-12) continue;
    const Eigen::Vector3d face = cross.normalized();                    // out of the pad
    if (-face.dot(n) < min_cos) continue;                               // does not face the object
    if (std::abs(face.dot(a - p_link)) > request.compliance) continue;  // not the touching face
    sample_triangle(world.object().object(), a, b, c, n, request, patch);
  }
  return patch;
}

/// Indices of the patch's extreme points along its principal directions in the tangent plane
/// of `n`, in the order +u, -u, +v, -v, skipping any within merge_radius of one chosen.
std::vector<std::size_t> extreme_points(const std::vector<PatchPoint>& patch,
                                        const Eigen::Vector3d& n, double merge_radius) {
  Eigen::Vector3d t1 = n.unitOrthogonal();
  Eigen::Vector3d t2 = n.cross(t1);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> planar(patch.size());
  for (std::size_t i = 0; i < patch.size(); ++i) {
    planar[i] = Eigen::Vector2d(patch[i].position.dot(t1), patch[i].position.dot(t2));
    mean += planar[i] / static_cast<double>(patch.size());
  }
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : planar) covariance += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  const Eigen::Vector2d u = solver.eigenvectors().col(1);  // the larger eigenvalue's
  const Eigen::Vector2d v = solver.eigenvectors().col(0);
  std::vector<std::size_t> chosen;
  for (const Eigen::Vector2d& direction : {u, Eigen::Vector2d(-u), v, Eigen::Vector2d(-v)}) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < planar.size(); ++i)
      if (planar[i].dot(direction) > planar[best].dot(direction)) best = i;
    const bool near_chosen = std::any_of(chosen.begin(), chosen.end(), [&](std::size_t c) {
      return (patch[c].position - patch[best].position).norm() < merge_radius;
    });
    if (!near_chosen) chosen.push_back(best);
  }
  return chosen;
}

}  // namespace

bool is_pad_link(const HandModel& hand, int link) {
  const HandLink& l = hand.links()[static_cast<std::size_t>(link)];
  if (l.parent_joint < 0 || l.finger < 0) return false;
  const HandJoint& joint = hand.joints()[static_cast<std::size_t>(l.parent_joint)];
  return joint.type == JointType::Prismatic &&
         hand.dofs()[static_cast<std::size_t>(l.finger)].closes();
}

std::vector<Contact> pad_patch_contacts(const ContactWorld& world, int link, const Contact& nearest,
                                        const Eigen::Vector3d& p_link,
                                        const PadPatchRequest& request) {
  if (!world.object().from_primitives() || world.object().object().primitives.empty())
    return {nearest};
  const std::vector<PatchPoint> patch = pad_patch(world, link, nearest, p_link, request);
  if (patch.size() < 2) return {nearest};
  const std::vector<std::size_t> extremes =
      extreme_points(patch, nearest.normal.normalized(), request.merge_radius);
  if (extremes.size() < 2) return {nearest};
  std::vector<Contact> contacts;
  for (std::size_t e : extremes) {
    Contact c = nearest;
    c.position = patch[e].position;
    c.normal = patch[e].normal;
    contacts.push_back(std::move(c));
  }
  return contacts;
}

}  // namespace primgrasp
