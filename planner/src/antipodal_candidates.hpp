#pragma once
/// Antipodal candidates for two-jaw hands: pairs of surface points whose normals oppose within
/// the friction cone, at widths the hand opens to, each closed on from several approach
/// directions perpendicular to the line through the pair (beside Miller's candidates, which
/// aim the palm at one surface point and suit hands that wrap).
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/planner/candidates.hpp>
#include <string>
#include <vector>

namespace primgrasp {

/// Two points of a primitive's surface (object frame) a two-jaw hand can squeeze between its
/// pads: the line p1 -> p2 lies inside the friction cone of both.
struct AntipodalPair {
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d n1 = Eigen::Vector3d::UnitZ();  ///< unit, out of the surface at p1
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d n2 = Eigen::Vector3d::UnitZ();  ///< unit, out of the surface at p2
  double width = 0.0;                             ///< m, |p2 - p1|
  std::string label;                              ///< e.g. "box y g1.2", unique per primitive
};

/// Options of the antipodal sampling. Lengths in metres.
struct AntipodalRequest {
  /// Friction of the pads on the object: a pair is antipodal when the line through it makes at
  /// most atan(mu) with each inward normal (> 0).
  double mu = 0.5;
  double min_width = 0.0;   ///< m: narrower pairs are skipped (the closed hand's pad gap)
  double max_width = 0.08;  ///< m: wider pairs are skipped (the open gap less a clearance)
  /// 1, 2 or 3: 2 density - 1 grid points per box face side and cylinder or cone height, and
  /// Miller's azimuth count S (CandidateRequest's table) halved for diametral pairs.
  int density = 2;
  /// Approach directions about each pair's line, evenly spaced from the one nearest straight
  /// down (>= 1); with a table, those coming from below its plane are skipped.
  int approaches = 8;
  /// The azimuth-0 directions of spheres, cylinders and cones and "down" (its -z) without a
  /// table, as CandidateRequest::sampling_frame.
  Eigen::Matrix3d sampling_frame = Eigen::Matrix3d::Identity();
  /// The table (object frame); nullopt: none (no approach is skipped, none raised).
  std::optional<Table> table;
  double standoff = 0.08;  ///< m, >= 0: the palm starts this far back along the approach
  /// Palm frame: the point between the pads that is put at the pair's midpoint (the TCP).
  Eigen::Vector3d grip_point = Eigen::Vector3d::Zero();
  /// m along the palm's +z: how far the open fingers reach beyond the palm surface.
  double finger_reach = 0.05;
  /// m: a grasp from above whose fingertips would come nearer the table than this is made
  /// shallower until they do not.
  double table_clearance = 5e-3;
};

/// The antipodal pairs of one primitive (object frame), within the request's widths:
///   box: for each axis, a (2 density - 1)^2 grid on the two faces across it, normals opposed;
///   cylinder: diametral pairs across the axis at 2 density - 1 heights and S/2 azimuths, and
///     the two ends' centres;
///   cone: diametral pairs across the axis at 2 density - 1 positions along it when the
///     half-angle is within atan(mu), and the two caps' centres of a frustum;
///   sphere: diametral pairs along rings of directions over a half-sphere;
///   plane patch: none (one face has no opposite).
/// Throws InputError for an invalid primitive or request (density outside 1..3, mu <= 0).
std::vector<AntipodalPair> antipodal_pairs(const Primitive& primitive,
                                           const AntipodalRequest& request = {});

/// Candidates of every pair of every primitive of `object`: for each pair and approach a
/// (perpendicular to p2 - p1), the palm with z = a, y along p2 - p1 (the closing direction of
/// a two-jaw hand), its grip point at the pair's midpoint (from above raised to keep
/// table_clearance), starting `standoff` back with max_approach = standoff, so the hand closes
/// there unless it touches the object first. Pre-grasp Pinch, label "antipodal <pair> a<k>".
std::vector<GraspCandidate> antipodal_candidates(const Object& object,
                                                 const AntipodalRequest& request = {});

/// Whether the hand is a two-jaw gripper: one closing DOF and two fingertips that it moves
/// towards each other (their distance closed is below their distance open).
bool is_two_jaw(const HandModel& hand);

/// The hand's part of an AntipodalRequest: the widths (the fingertip gap at the closed posture
/// plus 1 mm, and at its first pre-grasp less 2 x 2 mm of clearance), grip point (the TCP),
/// finger reach (the farthest collision vertex of a finger link along the palm's +z, open).
/// The rest as `base`.
AntipodalRequest antipodal_request_for(const HandModel& hand, const AntipodalRequest& base);

}  // namespace primgrasp
