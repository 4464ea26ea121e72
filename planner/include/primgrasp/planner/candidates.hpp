#pragma once
/// Miller-style grasp candidates sampled from shape primitives (docs/design.md section 6, as
/// GraspIt!'s grasp_planner does it, with its quirks fixed).
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <optional>
#include <primgrasp/hands/pregrasp.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <string>
#include <vector>

namespace primgrasp {

/// One candidate: where the palm starts, how the hand is shaped, where it came from.
///
/// The palm frame (every hand, docs/design.md section 2): origin at the centre of the palm surface,
/// +z the approach direction, +y = -thumb direction (the Barrett thumb, finger 3, lies on the
/// palm's -y side), x = y cross z. The approach ray from the palm origin along +z meets the
/// primitive's surface first at `surface_point`, exactly `standoff` (default 80 mm) ahead:
/// start position = surface_point - standoff * approach (the heuristic's raised top grasps
/// start higher, see heuristic_grasp()).
struct GraspCandidate {
  Eigen::Isometry3d start_pose = Eigen::Isometry3d::Identity();  ///< palm frame, object frame
  Pregrasp pregrasp = Pregrasp::Cylindrical;
  /// Angle (rad) of the thumb direction about the approach, from the zero direction of the
  /// candidate's family: sphere and ends, the sampling frame's reference (see
  /// CandidateRequest::sampling_frame); sides and rims, the tangential (wrap) direction; box
  /// faces and patches, the first in-face axis. Thumb = cos(roll) e0 + sin(roll) (approach x e0).
  double roll = 0.0;
  std::size_t primitive_index = 0;  ///< index in Object::primitives (0 for a lone primitive)
  std::string label;                ///< e.g. "cylinder side p1 s3 wrap"; unique per primitive
  Eigen::Vector3d surface_point = Eigen::Vector3d::Zero();  ///< where the approach ray hits
  /// Limit (m) of the palm's travel along +z from the start pose; empty (every Miller
  /// candidate but a raised variant): approach until contact. Raised top grasps (the thesis
  /// heuristic's, and the raised variants of CandidateRequest::table) set it, so the hand
  /// closes above a low object instead of descending onto the table: without a contact within
  /// max_approach it closes where the approach ends.
  std::optional<double> max_approach;

  Eigen::Vector3d approach() const { return start_pose.linear().col(2); }
  Eigen::Vector3d thumb_direction() const { return -start_pose.linear().col(1); }
};

/// Options of the sampling. Lengths in metres.
///
/// Densities (GraspIt!'s parameter modes; r, h, L in millimetres, floor division):
///   mode 1: P = 1,          S = 4 (r/100) + 4,   R = 2, box/patch grid n = 1
///   mode 2: P = 2 (h/100) + 1, S = 8 (r/100) + 8, R = 4, n = 2 (L/100) + 1
///   mode 3: P = 2 (h/80) + 3,  S = 16 (r/50) + 16, R = 4, n = 2 (L/50) + 1, plus the 180 deg
///           flips of every side, rim, face and patch thumb direction
/// P planes along a cylinder's height h (a cone's slant length), S azimuths (r the radius, a
/// cone's base radius), R rolls of spherical pre-grasps, n grid points per box face side or
/// patch side of length L.
///
/// Size gates compare like with like (GraspIt! compared its "diameter" limits with radii):
/// a candidate is skipped when the open hand cannot span the object across the thumb-finger
/// line: 2 r > max_span for spheres, cylinder sides and ends, cone sides (local radius), the
/// cone base and rim; the extent along the thumb > max_span for box faces, patches, thumbs along
/// a cylinder's axis or a cone's slant. Cylinder and cone ends also need 2 r >= min_span; side
/// wraps need a height (slant length) >= min_wrap_height for the fingers to fit.
struct CandidateRequest {
  int density = 2;         ///< GraspIt!'s parameter mode, 1, 2 or 3
  double standoff = 0.08;  ///< m, >= 0: surface point -> palm origin along -approach
  /// m: the widest object the open Barrett hand closes around (GraspIt!'s 180 mm limit, now
  /// compared with diameters: a cylinder of radius above 90 mm gets no side wrap).
  double max_span = 0.18;
  double min_span = 0.005;         ///< m: thinner objects get no end grasp (GraspIt!: 5 mm)
  double min_wrap_height = 0.028;  ///< m: a side wrap needs room for the fingers (GraspIt!: 28 mm)
  /// Orients the sampling of shapes that do not fix it themselves, in the object frame:
  /// sphere poles along its z, azimuth 0 along its x; the azimuth-0 and roll-0 direction of
  /// cylinders and cones is its x projected perpendicular to the axis (its y when x is within
  /// about 25 deg of the axis). Identity = the object frame: with a table frame, the sphere's
  /// first pole grasp comes from the top. Rotate it with the object to move the candidates
  /// rigidly with it.
  Eigen::Matrix3d sampling_frame = Eigen::Matrix3d::Identity();
  /// Box faces also at density 1 and 2 with the 180 deg flips of both thumb directions (t180,
  /// t270; density 3 has them anyway). Default false: GraspIt!'s counts. In exact arithmetic
  /// a flip only mirrors a grasp of the symmetric face grid, but the Barrett hand is not
  /// symmetric under a half turn about the approach and flat link faces lying on a flat box
  /// face touch it along a patch whose reported point depends on the hand's roll: the
  /// flipped grasp scores up to 20 % differently (the cracker box: 0.066 against 0.080).
  /// plan() sets it.
  bool box_face_flips = false;
  /// The table the object stands on (object frame; normal = up, need not be unit); nullopt
  /// (default): none, and no raised variants (the candidates GraspIt! samples). With a table,
  /// every candidate that approaches from above (within raise_max_tilt of -up) and whose open
  /// fingers would reach below the table at the surface point gets a raised variant after it
  /// (see raised_variant()), as the thesis heuristic raises its top grasps (docs/design.md
  /// section 7): a thin object lying on the table is then also closed on from above, where
  /// the approach-to-contact candidate drives its fingers into the table.
  std::optional<Table> table;
  /// m, > 0: how far the open fingers reach beyond the palm along the approach (the Barrett
  /// hand's 107 mm plus 8 mm margin, as HeuristicRequest::open_finger_reach).
  double open_finger_reach = 0.115;
  /// rad, in [0, pi/2): the steepest tilt from straight down that gets raised variants.
  /// Default 30 deg: the straight-down candidates of density 1 and 2 (azimuth steps are 45 deg
  /// or finer), not the oblique ones, whose low-side finger the margin does not cover.
  double raise_max_tilt = M_PI / 6.0;
  /// m, >= 0: spheres of a smaller radius also get, at every approach and roll, a cylindrical
  /// candidate (label + " wrap"): on a ball smaller than the hand every spherical candidate
  /// closes as three fingertips at its equator, and the wrap (the thumb against two parallel
  /// fingers, the thesis heuristic's grasp of a small sphere) is the other grasp it has.
  /// Default 0: none (GraspIt!'s candidates). plan() sets it to the heuristic's small-sphere
  /// radius.
  double small_sphere_wrap_radius = 0.0;
};

/// The raised variant of a candidate (nullopt when it needs none): when the approach tilts by
/// a <= max_tilt from -up (cos a = approach . -up) and the open fingertips, reach ahead of the
/// palm, would go below the table at the surface point (height h above the table below
/// reach cos a), the palm closes d = reach - h / cos a before the surface point instead, with
/// its fingertips at the table's height plus the reach's margin: start pose d + standoff
/// before the surface point on the same approach line, max_approach = standoff (an earlier
/// contact stops it first), label + " raised". For a straight-down approach this is the
/// heuristic's rule (heuristic_grasp()). `table.normal` need not be unit.
std::optional<GraspCandidate> raised_variant(const GraspCandidate& candidate, const Table& table,
                                             double standoff, double open_finger_reach,
                                             double max_tilt);

/// Candidates of one primitive, in the primitive's frame (the object frame). Every candidate
/// gets primitive_index 0. Throws InputError for a density outside 1..3, a negative standoff,
/// a sampling frame that is not a rotation, an invalid primitive (validate()).
///
/// Per primitive (docs/design.md section 6):
///   sphere: approaches through the centre from latitude rings at polar angles k 2pi/S,
///     k = 0..S/2, the poles once, int(S sin theta) + 1 azimuths per ring (none repeated at
///     2pi); spherical, R rolls; below small_sphere_wrap_radius also cylindrical, R rolls.
///   cylinder: the two ends along the axis, spherical, R rolls; sides at P heights
///     -h/2 + k h/(P+1) times S azimuths, radially inward, cylindrical, thumb tangential
///     ("wrap") and along the axis ("axial").
///   cone: the apex end (the near cap for a frustum) along +axis, the base along -axis,
///     spherical, R rolls; sides normal to the slant at P slant positions k L/(P+1) from the
///     base rim times S azimuths; the base rim along the bisector of base and slant, S
///     azimuths; cylindrical, thumb tangential ("wrap") and along the slant ("slant").
///   box: the 6 faces, an n_u x n_v grid at -L/2 + k L/(n+1), approach the inward normal,
///     start offset from the half extent; cylindrical, thumb along the face's first axis and
///     rotated 90 deg (180, 270 in mode 3).
///   plane patch: an n_w x n_h grid over the patch, approach -normal; cylindrical, thumb along
///     x_axis and along normal x x_axis (and their flips in mode 3).
std::vector<GraspCandidate> sample_candidates(const Primitive& primitive,
                                              const CandidateRequest& request = {});

/// Candidates of all primitives of an object, in order, each with its primitive_index.
std::vector<GraspCandidate> sample_candidates(const Object& object,
                                              const CandidateRequest& request = {});

}  // namespace primgrasp
