#pragma once
// Private: the lower bounds of the distance from a box to a MeshHierarchy's node boxes that
// prune ContactWorld's mesh descent: in double for one node (the root), in float for the four
// slots of a quad at once.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "float4.hpp"
#include "mesh_hierarchy.hpp"

namespace primgrasp {

/// A lower bound (m) of the distance from the box [-box_half, box_half] (centre `box_centre`,
/// axes the rows of `box_rotation_t`; object frame) to `node`'s box, 0 or less when they may
/// meet: the largest of the node's sphere against the box (strong for nodes off to the side)
/// and the gaps between the two boxes' projections on the six face normals (strong for nodes
/// facing the box). Projecting on a unit axis shortens no distance, and the box's distance to
/// the sphere is no more than to the box inside it, so each is a lower bound.
inline double node_box_gap(const Eigen::Matrix3d& box_rotation_t, const Eigen::Vector3d& box_centre,
                           const Eigen::Vector3d& box_half, const MeshHierarchy::Node& node) {
  const Eigen::Vector3d q = box_rotation_t * (node.centre - box_centre);
  const Eigen::Vector3d q_abs = q.cwiseAbs();
  const double sphere = (q_abs - box_half).cwiseMax(0.0).norm() - node.radius;
  const Eigen::Matrix3d R = box_rotation_t * node.axes;  // the node's axes, box frame
  const Eigen::Matrix3d R_abs = R.cwiseAbs();
  const double gap = std::max(sphere, (q_abs - box_half - R_abs * node.half).maxCoeff());
  const Eigen::Vector3d t_node = R.transpose() * q;
  return std::max(gap, (t_node.cwiseAbs() - node.half - R_abs.transpose() * box_half).maxCoeff());
}

/// A box posed against a MeshHierarchy, in float for quad_box_gaps: its axes, its centre less
/// the tree's origin, its half extents, and the margin that makes the float bounds lower bounds.
struct QuadBoxQuery {
  /// The box [-half, half] with centre `centre` and axes the rows of `rotation_t` (object
  /// frame), against `tree`.
  QuadBoxQuery(const MeshHierarchy& tree, const Eigen::Matrix3d& rotation_t,
               const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
    const Eigen::Vector3d c = centre - tree.origin;
    for (int i = 0; i < 3; ++i) {
      this->centre[i] = static_cast<float>(c[i]);
      this->half[i] = static_cast<float>(half[i]);
      for (int j = 0; j < 3; ++j)
        this->rotation_t[3 * i + j] = static_cast<float>(rotation_t(i, j));
    }
    // Rounding. With u = 2^-24 (a float's unit roundoff), L = tree.max_centre + max |c_j| (no
    // offset coordinate of a node centre from the box's exceeds it), S = h_x + h_y + h_z and
    // rho = tree.max_radius (no node's half extents exceed it, and they sum to no more than
    // sqrt 3 rho), standard forward error bounds (each float operation's result within u of
    // its exact value, relatively) give, against the exact value of the same formula on the
    // double inputs:
    //  - the offsets o = c_node - c_box: two roundings of the inputs and one of the
    //    difference, <= 2.01 u L each;
    //  - the offsets in the box frame q = Rt o (Rt's entries rounded, |Rt_ij| summing to <=
    //    sqrt 3 along a row, three products and two sums): <= 14 u L;
    //  - the rotation R = Rt A (two unit vectors per entry): <= 7 u per entry;
    //  - the gap on a box axis, |q_i| - h_i - sum_k |R_ik| H_k: <= 18 u L + 3 u S + 13 u sum H;
    //  - the gap on a node axis, |sum_i R_ik q_i| - H_k - sum_i |R_ik| h_i (sum |q_i| <= 3 L):
    //    <= 54 u L + 13 u S + 3 u rho;
    //  - the sphere gap, |max(|q| - h, 0)| - r: <= 34 u L + 4 u S + 2 u rho;
    // and the largest of them is as near its exact value as the worst. So every float bound
    // is within 54 u L + 13 u S + 23 u rho of the exact one, itself a lower bound of the
    // distance; the double roundings of the inputs (2^-53 relative) and subnormal results
    // (2^-149 each) add far less than the margin's slack. The margin takes 128 u (L + S +
    // rho), over twice the bound: for the mug (L + S + rho ~ 0.4 m) 3 um, far below the
    // tolerances that matter (a pruned node is at least 3 um farther than needed).
    const double u = std::ldexp(1.0, -24);
    const double L = tree.max_centre + c.cwiseAbs().maxCoeff();
    margin = 128.0 * u * (L + half.sum() + tree.max_radius);
  }

  alignas(16) float rotation_t[9];  ///< Rt(i, j) at [3 i + j]: row i the box's axis i
  float centre[3];                  ///< m: the box's centre less the tree's origin
  float half[3];                    ///< m
  /// m: a quad_box_gaps value less this bounds the distance from below.
  double margin = 0.0;
};

/// The float bounds of node_box_gap between the query's box and the four slots of `quad`,
/// lane i slot i (+inf for an empty slot): each, less `query.margin`, is a lower bound of the
/// distance from the box to that slot's box. In the box's frame, where the offsets are worked
/// out once; the four slots at once and without early exits (most nodes visited need every
/// group, and mispredicted exits cost more than the groups they spare).
inline Float4 quad_box_gaps(const QuadBoxQuery& query, const MeshHierarchy::Quad& p) {
  const float* Rt = query.rotation_t;
  const Float4 ox = Float4::load(p.centre[0]) - Float4::all(query.centre[0]);
  const Float4 oy = Float4::load(p.centre[1]) - Float4::all(query.centre[1]);
  const Float4 oz = Float4::load(p.centre[2]) - Float4::all(query.centre[2]);
  Float4 q[3], q_abs[3];  // the offsets in the box frame
  for (int i = 0; i < 3; ++i) {
    q[i] = Float4::all(Rt[3 * i]) * ox + Float4::all(Rt[3 * i + 1]) * oy +
           Float4::all(Rt[3 * i + 2]) * oz;
    q_abs[i] = q[i].abs();
  }
  const Float4 zero = Float4::all(0.0f);
  const Float4 h[3] = {Float4::all(query.half[0]), Float4::all(query.half[1]),
                       Float4::all(query.half[2])};
  const Float4 ex = max(q_abs[0] - h[0], zero), ey = max(q_abs[1] - h[1], zero),
               ez = max(q_abs[2] - h[2], zero);
  Float4 gap = (ex * ex + ey * ey + ez * ez).sqrt() - Float4::load(p.radius);
  // The nodes' axes in the box frame: R(i, k) = box axis i . node axis k.
  Float4 R[3][3], R_abs[3][3];
  const Float4 A[9] = {Float4::load(p.axes[0]), Float4::load(p.axes[1]), Float4::load(p.axes[2]),
                       Float4::load(p.axes[3]), Float4::load(p.axes[4]), Float4::load(p.axes[5]),
                       Float4::load(p.axes[6]), Float4::load(p.axes[7]), Float4::load(p.axes[8])};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      R[i][k] = Float4::all(Rt[3 * i]) * A[k] + Float4::all(Rt[3 * i + 1]) * A[3 + k] +
                Float4::all(Rt[3 * i + 2]) * A[6 + k];
      R_abs[i][k] = R[i][k].abs();
    }
  const Float4 H[3] = {Float4::load(p.half[0]), Float4::load(p.half[1]), Float4::load(p.half[2])};
  for (int i = 0; i < 3; ++i)
    gap =
        max(gap, q_abs[i] - h[i] - (R_abs[i][0] * H[0] + R_abs[i][1] * H[1] + R_abs[i][2] * H[2]));
  // On the nodes' axes: the offset there is R^T q.
  for (int k = 0; k < 3; ++k) {
    const Float4 t = R[0][k] * q[0] + R[1][k] * q[1] + R[2][k] * q[2];
    gap = max(gap, t.abs() - H[k] - (R_abs[0][k] * h[0] + R_abs[1][k] * h[1] + R_abs[2][k] * h[2]));
  }
  return gap;
}

/// The prune threshold for Float4::store_sorted_keys keys: the bits of the least float no less
/// than `threshold + margin` (>= 0), rounded up to a multiple of 4. A key no less than it (as
/// integers) is no less without its lane bits, so its value is no less than the float, and
/// the slot's exact bound (so its distance) no less than `threshold`.
inline std::uint32_t prune_bits(double threshold, double margin) {
  const double t = std::max(0.0, threshold + margin);
  float f = static_cast<float>(t);
  if (static_cast<double>(f) < t) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof(bits));
  return (bits + 3u) & ~3u;  // +inf's bits are a multiple of 4: no overflow past them
}

}  // namespace primgrasp
