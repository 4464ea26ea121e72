#include "primitive_distance.hpp"

#include <algorithm>
#include <cmath>

#include "box_triangle_distance.hpp"
#include "segment_box_parameter.hpp"

namespace primgrasp {
namespace {

/// The point of the solid cylinder (centre, unit axis, radius, half height) nearest x.
Eigen::Vector3d nearest_on_cylinder(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                    double radius, double half_height, const Eigen::Vector3d& x) {
  const Eigen::Vector3d w = x - centre;
  const double z = w.dot(axis);
  Eigen::Vector3d radial = w - z * axis;
  const double rho = radial.norm();
  if (rho > radius) radial *= radius / rho;
  return centre + std::clamp(z, -half_height, half_height) * axis + radial;
}

/// The pair made of the shapes' points p_first, p_second (first shape's frame), mapped by T.
ShapePairNearest pair_of(const Eigen::Isometry3d& T, const Eigen::Vector3d& p_first,
                         const Eigen::Vector3d& p_second, double distance, double lower) {
  ShapePairNearest r;
  r.distance = distance;
  r.lower = lower;
  r.on_first = T * p_first;
  r.on_second = T * p_second;
  return r;
}

}  // namespace

ShapePairNearest box_sphere_distance(const Eigen::Vector3d& half, const Eigen::Isometry3d& T_box,
                                     const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d c = T_box.inverse() * centre;
  const Eigen::Vector3d q = c.cwiseMax(-half).cwiseMin(half);
  const double e = (c - q).norm();
  if (e <= radius) return pair_of(T_box, q, q, 0.0, 0.0);
  const Eigen::Vector3d on_sphere = c + (radius / e) * (q - c);
  return pair_of(T_box, q, on_sphere, e - radius, e - radius);
}

ShapePairNearest cylinder_sphere_distance(double radius, double half_height,
                                          const Eigen::Isometry3d& T_cylinder,
                                          const Eigen::Vector3d& centre, double sphere_radius) {
  const Eigen::Vector3d c = T_cylinder.inverse() * centre;
  const Eigen::Vector3d q = nearest_on_cylinder(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                                radius, half_height, c);
  const double e = (c - q).norm();
  if (e <= sphere_radius) return pair_of(T_cylinder, q, q, 0.0, 0.0);
  const Eigen::Vector3d on_sphere = c + (sphere_radius / e) * (q - c);
  return pair_of(T_cylinder, q, on_sphere, e - sphere_radius, e - sphere_radius);
}

ShapePairNearest box_box_distance(const Eigen::Vector3d& half_a, const Eigen::Isometry3d& T_a,
                                  const Eigen::Vector3d& half_b, const Eigen::Isometry3d& T_b,
                                  double relative, double exact_below) {
  // In a's frame. First the face planes: a face plane of either box with the other box wholly
  // beyond it by g bounds the distance from below by g; the other box's point nearest that
  // plane, moved onto the face (clamped to it), and its nearest point on the other box make a
  // pair whose distance bounds it from above. Equal (a vertex, edge or face of one box in
  // front of a face of the other, the common case): exact.
  const Eigen::Isometry3d T = T_a.inverse() * T_b;
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d& c = T.translation();
  const Eigen::Matrix3d R_abs = R.cwiseAbs();
  const Eigen::Vector3d c_b = R.transpose() * c;  // a's centre is -c_b in b's frame
  double lower = -std::numeric_limits<double>::infinity();
  int face = -1;  // 0..2: a's faces, 3..5: b's; the sign below
  double face_side = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double a_gap = std::abs(c[k]) - R_abs.row(k).dot(half_b) - half_a[k];
    if (a_gap > lower) lower = a_gap, face = k, face_side = c[k] >= 0.0 ? 1.0 : -1.0;
    const double b_gap = std::abs(c_b[k]) - R_abs.col(k).dot(half_a) - half_b[k];
    // a lies on the side -c_b[k] of b along b's axis k.
    if (b_gap > lower) lower = b_gap, face = 3 + k, face_side = c_b[k] >= 0.0 ? -1.0 : 1.0;
  }
  if (lower > 0.0) {
    // Where an edge or face of the nearer box is parallel to the plane (a component of the
    // plane's normal nought but for rounding), its nearest points are tied: the middle of
    // where it overlaps the face is taken (along that axis: the middle of the intersection
    // of its extent and the face's), not an end chosen by rounding. It is the contact point,
    // and stands for the whole touching region.
    auto lowest = [](double normal, double half, double face_centre, double face_reach) {
      if (normal > 1e-9) return -half;
      if (normal < -1e-9) return half;
      const double lo = std::max(-half, face_centre - face_reach);
      const double hi = std::min(half, face_centre + face_reach);
      return lo <= hi ? 0.5 * (lo + hi) : std::clamp(face_centre, -half, half);
    };
    Eigen::Vector3d on_a, on_b;
    if (face < 3) {
      // a's face k on side s: b's point lowest along s e_k, onto the face, then b's nearest.
      const int k = face;
      const Eigen::Vector3d face_centre_b =
          R.transpose() * (face_side * half_a[k] * Eigen::Vector3d::Unit(k) - c);
      Eigen::Vector3d local_b;
      for (int j = 0; j < 3; ++j) {
        // The reach of a's face along b's axis j: its other two half extents projected.
        const double reach = R_abs.col(j).dot(half_a) - R_abs(k, j) * half_a[k];
        local_b[j] = lowest(face_side * R(k, j), half_b[j], face_centre_b[j], reach);
      }
      on_a = (c + R * local_b).cwiseMax(-half_a).cwiseMin(half_a);
      on_a[k] = face_side * half_a[k];
      const Eigen::Vector3d q = R.transpose() * (on_a - c);
      on_b = c + R * q.cwiseMax(-half_b).cwiseMin(half_b);
    } else {
      // b's face k on the side facing a (outward normal n): a's point lowest along n, onto
      // the face, then a's nearest.
      const int k = face - 3;
      const Eigen::Vector3d n = face_side * R.col(k);  // from b towards a
      const Eigen::Vector3d face_centre = c + face_side * half_b[k] * R.col(k);
      Eigen::Vector3d u;
      for (int j = 0; j < 3; ++j) {
        const double reach = R_abs.row(j).dot(half_b) - R_abs(j, k) * half_b[k];
        u[j] = lowest(n[j], half_a[j], face_centre[j], reach);
      }
      Eigen::Vector3d q = (R.transpose() * (u - c)).cwiseMax(-half_b).cwiseMin(half_b);
      q[k] = face_side * half_b[k];
      on_b = c + R * q;
      on_a = on_b.cwiseMax(-half_a).cwiseMin(half_a);
    }
    double upper = (on_a - on_b).norm();
    if (upper - lower <= 1e-12 * std::max(1.0, upper))
      return pair_of(T_a, on_a, on_b, upper, std::min(lower, upper));
    if (relative > 0.0) {
      // Alternating projections tighten the pair; accepted within the tolerance.
      for (int i = 0; i < 3; ++i) {
        on_b = c + R * (R.transpose() * (on_a - c)).cwiseMax(-half_b).cwiseMin(half_b);
        on_a = on_b.cwiseMax(-half_a).cwiseMin(half_a);
      }
      upper = (on_a - on_b).norm();
      if (upper - lower <= relative * std::max(0.0, upper - exact_below))
        return pair_of(T_a, on_a, on_b, upper, std::min(lower, upper));
    }
  }
  return exact_box_box_distance(half_a, T_a, half_b, T_b);
}

ShapePairNearest exact_box_box_distance(const Eigen::Vector3d& half_a, const Eigen::Isometry3d& T_a,
                                        const Eigen::Vector3d& half_b,
                                        const Eigen::Isometry3d& T_b) {
  // In a's frame. A nearest point of b on face f (outward normal n, plane n . x = h) has a's
  // nearest point beyond the plane, so only faces with a's support along n above h can hold
  // it; none such: a lies in every slab of b, inside b.
  const Eigen::Isometry3d T = T_a.inverse() * T_b;
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d& c = T.translation();
  double best_distance = std::numeric_limits<double>::infinity();
  BoxTriangleNearest best;
  bool any_face = false;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = half_b[(k + 1) % 3] * R.col((k + 1) % 3);
    const Eigen::Vector3d v = half_b[(k + 2) % 3] * R.col((k + 2) % 3);
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector3d n = side * R.col(k);
      const double h = n.dot(c) + half_b[k];
      if (n.cwiseAbs().dot(half_a) < h - 1e-12) continue;
      any_face = true;
      const Eigen::Vector3d f = c + side * half_b[k] * R.col(k);
      const Eigen::Vector3d corners[4] = {f - u - v, f + u - v, f + u + v, f - u + v};
      for (int t = 0; t < 2; ++t) {
        const Eigen::Vector3d& p = corners[0];
        const Eigen::Vector3d& q = corners[1 + t];
        const Eigen::Vector3d& r = corners[2 + t];
        const double gap = box_triangle_gap(half_a, p, q, r, best_distance);
        if (gap >= best_distance) continue;
        if (gap <= 0.0) {
          const Eigen::Vector3d centroid = (p + q + r) / 3.0;
          return pair_of(T_a, centroid, centroid, 0.0, 0.0);
        }
        const BoxTriangleNearest d = disjoint_box_triangle_distance(half_a, p, q, r);
        if (d.distance < best_distance) best_distance = d.distance, best = d;
      }
    }
  }
  if (!any_face) return pair_of(T_a, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.0);
  return pair_of(T_a, best.on_box, best.on_triangle, best_distance, best_distance);
}

std::optional<ShapePairNearest> box_cylinder_distance(const Eigen::Vector3d& half,
                                                      const Eigen::Isometry3d& T_box, double radius,
                                                      double half_height,
                                                      const Eigen::Isometry3d& T_cylinder,
                                                      double relative, double exact_below) {
  // In the box's frame.
  const Eigen::Isometry3d T = T_box.inverse() * T_cylinder;
  const Eigen::Vector3d axis = T.linear().col(2);
  const Eigen::Vector3d& centre = T.translation();
  const Eigen::Vector3d e0 = centre - half_height * axis, e1 = centre + half_height * axis;
  // The axis segment's point nearest the box.
  BoxTriangleNearest s;
  s.on_triangle = e0 + segment_box_parameter(half, e0, e1 - e0) * (e1 - e0);
  s.on_box = s.on_triangle.cwiseMax(-half).cwiseMin(half);
  s.distance = (s.on_triangle - s.on_box).norm();
  if (s.distance <= 0.0) return pair_of(T_box, s.on_triangle, s.on_triangle, 0.0, 0.0);
  const double along = (s.on_triangle - centre).dot(axis);
  const double e = s.distance;
  if (std::abs(along) < half_height * (1.0 - 1e-9)) {
    // The capsule's nearest point is on the cylinder's side: exact.
    if (e <= radius) return pair_of(T_box, s.on_box, s.on_box, 0.0, 0.0);
    const Eigen::Vector3d on_cylinder = s.on_triangle + (radius / e) * (s.on_box - s.on_triangle);
    return pair_of(T_box, s.on_box, on_cylinder, e - radius, e - radius);
  }
  // A cap or its rim nearest. Lower bounds: the capsule's distance, the gap between the
  // box's extent along the axis and the cylinder's slab, and the gap across the plane normal
  // to the pair found (both shapes' support functions: it is the distance when the pair is
  // the nearest). Upper bound: that pair, tightened by alternating projections between the
  // two (each pair no farther apart than the last; they converge to the nearest pair, within
  // 1e-12 in most cases after a few steps, at worst linearly: 24 at most, still a tenth of GJK).
  const double box_along = axis.cwiseAbs().dot(half);
  const double centre_along = -centre.dot(axis);  // the box centre, cylinder coordinates
  const double slab = std::abs(centre_along) - box_along - half_height;
  double lower = std::max({0.0, e - radius, slab});
  auto plane_gap = [&](const Eigen::Vector3d& on_box, const Eigen::Vector3d& on_cylinder) {
    const Eigen::Vector3d n = (on_box - on_cylinder).normalized();  // towards the box
    const double na = n.dot(axis);
    const double cylinder_support = n.dot(centre) + half_height * std::abs(na) +
                                    radius * std::sqrt(std::max(0.0, 1.0 - na * na));
    return -n.cwiseAbs().dot(half) - cylinder_support;
  };
  Eigen::Vector3d on_box = s.on_box;
  Eigen::Vector3d on_cylinder = nearest_on_cylinder(centre, axis, radius, half_height, on_box);
  double upper = (on_box - on_cylinder).norm();
  auto accepted = [&] {
    return upper - lower <= 1e-12 * std::max(1.0, upper) ||
           upper - lower <= relative * std::max(0.0, upper - exact_below);
  };
  for (int i = 0; i < 24 && !accepted(); ++i) {
    if (upper > 0.0) lower = std::max(lower, std::min(upper, plane_gap(on_box, on_cylinder)));
    if (accepted()) break;
    on_box = on_cylinder.cwiseMax(-half).cwiseMin(half);
    on_cylinder = nearest_on_cylinder(centre, axis, radius, half_height, on_box);
    upper = (on_box - on_cylinder).norm();
  }
  if (accepted()) return pair_of(T_box, on_box, on_cylinder, upper, std::min(lower, upper));
  return std::nullopt;
}

}  // namespace primgrasp
