#pragma once
/// Grasp wrench space (L1, docs/design.md section 5): friction cones as edges, wrenches about the
/// centre of mass scaled by 1/max radius, the 6-D convex hull from an expanding polytope
/// (grown near the origin for epsilon alone, to the whole hull for the volume), with
/// re-entrant qhull as its fallback and reference; for a certain "no force closure", the
/// minimum-norm point.
#include <Eigen/Core>
#include <primgrasp/planner/contact.hpp>
#include <vector>

namespace primgrasp {

/// How wrench_hull_quality() builds the whole hull (for the volume).
enum class HullVolumeMethod {
  /// The expanding polytope grown to the whole hull (beneath-beyond with quickhull's outside
  /// sets, simplicial facets; a point within 1e-12 of the largest wrench of a facet's plane
  /// is on it, not beyond; the volume summed over the cones from an interior point, so the
  /// origin may lie outside): about 0.08-0.7 ms for 3-6 contacts where qhull takes 0.5-17 ms
  /// (wrench_space_bench), equal to qhull's volume and epsilon within 1e-9 relative, also on
  /// planar grasps where qhull needs its joggle (see the tests). qhull answers when the
  /// polytope breaks down numerically (a ridge not convex, a surface that does not close or
  /// folds, a point left outside).
  polytope,
  /// qhull (libqhull_r) alone, as configured by fast_qhull: milliseconds, the reference.
  qhull,
};

/// Options of the quality computation.
struct WrenchSpaceRequest {
  int cone_edges = 8;  ///< edges of each linearised friction cone (>= 3)
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< object frame
  double max_radius = 1.0;  ///< torque scale rho (m), > 0: torque = (p - c) x f / rho
  /// The origin counts as strictly inside the hull when every facet hyperplane is farther
  /// than this from it (wrench units, i.e. N for a unit normal force). Guards against hulls
  /// that are flat up to roundoff.
  double force_closure_margin = 1e-10;
  /// Skip qhull when the origin lies outside the hull (found without it, see
  /// origin_outside_wrench_hull()): such grasps then get the zero quality, volume 0
  /// included. For callers that keep only force-closure grasps (the planner's ranking).
  bool skip_hull_without_force_closure = false;
  /// The volume needs the whole hull (volume_method; about 0.3-0.7 ms for 5-6 contacts). Without
  /// it (false), epsilon and the nearest facet come from an expanding polytope that builds
  /// only the part of the hull near the origin (tens of microseconds; equal to qhull's
  /// epsilon within 1e-9 relative, see the tests); volume is then 0, and the origin-outside
  /// test runs first. qhull is the fallback when the expansion breaks down numerically.
  bool compute_volume = true;
  /// Let qhull try without facet merging first ("Qt Q0", 3x faster when it succeeds),
  /// falling back to its merged 6-D defaults when it reports a precision error or an empty
  /// hull (near-degenerate sets such as some cylinder grasps: the failed try adds about a
  /// third). False: the defaults only (the reference the tests compare with). Same volume
  /// and epsilon within 1e-9 relative either way.
  bool fast_qhull = true;
  /// Which hull gives the volume (and then epsilon and the nearest facet); see
  /// HullVolumeMethod. Default: the expanding polytope, qhull as its fallback.
  HullVolumeMethod volume_method = HullVolumeMethod::polytope;
  /// False: grasp_quality() decides force_closure alone, as it would with epsilon (the same
  /// min-norm test, margin and flatness test), but stops the expanding polytope as soon as its
  /// nearest facet is farther from the origin than max(force_closure_margin, the flatness
  /// bound): the polytope lies inside the hull, so that proves force closure before epsilon is
  /// known. It then reports epsilon = 0, volume = 0 and a zero nearest_facet_normal whatever
  /// the answer; compute_volume is ignored. For callers that only filter by force closure.
  bool compute_epsilon = true;
  /// True: the caller has already found force closure for these contacts with grasp_quality()
  /// and this request less compute_epsilon / compute_volume (plan() scores every closing with
  /// compute_epsilon = false, then epsilon once per class of kept grasps). With
  /// compute_epsilon and without compute_volume, the min-norm test then does not run: force
  /// closure implies its answer (the origin near the hull), so the result is the same. Ignored
  /// otherwise. Default false; a wrong true gives a meaningless result.
  bool force_closure_known = false;
};

struct GraspQuality {
  bool force_closure = false;  ///< origin strictly inside the hull
  /// Distance from the origin to the nearest facet; 0 without force closure, and 0 always
  /// with WrenchSpaceRequest::compute_epsilon = false.
  double epsilon = 0.0;
  double volume = 0.0;  ///< hull volume; 0 when there is no full-dimensional hull
  /// True when the volume comes from qhull's hull of the joggled wrenches ('QJ', approximate
  /// to about 1e-11 relative): qhull answered (volume_method qhull, or the polytope broke
  /// down) and failed on the exact wrenches with both option sets; force closure and epsilon
  /// then come from the min-norm point and the expanding polytope, as without the volume.
  /// False (default): an exact hull (the polytope's or qhull's), or no hull.
  bool volume_joggled = false;
  /// Unit outward normal of the facet whose hyperplane has the largest offset (the nearest
  /// facet when the origin is inside; the most separating one when it is outside), for
  /// checks; zero when there is no full-dimensional hull.
  Eigen::Matrix<double, 6, 1> nearest_facet_normal = Eigen::Matrix<double, 6, 1>::Zero();
};

/// The 6-D wrenches of the cone edges of all contacts, in columns, contact by contact.
///
/// Each contact pushes on the object with a unit normal force along -normal (into the
/// surface), so edge k of contact i is f = -n + mu (cos a_k t1 + sin a_k t2), a_k = 2 pi k / m,
/// m = cone_edges: its normal component is 1 and its length sqrt(1 + mu^2), as GraspIt! builds
/// its cones (not normalised to unit length). The wrench is (f, (p - c) x f / rho).
///
/// t1 is the tangential part of, in this order, the first that is not (nearly) parallel to n
/// (tangential part below 1e-6 rho; 1e-9 for `tangent`): the contact's own `tangent`; p - c;
/// then, over the other contacts j with d_j = p_j - p_i, the mean of d_j; the mean of
/// |d_j|^2 / rho^2 d_j; the mean of their unit normals; and last the coordinate axis least
/// aligned with n (the first of equals). Every choice but the last moves with the grasp, and
/// none depends on the order of the contacts, so the quality is invariant under a rigid
/// motion of contacts and centre of mass and under a permutation of the contacts; only a
/// grasp symmetric about a contact's normal (a regular tetrahedron about the centre of mass)
/// reaches the coordinate axis. t2 = n x t1. Throws InputError for cone_edges < 3, max_radius <= 0,
/// a negative or non-finite mu, a zero or non-finite normal, a non-finite position or centre of
/// mass.
Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const std::vector<Contact>& contacts,
                                                          const WrenchSpaceRequest& request);

/// Quality of the convex hull of given 6-D wrenches (columns): force closure, epsilon,
/// volume, nearest facet, from the hull request.volume_method names (the origin inside the
/// hull or not). Fewer than 7 wrenches or a flat set (the centred wrenches span fewer than 6
/// dimensions, relative tolerance 1e-9) give the zero quality without building a hull. When
/// qhull answers and fails with both option sets (its 6-D topology errors on some planar
/// grasps), force closure and epsilon come from the expanding polytope and the volume from
/// the joggled hull (GraspQuality::volume_joggled). Nothing is printed. Thread-safe (one
/// polytope per thread, one qhull instance per call). Uses request.force_closure_margin,
/// volume_method and fast_qhull only.
GraspQuality wrench_hull_quality(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches,
                                 const WrenchSpaceRequest& request = {});

/// Distance from the origin to the convex hull of the wrenches (columns); 0 when the origin
/// lies in the hull (up to roundoff, about 1e-12 of the largest wrench), infinity for none.
/// Wolfe's minimum-norm-point algorithm: no hull, microseconds. Thread-safe.
double wrench_hull_distance(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches);

/// True when the grasp certainly lacks force closure because the origin lies outside the hull
/// of its wrenches (distance above 1e-9 of the largest wrench), or there are fewer than 7
/// wrenches, or they are flat. False does not mean force closure: the origin may lie on the
/// boundary. A cheap test for loops such as the simulator's back-off, before grasp_quality().
bool origin_outside_wrench_hull(const std::vector<Contact>& contacts,
                                const WrenchSpaceRequest& request = {});

/// Quality of a grasp: wrench_hull_quality(contact_wrenches(contacts, request), request).
/// Degenerate input (no contacts, fewer than 7 wrenches, a flat set such as two contacts)
/// gives force_closure = false, epsilon = 0 and no output from qhull. Thread-safe.
GraspQuality grasp_quality(const std::vector<Contact>& contacts,
                           const WrenchSpaceRequest& request = {});

/// What fixes a grasp's wrench set up to an orthogonal map of R^6: per contact, in the given
/// order, its friction mu and the three vectors contact_wrenches() builds its cone from (the
/// lever arm (p - c) / rho, the unit normal n, the first edge direction t1), and the Gram
/// matrix of those 3 n vectors.
///
/// Why it suffices: equal Gram matrices give an orthogonal 3 x 3 map Q (a rotation or a
/// reflection about the centre of mass) taking each vector of one grasp to the matching one of
/// the other. Then t2 = n x t1 goes to det(Q) Q t2, so edge k goes to edge -k (mod m) of the
/// same cone, the set of forces to Q f and the torques l x f to det(Q) Q (l x f): the wrenches
/// move by the orthogonal block map diag(Q, det(Q) Q) of R^6, which keeps force closure,
/// epsilon and the hull volume exactly.
struct WrenchCongruenceKey {
  std::vector<double> mu;    ///< per contact, in order
  Eigen::Matrix3Xd vectors;  ///< 3 x (3 n): contact i's l, n, t1 in columns 3i .. 3i + 2
  Eigen::MatrixXd gram;      ///< vectors^T vectors
};

/// The key of `contacts` (checked as contact_wrenches() checks them; same t1).
WrenchCongruenceKey wrench_congruence_key(const std::vector<Contact>& contacts,
                                          const WrenchSpaceRequest& request = {});

/// Whether two keys are equal: the same number of contacts, equal mu (1e-12 relative) and Gram
/// entries within `tolerance` (the vectors are at most of unit length, so this is relative to
/// them). Congruent grasps share force closure, epsilon and volume up to qhull's roundoff
/// (about 1e-12 relative: the tests check 1e-9).
bool congruent(const WrenchCongruenceKey& a, const WrenchCongruenceKey& b, double tolerance = 1e-9);

/// The orthogonal 6 x 6 map diag(Q, det(Q) Q) taking the wrenches of the grasp of `from` to
/// those of the grasp of `to` (as a set), Q the orthogonal 3 x 3 map closest to taking
/// from.vectors to to.vectors (orthogonal Procrustes, reflections allowed). For congruent
/// keys; e.g. to carry a nearest facet normal from one grasp to a congruent one.
Eigen::Matrix<double, 6, 6> congruence_map(const WrenchCongruenceKey& from,
                                           const WrenchCongruenceKey& to);

}  // namespace primgrasp
