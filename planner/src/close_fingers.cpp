#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <string>
#include <vector>

#include "pad_contacts.hpp"

namespace primgrasp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Per moved link of the DOF being closed: what the step sizing knows of its distances.
struct LinkTrack {
  double exact = kInf;         ///< last exact object distance (m)
  double moved_since = 0.0;    ///< bound of how far it moved since `exact` was measured (m)
  double obstacle = kInf;      ///< lower bound of its distance to the object or the table (m)
  double rate = 0.0;           ///< bound of its points' motion per unit DOF (m)
  bool is_exact = false;       ///< `obstacle` is exact (no motion since the FCL query)
  bool moving = false;         ///< some joint of its chain is not latched
  bool on_table = false;       ///< `obstacle` is the table's distance
  double object_lower = kInf;  ///< lower bound of its object distance (m)
  double table = kInf;         ///< its table distance (m), +inf without a table
  double points = kInf;        ///< lower bound of its distance to the observed points (m)
  /// The last answer of distance_to_obstacles (a lower bound, exact below its cutoff) and a
  /// bound of how far the link moved since (m): points_known - points_moved bounds `points`.
  double points_known = 0.0, points_moved = 0.0;
  bool leap_points_measured = false;  ///< leap_points is an answer at the leap's far end
  bool on_points = false;             ///< `obstacle` is the observed points' distance
  /// Unit, from the object's nearest point to the link's, when `exact` is exact and > 0.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  bool has_normal = false;
  /// The exact distance measured before `exact` and the closing progress (sign * DOF) of both (for
  /// the rate at which the distance actually falls).
  double previous_exact = kInf, previous_exact_dof = 0.0, exact_dof = 0.0;
  /// At a leap's far end (FingerClosing::try_leap): the lower bound of the obstacle distance
  /// there, the table's and the observed points' distances, and whether the object distance
  /// was measured exactly.
  double leap_obstacle = kInf, leap_table = kInf, leap_points = kInf;
  bool leap_measured = false;
  LinkObjectDistance nearest;       ///< the answer of `exact`
  LinkObjectDistance leap_nearest;  ///< the answer at the leap's far end, when leap_measured
  /// The directional steps worked out for this step's configuration (NaN: not yet): the
  /// object's (with `plane_tried`: the link-plane bound too) and the table's. They change
  /// only when the link's distance does, so the re-sizing of a step after an exact query of
  /// another link reuses them.
  double object_step = std::numeric_limits<double>::quiet_NaN();
  double table_step = std::numeric_limits<double>::quiet_NaN();
  bool plane_tried = false;
};

/// The observed points are measured again when a link's bound of their distance falls below
/// kPointsRefresh (m), by a query that may stop at kPointsCutoff (m): links farther away cost
/// no octree traversal, and a bound of 1 cm still lets a finger close in steps of about
/// 1 cm / its rate.
constexpr double kPointsRefresh = 0.01;
constexpr double kPointsCutoff = 0.02;
/// A leap is tried only when it is at least this much longer than the conservative step.
constexpr double kLeapGain = 1.5;
/// The rate at which a distance fell over the last step, times this, is what a leap assumes.
constexpr double kLeapFallMargin = 1.5;

/// The support function of a convex primitive: max over its points x of n . x (n unit, object
/// frame). nullopt for a primitive whose collision geometry is not the exact convex shape.
std::optional<double> object_support(const Primitive& primitive, const Eigen::Vector3d& n) {
  if (const auto* s = std::get_if<Sphere>(&primitive)) return n.dot(s->center) + s->radius;
  if (const auto* c = std::get_if<Cylinder>(&primitive)) {
    const double a = std::abs(n.dot(c->axis));
    return n.dot(c->center) + 0.5 * c->height * a + c->radius * std::sqrt(std::max(0.0, 1 - a * a));
  }
  if (const auto* b = std::get_if<Box>(&primitive)) {
    const Eigen::Vector3d local = b->orientation.normalized().toRotationMatrix().transpose() * n;
    return n.dot(b->center) + 0.5 * local.cwiseAbs().dot(b->size);
  }
  if (const auto* p = std::get_if<PlanePatch>(&primitive)) {
    const Eigen::Vector3d y = p->normal.cross(p->x_axis);
    return n.dot(p->center - 0.5 * kPlanePatchThickness * p->normal) +
           0.5 * (p->width * std::abs(n.dot(p->x_axis)) + p->height * std::abs(n.dot(y)) +
                  kPlanePatchThickness * std::abs(n.dot(p->normal)));
  }
  return std::nullopt;
}

/// Points whose convex hull, grown by their rounding, holds a convex primitive (object frame):
/// a box's or a plane patch's slab corners, a sphere's centre, a cylinder's circumscribed
/// 16-gon prism (at most 2% of its radius outside it). Empty for any other primitive.
void add_object_support_points(const Primitive& primitive,
                               std::vector<ClosingChains::SupportPoint>& points) {
  if (const auto* s = std::get_if<Sphere>(&primitive)) {
    points.push_back({s->center, s->radius});
  } else if (const auto* c = std::get_if<Cylinder>(&primitive)) {
    const Eigen::Vector3d axis = c->axis.normalized();
    const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
    constexpr int kSides = 16;
    const double r = c->radius / std::cos(M_PI / kSides);
    for (int i = 0; i < kSides; ++i) {
      const double a = 2.0 * M_PI * i / kSides;
      const Eigen::Vector3d radial = r * (std::cos(a) * u + std::sin(a) * v);
      for (double z : {-0.5 * c->height, 0.5 * c->height})
        points.push_back({c->center + z * axis + radial, 0.0});
    }
  } else if (const auto* b = std::get_if<Box>(&primitive)) {
    const Eigen::Matrix3d R = b->orientation.normalized().toRotationMatrix();
    for (int i = 0; i < 8; ++i)
      points.push_back({b->center + R * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * b->size.x(),
                                                        (i & 2 ? 0.5 : -0.5) * b->size.y(),
                                                        (i & 4 ? 0.5 : -0.5) * b->size.z()),
                        0.0});
  } else if (const auto* p = std::get_if<PlanePatch>(&primitive)) {
    const Eigen::Vector3d y = p->normal.cross(p->x_axis);
    for (int i = 0; i < 8; ++i)
      points.push_back({p->center + (i & 1 ? 0.5 : -0.5) * p->width * p->x_axis +
                            (i & 2 ? 0.5 : -0.5) * p->height * y -
                            (i & 4 ? 1.0 : 0.0) * kPlanePatchThickness * p->normal,
                        0.0});
  }
}

/// Points whose convex hulls, grown by their rounding, hold a shape (link frame).
void add_support_points(const LinkShape& s, std::vector<ClosingChains::SupportPoint>& points) {
  switch (s.type) {
    case LinkShape::Type::Box:
      for (int i = 0; i < 8; ++i)
        points.push_back({s.origin * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * s.box_size.x(),
                                                     (i & 2 ? 0.5 : -0.5) * s.box_size.y(),
                                                     (i & 4 ? 0.5 : -0.5) * s.box_size.z()),
                          0.0});
      break;
    case LinkShape::Type::Capsule:
      points.push_back({s.origin * Eigen::Vector3d(0, 0, 0.5 * s.length), s.radius});
      points.push_back({s.origin * Eigen::Vector3d(0, 0, -0.5 * s.length), s.radius});
      break;
    case LinkShape::Type::Sphere:
      points.push_back({s.origin.translation(), s.radius});
      break;
    case LinkShape::Type::Cylinder:
      for (int i = 0; i < 8; ++i) {
        const double a = i * M_PI / 4.0, r = s.radius / std::cos(M_PI / 8.0);  // octagon
        for (double z : {-0.5 * s.length, 0.5 * s.length})
          points.push_back({s.origin * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z), 0.0});
      }
      break;
  }
}

/// What a closing knows of a link's object distance at its end, to spare collect_contacts
/// the FCL queries it would repeat.
struct KnownDistance {
  bool valid = false;
  double lower = 0.0;          ///< m, a lower bound of the distance
  bool exact = false;          ///< `nearest` is the FCL answer at the final configuration
  LinkObjectDistance nearest;  ///< when `exact`
};

/// collect_contacts, skipping links whose known lower bound is outside the band and reusing
/// the exact answers: the same contacts as querying every link again.
void collect_contacts_known(const ContactWorld& world, const CloseRequest& request,
                            const std::vector<KnownDistance>* known, std::vector<Contact>& contacts,
                            std::vector<int>& contact_links, int& queries) {
  contacts.clear();
  contact_links.clear();
  const HandCollisionModel& hand = world.hand();
  const int n = static_cast<int>(hand.hand().links().size());
  for (int l = 0; l < n; ++l) {
    if (!hand.has_geometry(l) || world.object_distance_lower_bound(l) >= request.contact_band)
      continue;
    const KnownDistance* k = known ? &(*known)[static_cast<size_t>(l)] : nullptr;
    if (k && k->valid && k->lower >= request.contact_band) continue;
    const bool reuse = k && k->valid && k->exact;
    queries += reuse ? 0 : 1;
    // Only a distance within the band matters here: a query exact below the band and free to
    // stop short above it finds every contact, with the exact nearest points, and prunes most
    // of the object for the links that are not touching.
    const LinkObjectDistance d =
        reuse ? k->nearest
              : world.distance_to_object(l, DistanceTolerance{0.99, request.contact_band});
    if (d.distance >= request.contact_band) continue;
    const Contact nearest = world.contact(l, d, request.mu);
    PadPatchRequest patch_request;
    patch_request.merge_radius = request.merge_radius;
    const std::vector<Contact> found =
        is_pad_link(hand.hand(), l) ? pad_patch_contacts(world, l, nearest, d.p_link, patch_request)
                                    : std::vector<Contact>{nearest};
    for (const Contact& c : found) {
      bool merged = false;
      for (size_t i = 0; i < contacts.size(); ++i)
        if (contact_links[i] == l &&
            (contacts[i].position - c.position).norm() < request.merge_radius)
          merged = true;
      if (!merged) {
        contacts.push_back(c);
        contact_links.push_back(l);
      }
    }
  }
}

/// One closing of the fingers: the model (world, request, chains) and the closing's state
/// (the hand state, each moved link's LinkTrack, scratch sized once: no allocation per step).
/// close_dof() reads as the algorithm: bound every moving link's distance, size a step that
/// is certified free of contact, latch or stop the blocked links, then leap or take the step.
class FingerClosing {
 public:
  FingerClosing(ContactWorld& world, const HandState& start, const CloseRequest& request,
                const ClosingChains& chains);

  /// Closes every closing DOF in turn, then collects the contacts.
  CloseResult run();

 private:
  enum class Blocking { None, Latched, Stopped };

  void close_dof(int f);
  void start_dof(int f);
  void bound_distances();
  double size_step();
  Blocking latch_or_stop_blocked_links();
  bool any_link_moving() const;
  void remember_joints_before_step();
  double motion_since_step_start(size_t i) const;
  bool joints_moved_since_step_start() const;
  double leap_length(double dof_before) const;
  bool try_leap(double dof_before, double leap);
  void accept_leap();
  bool take_certified_step(double dof_before, double max_step, bool leap_tried);
  void record_known_distances();

  void measure_exactly(size_t i);
  double points_lower_bound(LinkTrack& t, int link);
  void accept_exact(LinkTrack& t, const LinkObjectDistance& d, double table, double points);
  double certified_step(size_t i, double cap, bool& by_surroundings);
  double directional_step(size_t i, const Eigen::Vector3d& n, double h, double floor) const;
  double link_support(const ClosingChains::MovedLink& m, const Eigen::Vector3d& toward) const;
  double link_plane_step(size_t i, const Eigen::Vector3d& n, double floor) const;
  double chain_plane_step(size_t i, const Eigen::Vector3d& n, double floor) const;

  ContactWorld& world_;
  const CloseRequest& request_;
  const ClosingChains& chains_;
  const HandModel& hand_;
  const std::vector<HandJoint>& joints_;
  const std::vector<HandDof>& dofs_;
  const Eigen::Isometry3d T_object_palm_;
  const double band_, half_band_;
  /// The queries sizing steps: lower bounds, exact below the band (so blocking is decided
  /// exactly, and an answer within the band is the exact distance and nearest points).
  const DistanceTolerance tolerance_;
  const bool has_table_;
  const Object& body_;
  /// The directional bound needs the object convex: one exact convex primitive.
  bool convex_object_ = false;
  /// The object's support points, for the bound of a plane carried by the link.
  std::vector<ClosingChains::SupportPoint> object_points_;

  CloseResult result_;
  std::vector<LinkTrack> track_;
  std::vector<double> joints_before_;
  std::vector<char> joints_latched_before_;
  std::vector<KnownDistance> known_;

  // The DOF being closed. Closing drives it towards its closed end: up for closing_sign +1
  // (the Barrett's fingers), down for -1 (a gripper's opening). Steps and leaps are lengths
  // of that progress, sign * DOF, and a joint turns the way of sign * multiplier.
  int f_ = -1;
  double sign_ = 1.0, closed_end_ = 0.0;
  const std::vector<ClosingChains::MovedLink>* moved_ = nullptr;
  size_t n_ = 0;  ///< moved_->size()
};

FingerClosing::FingerClosing(ContactWorld& world, const HandState& start,
                             const CloseRequest& request, const ClosingChains& chains)
    : world_(world),
      request_(request),
      chains_(chains),
      hand_(world.hand().hand()),
      joints_(hand_.joints()),
      dofs_(hand_.dofs()),
      T_object_palm_(world.palm_pose()),
      band_(request.contact_band),
      half_band_(0.5 * request.contact_band),
      tolerance_{request.distance_tolerance, request.contact_band},
      has_table_(world.table().has_value()),
      body_(world.object().object()) {
  result_.state = start;
  world_.set_configuration(T_object_palm_, result_.state);
  convex_object_ = world_.object().exact_primitives() && body_.primitives.size() == 1 &&
                   !body_.mesh && object_support(body_.primitives[0], Eigen::Vector3d::UnitZ());
  size_t most_links = 0;
  for (size_t f = 0; f < dofs_.size(); ++f)
    most_links = std::max(most_links, chains_.moved_links(static_cast<int>(f)).size());
  track_.resize(most_links);
  joints_before_.assign(joints_.size(), 0.0);
  joints_latched_before_.assign(joints_.size(), 0);
  known_.resize(hand_.links().size());
  if (convex_object_) add_object_support_points(body_.primitives[0], object_points_);
}

CloseResult FingerClosing::run() {
  for (int f = 0; f < static_cast<int>(dofs_.size()); ++f) {
    if (dofs_[f].closes()) close_dof(f);
    if (request_.stop_at_table && result_.touched_table) return std::move(result_);
  }
  collect_contacts_known(world_, request_, &known_, result_.contacts, result_.contact_links,
                         result_.distance_queries);
  return std::move(result_);
}

void FingerClosing::close_dof(int f) {
  start_dof(f);
  for (int step = 0; step < request_.max_steps_per_dof; ++step) {
    bound_distances();
    const double max_step = size_step();
    const Blocking blocking = latch_or_stop_blocked_links();
    if (blocking == Blocking::Stopped) break;
    if (blocking == Blocking::Latched) continue;  // the rates changed: size the step again
    if (!any_link_moving() || max_step <= 0.0) break;

    const double dof_before = result_.state.dofs()[f];
    remember_joints_before_step();
    const double leap = leap_length(dof_before);
    const bool leap_tried = leap > kLeapGain * max_step;
    if (leap_tried && try_leap(dof_before, leap)) {
      accept_leap();
      ++result_.steps;
      if (!joints_moved_since_step_start()) break;
      continue;
    }
    if (!take_certified_step(dof_before, max_step, leap_tried)) break;  // joints at their limits
  }
  record_known_distances();
}

void FingerClosing::start_dof(int f) {
  f_ = f;
  sign_ = dofs_[f].closing_sign < 0 ? -1.0 : 1.0;
  closed_end_ = sign_ > 0.0 ? dofs_[f].upper : dofs_[f].lower;
  moved_ = &chains_.moved_links(f);
  n_ = moved_->size();
  // Per moved link: the last exact object distance and how far the link may have moved
  // since (sum of the motion bounds of the steps taken): exact - moved is a lower bound that
  // saves FCL queries for links that do not limit the step.
  std::fill(track_.begin(), track_.begin() + static_cast<std::ptrdiff_t>(n_), LinkTrack{});
}

/// Lower bounds of every moving link's obstacle distance (a link still exact keeps its own).
void FingerClosing::bound_distances() {
  for (size_t i = 0; i < n_; ++i) {
    LinkTrack& t = track_[i];
    const ClosingChains::MovedLink& m = (*moved_)[i];
    t.moving = false;
    t.rate = 0.0;  // m per unit DOF
    t.object_step = t.table_step = std::numeric_limits<double>::quiet_NaN();
    for (const ClosingChains::ChainJoint& c : m.chain)
      if (!result_.state.latched(c.joint)) {
        t.moving = true;
        t.rate += std::abs(joints_[c.joint].multiplier) * c.lever;
      }
    if (!t.moving) continue;
    if (t.moved_since == 0.0 && t.exact < kInf) continue;  // still exact
    t.is_exact = false;
    double lower = world_.object_distance_lower_bound(m.link);
    if (t.exact < kInf) lower = std::max(lower, t.exact - t.moved_since);
    t.object_lower = lower;
    t.table = has_table_ ? world_.distance_to_table(m.link) : kInf;
    t.points = points_lower_bound(t, m.link);
    t.obstacle = std::min({lower, t.table, t.points});
    t.on_table = t.table <= lower && t.table <= t.points;
    t.on_points = t.points < t.table && t.points <= lower;
  }
}

/// The step every moving link certifies, with exact distances where a link may be blocked or
/// limits the step, until the limiting link's value is exact.
double FingerClosing::size_step() {
  for (;;) {
    for (size_t i = 0; i < n_; ++i)
      if (track_[i].moving && !track_[i].is_exact && track_[i].obstacle < band_) measure_exactly(i);
    double max_step = sign_ * (closed_end_ - result_.state.dofs()[f_]);
    int limiting = -1;
    bool limited_by_surroundings = false;
    for (size_t i = 0; i < n_; ++i) {
      const LinkTrack& t = track_[i];
      if (!t.moving || t.rate <= 0.0 || t.obstacle < band_) continue;
      bool by_surroundings = false;
      const double s = certified_step(i, max_step, by_surroundings);
      if (s < max_step)
        max_step = s, limiting = static_cast<int>(i), limited_by_surroundings = by_surroundings;
    }
    // An exact object distance cannot lengthen a step the table or the points limit.
    if (limiting < 0 || track_[limiting].is_exact || limited_by_surroundings) return max_step;
    measure_exactly(static_cast<size_t>(limiting));
  }
}

/// Blocked links: breakaway joints latch (the link stays, the rest of the finger closes on);
/// any other joint moving the link stops the finger.
FingerClosing::Blocking FingerClosing::latch_or_stop_blocked_links() {
  bool latched_now = false;
  for (size_t i = 0; i < n_; ++i) {
    if (!track_[i].moving || track_[i].obstacle >= band_) continue;
    result_.touched_table |= track_[i].on_table;
    result_.touched_obstacle |= track_[i].on_points;
    const std::vector<ClosingChains::ChainJoint>& chain = (*moved_)[i].chain;
    bool all_breakaway = true;
    for (const ClosingChains::ChainJoint& c : chain)
      if (!result_.state.latched(c.joint) && !joints_[c.joint].breakaway) all_breakaway = false;
    if (!all_breakaway) return Blocking::Stopped;
    for (const ClosingChains::ChainJoint& c : chain)
      if (!result_.state.latched(c.joint)) result_.state.latch(hand_, c.joint);
    latched_now = true;
  }
  return latched_now ? Blocking::Latched : Blocking::None;
}

bool FingerClosing::any_link_moving() const {
  bool any_moving = false;
  for (size_t i = 0; i < n_; ++i) any_moving |= track_[i].moving && track_[i].rate > 0.0;
  return any_moving;
}

void FingerClosing::remember_joints_before_step() {
  for (int j : dofs_[f_].joints) {
    joints_before_[j] = result_.state.joints()[j];
    joints_latched_before_[j] = result_.state.latched(j);
  }
}

/// A bound of how far moved link i's points moved since remember_joints_before_step().
double FingerClosing::motion_since_step_start(size_t i) const {
  double motion = 0.0;
  for (const ClosingChains::ChainJoint& c : (*moved_)[i].chain)
    motion += std::abs(result_.state.joints()[c.joint] - joints_before_[c.joint]) * c.lever;
  return motion;
}

bool FingerClosing::joints_moved_since_step_start() const {
  bool joints_moved = false;
  for (int j : dofs_[f_].joints) joints_moved |= result_.state.joints()[j] != joints_before_[j];
  return joints_moved;
}

// A leap: a step longer than every link's conservative one, accepted only when the distances
// at its far end certify the whole interval. A distance is Lipschitz in the DOF with the
// link's rate, so from each end it stays above half the band for (obstacle - half_band) /
// rate; when the two reaches together cover the step (in the actual motion of the joints),
// no point of the interval comes closer than half the band, exactly as for conservative
// steps: nothing thin can be tunnelled through. Tried where the last step showed a link's
// distance falling slower than its rate allows (fingers sweeping past the object); else, or
// when the far end does not certify it, the conservative step.

/// The leap the last step's falling distances allow.
double FingerClosing::leap_length(double dof_before) const {
  double leap = sign_ * (closed_end_ - dof_before);
  for (size_t i = 0; i < n_; ++i) {
    const LinkTrack& t = track_[i];
    if (!t.moving || t.rate <= 0.0) continue;
    double fall = t.rate;  // distance lost per unit DOF the leap assumes
    if (t.is_exact && t.previous_exact < kInf && t.exact_dof > t.previous_exact_dof)
      fall = std::min(t.rate,
                      kLeapFallMargin * std::max(0.0, (t.previous_exact - t.exact) /
                                                          (t.exact_dof - t.previous_exact_dof)));
    leap = std::min(leap, 2.0 * (t.obstacle - half_band_) / (t.rate + fall));
  }
  return leap;
}

/// Poses the hand at the leap's far end and measures there what certifies it. True: the leap
/// is certified (the world stays posed there); false: the state is back at `dof_before` (the
/// world is still posed at the far end).
bool FingerClosing::try_leap(double dof_before, double leap) {
  result_.state.set_dof(hand_, f_, dof_before + sign_ * leap);
  world_.set_configuration(T_object_palm_, result_.state);
  bool leapt = true;
  for (size_t i = 0; i < n_ && leapt; ++i) {
    LinkTrack& t = track_[i];
    const int link = (*moved_)[i].link;
    t.leap_measured = false;
    if (!t.moving) continue;
    const double motion = motion_since_step_start(i);
    t.leap_table = has_table_ ? world_.distance_to_table(link) : kInf;
    t.leap_points = t.points_known - t.points_moved - motion;
    t.leap_points_measured = t.leap_points < kPointsRefresh;
    if (t.leap_points_measured) t.leap_points = world_.distance_to_obstacles(link, kPointsCutoff);
    double lower = world_.object_distance_lower_bound(link);
    if (t.exact < kInf) lower = std::max(lower, t.exact - t.moved_since - motion);
    const double surroundings = std::min(t.leap_table, t.leap_points);
    t.leap_obstacle = std::min(lower, surroundings);
    const double reach_before = t.obstacle - half_band_;
    if (reach_before + t.leap_obstacle - half_band_ >= motion) continue;
    if (surroundings <= lower) {
      leapt = false;  // the table or the points limit: an exact object distance cannot help
      break;
    }
    t.leap_nearest = world_.distance_to_object(link, tolerance_);
    ++result_.distance_queries;
    t.leap_measured = true;
    t.leap_obstacle = std::min(t.leap_nearest.lower, surroundings);
    leapt = reach_before + t.leap_obstacle - half_band_ >= motion;
  }
  if (!leapt) result_.state.set_dof(hand_, f_, dof_before);
  return leapt;
}

/// The far end's exact distances become the links' exact ones; the others moved.
void FingerClosing::accept_leap() {
  for (size_t i = 0; i < n_; ++i) {
    LinkTrack& t = track_[i];
    const double motion = motion_since_step_start(i);
    if (t.moving && t.leap_points_measured) {
      t.points_known = t.leap_points;
      t.points_moved = 0.0;
    } else {
      t.points_moved += motion;
    }
    if (t.moving && t.leap_measured)
      accept_exact(t, t.leap_nearest, t.leap_table, t.points_known - t.points_moved);
    else
      t.moved_since += motion;
  }
}

/// The certified step, in place. Both bounds assume every unlatched joint turns at most
/// |multiplier| per unit DOF and latched ones not at all (limits only make it less); the
/// hand's own coupling has the last word: on a violation go back to the DOF value before the
/// step, which restores its joints, and halve. False when no joint moved (every joint of the
/// finger at a limit).
bool FingerClosing::take_certified_step(double dof_before, double max_step, bool leap_tried) {
  double delta = max_step;
  for (int tries = 0; tries < 30; ++tries) {
    result_.state.set_dof(hand_, f_, dof_before + sign_ * delta);
    bool ok = true;
    for (int j : dofs_[f_].joints) {
      const double turned = std::abs(result_.state.joints()[j] - joints_before_[j]);
      const double allowed =
          joints_latched_before_[j] ? 0.0 : std::abs(joints_[j].multiplier) * delta;
      ok = ok && turned <= allowed * (1 + 1e-9) + 1e-12;
    }
    if (ok) break;
    result_.state.set_dof(hand_, f_, dof_before);
    delta *= 0.5;
  }
  const bool joints_moved = joints_moved_since_step_start();
  ++result_.steps;
  for (size_t i = 0; i < n_; ++i) {
    const double motion = motion_since_step_start(i);
    track_[i].moved_since += motion;
    track_[i].points_moved += motion;
  }
  // After a failed leap the world is posed at the leap's far end: pose it here.
  if (joints_moved || leap_tried) world_.set_configuration(T_object_palm_, result_.state);
  return joints_moved;
}

/// What this DOF's closing knows of its links at its end (later DOFs do not move them, or
/// overwrite this), for collect_contacts_known.
void FingerClosing::record_known_distances() {
  for (size_t i = 0; i < n_; ++i) {
    const LinkTrack& t = track_[i];
    KnownDistance& k = known_[static_cast<size_t>((*moved_)[i].link)];
    k.valid = t.exact < kInf;
    k.lower = t.exact - t.moved_since;
    k.exact = k.valid && t.moved_since == 0.0;
    if (k.exact) k.nearest = t.nearest;
  }
}

/// The link's bound of its distance to the observed points, measured again when it is below
/// kPointsRefresh.
double FingerClosing::points_lower_bound(LinkTrack& t, int link) {
  if (t.points_known - t.points_moved < kPointsRefresh) {
    t.points_known = world_.distance_to_obstacles(link, kPointsCutoff);
    t.points_moved = 0.0;
  }
  return t.points_known - t.points_moved;
}

/// An exact object distance of moved link i, at the current configuration.
void FingerClosing::measure_exactly(size_t i) {
  const int link = (*moved_)[i].link;
  const LinkObjectDistance d = world_.distance_to_object(link, tolerance_);
  ++result_.distance_queries;
  accept_exact(track_[i], d, has_table_ ? world_.distance_to_table(link) : kInf,
               points_lower_bound(track_[i], link));
}

/// Takes `d` (an answer of distance_to_object at the current configuration), the table
/// distance `table` and the observed points' distance `points` there as the link's exact
/// distances.
void FingerClosing::accept_exact(LinkTrack& t, const LinkObjectDistance& d, double table,
                                 double points) {
  t.previous_exact = t.exact;
  t.previous_exact_dof = t.exact_dof;
  t.exact_dof = sign_ * result_.state.dofs()[f_];
  t.nearest = d;
  t.exact = d.lower;
  // On a convex primitive (the only object with a normal here) `lower` is 0 exactly when
  // `distance` is: the normal is defined for a link apart from the object.
  t.has_normal = convex_object_ && d.distance > 0.0;
  if (t.has_normal) t.normal = (d.p_link - d.p_object).normalized();
  t.has_normal = t.has_normal && t.normal.allFinite() && t.normal.squaredNorm() > 0.5;
  t.moved_since = 0.0;
  t.is_exact = true;
  t.object_step = std::numeric_limits<double>::quiet_NaN();
  t.object_lower = t.exact;
  t.table = table;
  t.points = points;
  t.obstacle = std::min({t.exact, t.table, t.points});
  t.on_table = t.table <= t.exact && t.table <= t.points;
  t.on_points = t.points < t.table && t.points <= t.exact;
}

// Directional bound of a step: the largest DOF step over which no point of link i crosses
// the plane n . x = h + half_band_, for an obstacle held in n . x <= h (the object, convex,
// through its support function; the table). Each chain joint k turns its points by
// alpha_k <= |m_k| step; composed distal first, a point's motion along -n is at most
// alpha_k (its approach rate about axis k, + its rounding, + the shift of the distal
// joints) + alpha_k^2 lever_k / 2, so a point with gap g is safe while
// g - A step - B step^2 >= 0, for every step up to that one (the motion is monotone):
// tunnelling is impossible. Far tighter than the lever bound when the link sweeps past
// the obstacle or meets it at an angle.
// `floor`: the lever bound it would replace, returned when the directional one is no larger.
double FingerClosing::directional_step(size_t i, const Eigen::Vector3d& n, double h,
                                       double floor) const {
  const ClosingChains::MovedLink& m = (*moved_)[i];
  // Per axis, the approach rate of a link point p (link frame) about it is affine in p:
  // n . (d x (x - o)) = (x - o) . (n x d) with x = T p, so p . R^T (n x d) + (t - o) . (n x
  // d): worked out once per call, one dot product per point and axis.
  struct Axis {
    Eigen::Vector3d rate = Eigen::Vector3d::Zero();  // R^T (n x d), link frame
    double offset = 0.0;      // (t - o) . (n x d); a prismatic axis: n . d, its whole rate
    double multiplier = 0.0;  // |m_k|
    bool prismatic = false;
  };
  constexpr size_t kMaxChain = 8;
  if (m.chain.size() > kMaxChain) return floor;
  Axis axes[kMaxChain];
  size_t count = 0;
  double B = 0.0, distal = 0.0, fastest = 0.0;
  const Eigen::Isometry3d& T = world_.link_pose(m.link);
  const Eigen::Matrix3d Rt = T.linear().transpose();
  for (const ClosingChains::ChainJoint& c : m.chain) {  // distal first
    if (result_.state.latched(c.joint)) continue;
    const HandJoint& J = joints_[c.joint];
    const double mk = std::abs(J.multiplier);
    B += mk * (0.5 * mk * c.lever + distal);
    distal += mk * c.lever;
    fastest = std::max(fastest, mk);
    const Eigen::Isometry3d& Tj = world_.link_pose(J.child_link);
    // The axis direction, signed by the closing.
    const Eigen::Vector3d d = (J.multiplier * sign_ < 0 ? -1.0 : 1.0) * (Tj.linear() * J.axis);
    Axis& a = axes[count++];
    a.multiplier = mk;
    a.prismatic = J.type == JointType::Prismatic;
    if (a.prismatic) {
      a.offset = n.dot(d);
    } else {
      const Eigen::Vector3d b = n.cross(d);
      a.rate = Rt * b;
      a.offset = b.dot(T.translation() - Tj.translation());
    }
  }
  if (fastest == 0.0) return kInf;
  const Eigen::Vector3d n_link = Rt * n;
  const double n_offset = n.dot(T.translation()) - h - half_band_;
  double best = 1.0 / fastest;  // joints turn at most 1 rad (the sine bound holds)
  for (const ClosingChains::SupportPoint& p : m.support) {
    const double gap = n_link.dot(p.point) + n_offset - p.round;
    if (gap <= 0.0) return floor;
    double A = 0.0;
    for (size_t k = 0; k < count; ++k) {
      const Axis& a = axes[k];
      const double w = a.prismatic ? a.offset : a.rate.dot(p.point) + a.offset - p.round;
      A += a.multiplier * std::max(0.0, -w);
    }
    best = std::min(best, 2.0 * gap / (A + std::sqrt(A * A + 4.0 * B * gap)));
    if (best <= floor) return floor;
  }
  return best;
}
// The support of moved link m's points (with their rounding) along `toward`, object frame.
double FingerClosing::link_support(const ClosingChains::MovedLink& m,
                                   const Eigen::Vector3d& toward) const {
  const Eigen::Isometry3d& T = world_.link_pose(m.link);
  const Eigen::Vector3d toward_link = T.linear().transpose() * toward;
  double h = -kInf;
  for (const ClosingChains::SupportPoint& p : m.support)
    h = std::max(h, toward_link.dot(p.point) + p.round);
  return h + toward.dot(T.translation());
}
// Directional bound of a plane carried by the link: for a link turned by one revolute
// joint alone, the plane through its support point facing the object, normal -n (n from
// the object's nearest point to the link's), turns with it; in the link's frame the
// object's support points turn about the joint axis the other way. A point at r from the
// axis turned by alpha moves by (a x r) sin(alpha) - (1 - cos(alpha)) r_perp, so towards
// the plane by at most alpha max(0, -w) + alpha^2 / 2 max(0, u) (w, u the components
// along the plane's normal of a x r and r_perp): the point with gap g is safe while
// g - A step - B step^2 >= 0, as in directional_step. Far tighter than the bound of a
// plane fixed on the object when the link turns about an axis near the object (an inner
// link rolling round a box's edge next to its joint). `floor` as in directional_step.
// The same for a link turned by several revolute joints (a fingertip before its inner
// link latches). Relative to the link the object's points are turned about the chain's
// current axes, proximal first: T_link(s)^-1 x = T_link(0)^-1 X_distal^-1 ... X_proximal^-1
// x, each X_k a turn by alpha_k <= |m_k| step about joint k's current axis. Turn k moves a
// point towards the plane by at most alpha_k max(0, -w_k) + alpha_k^2 L_k / 2, plus alpha_k
// times how far the earlier turns moved it (w_k is 1-Lipschitz in the point), with L_k a
// bound of its distance from axis k then: its distance now plus the earlier turns' reach
// (each joint turns at most 1 rad). So again g - A step - B step^2 >= 0 keeps a point with
// gap g beyond the plane over the whole step. `floor` as in directional_step.
double FingerClosing::chain_plane_step(size_t i, const Eigen::Vector3d& n, double floor) const {
  const ClosingChains::MovedLink& m = (*moved_)[i];
  struct Axis {
    Eigen::Vector3d origin, direction, turn;  // turn: toward x direction
    double multiplier;
  };
  constexpr size_t kMaxChain = 8;
  if (m.chain.size() > kMaxChain || object_points_.empty()) return floor;
  const Eigen::Vector3d toward = -n;  // from the link to the object
  Axis axes[kMaxChain];
  size_t count = 0;
  double fastest = 0.0;
  for (auto c = m.chain.rbegin(); c != m.chain.rend(); ++c) {  // proximal first
    if (result_.state.latched(c->joint) || joints_[c->joint].multiplier == 0.0) continue;
    const HandJoint& J = joints_[c->joint];
    if (J.type == JointType::Prismatic) return floor;
    const Eigen::Isometry3d& Tj = world_.link_pose(J.child_link);
    // The object turns about -a relative to the link, a signed by the closing.
    const Eigen::Vector3d a =
        (J.multiplier * sign_ < 0 ? 1.0 : -1.0) * (Tj.linear() * J.axis).normalized();
    axes[count++] = {Tj.translation(), a, toward.cross(a), std::abs(J.multiplier)};
    fastest = std::max(fastest, std::abs(J.multiplier));
  }
  if (count == 0) return floor;
  const double h = link_support(m, toward);
  double best = 1.0 / fastest;  // joints turn at most 1 rad
  for (const ClosingChains::SupportPoint& p : object_points_) {
    const double gap = toward.dot(p.point) - p.round - h - half_band_;
    if (gap <= 0.0) return floor;
    double A = 0.0, B = 0.0;
    double reach = 0.0;  // sum of the earlier turns' L_j
    double shift = 0.0;  // sum of |m_j| L_j of the earlier turns
    for (size_t k = 0; k < count; ++k) {
      const Axis& ax = axes[k];
      const Eigen::Vector3d r = p.point - ax.origin;
      const double along = r.dot(ax.direction);
      const double L = std::sqrt(std::max(0.0, r.squaredNorm() - along * along)) + p.round + reach;
      A += ax.multiplier * std::max(0.0, -r.dot(ax.turn));
      B += ax.multiplier * (0.5 * ax.multiplier * L + shift);
      reach += L;
      shift += ax.multiplier * L;
    }
    best = std::min(best, 2.0 * gap / (A + std::sqrt(A * A + 4.0 * B * gap)));
    if (best <= floor) return floor;
  }
  return best;
}
double FingerClosing::link_plane_step(size_t i, const Eigen::Vector3d& n, double floor) const {
  const ClosingChains::MovedLink& m = (*moved_)[i];
  const ClosingChains::ChainJoint* turning = nullptr;
  for (const ClosingChains::ChainJoint& c : m.chain) {
    if (result_.state.latched(c.joint) || joints_[c.joint].multiplier == 0.0) continue;
    if (joints_[c.joint].type == JointType::Prismatic) return floor;
    if (turning != nullptr) return chain_plane_step(i, n, floor);
    turning = &c;
  }
  if (turning == nullptr || object_points_.empty()) return floor;
  const HandJoint& J = joints_[turning->joint];
  const double mk = std::abs(J.multiplier);
  const Eigen::Isometry3d& Tj = world_.link_pose(J.child_link);
  const Eigen::Vector3d origin = Tj.translation();
  // The object turns about -a relative to the link, a signed by the closing.
  const Eigen::Vector3d a =
      (J.multiplier * sign_ < 0 ? 1.0 : -1.0) * (Tj.linear() * J.axis).normalized();
  const Eigen::Vector3d toward = -n;  // from the link to the object
  const double h = link_support(m, toward);
  // For r = p - origin: toward . (a x r) = r . (toward x a), and toward . r_perp =
  // toward . r - (r . a)(toward . a).
  const Eigen::Vector3d turn = toward.cross(a);
  const double toward_a = toward.dot(a);
  double best = 1.0 / mk;  // the joint turns at most 1 rad
  for (const ClosingChains::SupportPoint& p : object_points_) {
    const double gap = toward.dot(p.point) - p.round - h - half_band_;
    if (gap <= 0.0) return floor;
    const Eigen::Vector3d r = p.point - origin;
    const double A = mk * std::max(0.0, -r.dot(turn));
    const double B = 0.5 * mk * mk * std::max(0.0, toward.dot(r) - r.dot(a) * toward_a);
    best = std::min(best, 2.0 * gap / (A + std::sqrt(A * A + 4.0 * B * gap)));
    if (best <= floor) return floor;
  }
  return best;
}
// The step link i certifies: for each obstacle the better of the lever bound and the
// directional one, the smaller over the obstacles; `by_surroundings`: the table or the
// observed points limit it. The directional bounds are only worked out when the lever bound is
// below `cap` (a step already certified by another link).
double FingerClosing::certified_step(size_t i, double cap, bool& by_surroundings) {
  LinkTrack& t = track_[i];
  double object_step = (t.object_lower - half_band_) / t.rate;
  double table_step = has_table_ ? (t.table - half_band_) / t.rate : kInf;
  if (object_step < cap && t.is_exact && t.has_normal) {
    if (std::isnan(t.object_step)) {
      const std::optional<double> h = object_support(body_.primitives[0], t.normal);
      if (h) object_step = directional_step(i, t.normal, *h, object_step);
      t.object_step = object_step;
      t.plane_tried = false;
    }
    object_step = t.object_step;
    if (object_step < cap && !t.plane_tried) {
      object_step = t.object_step = link_plane_step(i, t.normal, object_step);
      t.plane_tried = true;
    }
  }
  if (table_step < cap) {
    if (std::isnan(t.table_step))
      t.table_step =
          directional_step(i, world_.table()->normal, -world_.table()->offset, table_step);
    table_step = t.table_step;
  }
  // The observed points: the lever bound alone (voxels have no support plane worth the work).
  const double points_step = (t.points - half_band_) / t.rate;
  const double surroundings_step = std::min(table_step, points_step);
  by_surroundings = surroundings_step < object_step;
  return std::min(object_step, surroundings_step);
}
}  // namespace

ClosingChains::ClosingChains(const HandCollisionModel& collision) {
  const HandModel& hand = collision.hand();
  const std::vector<HandLink>& links = hand.links();
  const std::vector<HandJoint>& joints = hand.joints();
  per_dof_.resize(hand.dofs().size());
  for (int dof = 0; dof < static_cast<int>(hand.dofs().size()); ++dof) {
    // Config-independent bound: the distance of a link's point from an upstream joint axis is
    // at most the sum of the joint-to-joint distances down the chain plus the link's own reach.
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (!collision.has_geometry(l)) continue;
      MovedLink m;
      m.link = l;
      double below = collision.reach(l);  // lever from the current joint's origin to the link
      for (int j = links[l].parent_joint; j >= 0; j = links[joints[j].parent_link].parent_joint) {
        const HandJoint& joint = joints[j];
        if (joint.dof == dof && joint.type != JointType::Fixed)
          m.chain.push_back({j, joint.type == JointType::Prismatic ? 1.0 : below});
        below += joint.origin.translation().norm();
        if (joint.parent_link < 0) break;
      }
      if (m.chain.empty()) continue;
      for (const LinkShape& shape : links[l].shapes) add_support_points(shape, m.support);
      if (links[l].shapes.empty())
        for (const Eigen::Vector3d& v : links[l].mesh.vertices) m.support.push_back({v, 0.0});
      per_dof_[static_cast<size_t>(dof)].push_back(std::move(m));
    }
  }
}

void collect_contacts(const ContactWorld& world, const CloseRequest& request,
                      std::vector<Contact>& contacts, std::vector<int>& contact_links) {
  int queries = 0;
  collect_contacts_known(world, request, nullptr, contacts, contact_links, queries);
}

CloseResult close_fingers(ContactWorld& world, const HandState& start,
                          const CloseRequest& request) {
  return close_fingers(world, start, request, ClosingChains(world.hand()));
}

CloseResult close_fingers(ContactWorld& world, const HandState& start, const CloseRequest& request,
                          const ClosingChains& chains) {
  if (!(request.distance_tolerance >= 0.0 && request.distance_tolerance < 1.0))
    throw InputError("CloseRequest.distance_tolerance: must be in [0, 1), got " +
                     std::to_string(request.distance_tolerance));
  return FingerClosing(world, start, request, chains).run();
}

}  // namespace primgrasp
