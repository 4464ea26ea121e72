#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/close_fingers.hpp>
#include <string>
#include <vector>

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
  /// Unit, from the object's nearest point to the link's, when `exact` is exact and > 0.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  bool has_normal = false;
  /// The exact distance measured before `exact` and the closing progress (sign * DOF) of both (for
  /// the rate at which the distance actually falls).
  double previous_exact = kInf, previous_exact_dof = 0.0, exact_dof = 0.0;
  /// At a leap's far end (see close_fingers): the lower bound of the obstacle distance there,
  /// whether it is an exact object distance, and the table distance.
  double leap_obstacle = kInf, leap_exact = kInf, leap_table = kInf;
  bool leap_measured = false;
  LinkObjectDistance nearest, leap_nearest;               ///< of `exact`, of `leap_exact`
  Eigen::Vector3d leap_normal = Eigen::Vector3d::Zero();  ///< as `normal`, at the far end
  /// The directional steps worked out for this step's configuration (NaN: not yet): the
  /// object's (with `plane_tried`: the link-plane bound too) and the table's. They change
  /// only when the link's distance does, so the re-sizing of a step after an exact query of
  /// another link reuses them.
  double object_step = std::numeric_limits<double>::quiet_NaN();
  double table_step = std::numeric_limits<double>::quiet_NaN();
  bool plane_tried = false;
};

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
    Contact c = world.contact(l, d, request.mu);
    bool merged = false;
    for (size_t i = 0; i < contacts.size(); ++i)
      if (contact_links[i] == l &&
          (contacts[i].position - c.position).norm() < request.merge_radius)
        merged = true;
    if (!merged) {
      contacts.push_back(std::move(c));
      contact_links.push_back(l);
    }
  }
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
  CloseResult result;
  result.state = start;
  const HandModel& hand = world.hand().hand();
  const std::vector<HandJoint>& joints = hand.joints();
  const std::vector<HandDof>& dofs = hand.dofs();
  const Eigen::Isometry3d T_object_palm = world.palm_pose();
  world.set_configuration(T_object_palm, result.state);
  const double band = request.contact_band;
  const double half_band = 0.5 * band;
  // The queries sizing steps: lower bounds, exact below the band (so blocking is decided
  // exactly, and an answer within the band is the exact distance and nearest points).
  const DistanceTolerance tolerance{request.distance_tolerance, band};
  const bool has_table = world.table().has_value();
  // The directional bound needs the object convex: one exact convex primitive.
  const Object& body = world.object().object();
  const bool convex_object = world.object().exact_primitives() && body.primitives.size() == 1 &&
                             !body.mesh &&
                             object_support(body.primitives[0], Eigen::Vector3d::UnitZ());

  // Scratch for every DOF, sized once: no allocation per step.
  size_t most_links = 0;
  for (size_t f = 0; f < dofs.size(); ++f)
    most_links = std::max(most_links, chains.moved_links(static_cast<int>(f)).size());
  std::vector<LinkTrack> track(most_links);
  std::vector<double> joints_before(joints.size(), 0.0);
  std::vector<char> joints_latched_before(joints.size(), 0);
  std::vector<KnownDistance> known(hand.links().size());

  // The object's support points, for the bound of a plane carried by the link.
  std::vector<ClosingChains::SupportPoint> object_points;
  if (convex_object) add_object_support_points(body.primitives[0], object_points);

  for (int f = 0; f < static_cast<int>(dofs.size()); ++f) {
    if (!dofs[f].closes()) continue;
    // Closing drives the DOF towards its closed end: up for closing_sign +1 (the Barrett's
    // fingers), down for -1 (a gripper's opening). Steps and leaps are lengths of that
    // progress, sign * DOF, and a joint turns the way of sign * multiplier.
    const double sign = dofs[f].closing_sign < 0 ? -1.0 : 1.0;
    const double closed_end = sign > 0.0 ? dofs[f].upper : dofs[f].lower;
    const std::vector<ClosingChains::MovedLink>& moved = chains.moved_links(f);
    const size_t n = moved.size();
    // Per moved link: the last exact object distance and how far the link may have moved
    // since (sum of the motion bounds of the steps taken): exact - moved is a lower bound that
    // saves FCL queries for links that do not limit the step.
    std::fill(track.begin(), track.begin() + static_cast<std::ptrdiff_t>(n), LinkTrack{});
    auto make_exact = [&](size_t i) {
      LinkTrack& t = track[i];
      t.previous_exact = t.exact;
      t.previous_exact_dof = t.exact_dof;
      t.exact_dof = sign * result.state.dofs()[f];
      const LinkObjectDistance d = world.distance_to_object(moved[i].link, tolerance);
      ++result.distance_queries;
      t.nearest = d;
      t.exact = d.lower;
      t.has_normal = convex_object && d.distance > 0.0;
      if (t.has_normal) t.normal = (d.p_link - d.p_object).normalized();
      t.has_normal = t.has_normal && t.normal.allFinite() && t.normal.squaredNorm() > 0.5;
      t.moved_since = 0.0;
      t.is_exact = true;
      t.object_step = std::numeric_limits<double>::quiet_NaN();
      t.object_lower = t.exact;
      t.table = has_table ? world.distance_to_table(moved[i].link) : kInf;
      t.obstacle = std::min(t.exact, t.table);
      t.on_table = t.table <= t.exact;
    };
    // Directional bound of a step: the largest DOF step over which no point of link i crosses
    // the plane n . x = h + half_band, for an obstacle held in n . x <= h (the object, convex,
    // through its support function; the table). Each chain joint k turns its points by
    // alpha_k <= |m_k| step; composed distal first, a point's motion along -n is at most
    // alpha_k (its approach rate about axis k, + its rounding, + the shift of the distal
    // joints) + alpha_k^2 lever_k / 2, so a point with gap g is safe while
    // g - A step - B step^2 >= 0, for every step up to that one (the motion is monotone):
    // tunnelling is impossible. Far tighter than the lever bound when the link sweeps past
    // the obstacle or meets it at an angle.
    // `floor`: the lever bound it would replace, returned when the directional one is no larger.
    auto directional_step = [&](size_t i, const Eigen::Vector3d& n, double h, double floor) {
      const ClosingChains::MovedLink& m = moved[i];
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
      const Eigen::Isometry3d& T = world.link_pose(m.link);
      const Eigen::Matrix3d Rt = T.linear().transpose();
      for (const ClosingChains::ChainJoint& c : m.chain) {  // distal first
        if (result.state.latched(c.joint)) continue;
        const HandJoint& J = joints[c.joint];
        const double mk = std::abs(J.multiplier);
        B += mk * (0.5 * mk * c.lever + distal);
        distal += mk * c.lever;
        fastest = std::max(fastest, mk);
        const Eigen::Isometry3d& Tj = world.link_pose(J.child_link);
        // The axis direction, signed by the closing.
        const Eigen::Vector3d d = (J.multiplier * sign < 0 ? -1.0 : 1.0) * (Tj.linear() * J.axis);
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
      const double n_offset = n.dot(T.translation()) - h - half_band;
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
    };
    // The support of moved link m's points (with their rounding) along `toward`, object frame.
    auto link_support = [&](const ClosingChains::MovedLink& m, const Eigen::Vector3d& toward) {
      const Eigen::Isometry3d& T = world.link_pose(m.link);
      const Eigen::Vector3d toward_link = T.linear().transpose() * toward;
      double h = -kInf;
      for (const ClosingChains::SupportPoint& p : m.support)
        h = std::max(h, toward_link.dot(p.point) + p.round);
      return h + toward.dot(T.translation());
    };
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
    auto chain_plane_step = [&](size_t i, const Eigen::Vector3d& n, double floor) {
      const ClosingChains::MovedLink& m = moved[i];
      struct Axis {
        Eigen::Vector3d origin, direction, turn;  // turn: toward x direction
        double multiplier;
      };
      constexpr size_t kMaxChain = 8;
      if (m.chain.size() > kMaxChain || object_points.empty()) return floor;
      const Eigen::Vector3d toward = -n;  // from the link to the object
      Axis axes[kMaxChain];
      size_t count = 0;
      double fastest = 0.0;
      for (auto c = m.chain.rbegin(); c != m.chain.rend(); ++c) {  // proximal first
        if (result.state.latched(c->joint) || joints[c->joint].multiplier == 0.0) continue;
        const HandJoint& J = joints[c->joint];
        if (J.type == JointType::Prismatic) return floor;
        const Eigen::Isometry3d& Tj = world.link_pose(J.child_link);
        // The object turns about -a relative to the link, a signed by the closing.
        const Eigen::Vector3d a =
            (J.multiplier * sign < 0 ? 1.0 : -1.0) * (Tj.linear() * J.axis).normalized();
        axes[count++] = {Tj.translation(), a, toward.cross(a), std::abs(J.multiplier)};
        fastest = std::max(fastest, std::abs(J.multiplier));
      }
      if (count == 0) return floor;
      const double h = link_support(m, toward);
      double best = 1.0 / fastest;  // joints turn at most 1 rad
      for (const ClosingChains::SupportPoint& p : object_points) {
        const double gap = toward.dot(p.point) - p.round - h - half_band;
        if (gap <= 0.0) return floor;
        double A = 0.0, B = 0.0;
        double reach = 0.0;  // sum of the earlier turns' L_j
        double shift = 0.0;  // sum of |m_j| L_j of the earlier turns
        for (size_t k = 0; k < count; ++k) {
          const Axis& ax = axes[k];
          const Eigen::Vector3d r = p.point - ax.origin;
          const double along = r.dot(ax.direction);
          const double L =
              std::sqrt(std::max(0.0, r.squaredNorm() - along * along)) + p.round + reach;
          A += ax.multiplier * std::max(0.0, -r.dot(ax.turn));
          B += ax.multiplier * (0.5 * ax.multiplier * L + shift);
          reach += L;
          shift += ax.multiplier * L;
        }
        best = std::min(best, 2.0 * gap / (A + std::sqrt(A * A + 4.0 * B * gap)));
        if (best <= floor) return floor;
      }
      return best;
    };
    auto link_plane_step = [&](size_t i, const Eigen::Vector3d& n, double floor) {
      const ClosingChains::MovedLink& m = moved[i];
      const ClosingChains::ChainJoint* turning = nullptr;
      for (const ClosingChains::ChainJoint& c : m.chain) {
        if (result.state.latched(c.joint) || joints[c.joint].multiplier == 0.0) continue;
        if (joints[c.joint].type == JointType::Prismatic) return floor;
        if (turning != nullptr) return chain_plane_step(i, n, floor);
        turning = &c;
      }
      if (turning == nullptr || object_points.empty()) return floor;
      const HandJoint& J = joints[turning->joint];
      const double mk = std::abs(J.multiplier);
      const Eigen::Isometry3d& Tj = world.link_pose(J.child_link);
      const Eigen::Vector3d origin = Tj.translation();
      // The object turns about -a relative to the link, a signed by the closing.
      const Eigen::Vector3d a =
          (J.multiplier * sign < 0 ? 1.0 : -1.0) * (Tj.linear() * J.axis).normalized();
      const Eigen::Vector3d toward = -n;  // from the link to the object
      const double h = link_support(m, toward);
      // For r = p - origin: toward . (a x r) = r . (toward x a), and toward . r_perp =
      // toward . r - (r . a)(toward . a).
      const Eigen::Vector3d turn = toward.cross(a);
      const double toward_a = toward.dot(a);
      double best = 1.0 / mk;  // the joint turns at most 1 rad
      for (const ClosingChains::SupportPoint& p : object_points) {
        const double gap = toward.dot(p.point) - p.round - h - half_band;
        if (gap <= 0.0) return floor;
        const Eigen::Vector3d r = p.point - origin;
        const double A = mk * std::max(0.0, -r.dot(turn));
        const double B = 0.5 * mk * mk * std::max(0.0, toward.dot(r) - r.dot(a) * toward_a);
        best = std::min(best, 2.0 * gap / (A + std::sqrt(A * A + 4.0 * B * gap)));
        if (best <= floor) return floor;
      }
      return best;
    };
    // The step link i certifies: for each obstacle the better of the lever bound and the
    // directional one, the smaller over the obstacles; `by_table`: the table limits it. The
    // directional bounds are only worked out when the lever bound is below `cap` (a step
    // already certified by another link).
    auto certified_step = [&](size_t i, double cap, bool& by_table) {
      LinkTrack& t = track[i];
      double object_step = (t.object_lower - half_band) / t.rate;
      double table_step = has_table ? (t.table - half_band) / t.rate : kInf;
      if (object_step < cap && t.is_exact && t.has_normal) {
        if (std::isnan(t.object_step)) {
          const std::optional<double> h = object_support(body.primitives[0], t.normal);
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
              directional_step(i, world.table()->normal, -world.table()->offset, table_step);
        table_step = t.table_step;
      }
      by_table = table_step < object_step;
      return std::min(object_step, table_step);
    };
    for (int step = 0; step < request.max_steps_per_dof; ++step) {
      // Lower bounds of every moving link's obstacle distance.
      for (size_t i = 0; i < n; ++i) {
        LinkTrack& t = track[i];
        t.moving = false;
        t.rate = 0.0;  // m per unit DOF
        t.object_step = t.table_step = std::numeric_limits<double>::quiet_NaN();
        for (const ClosingChains::ChainJoint& c : moved[i].chain)
          if (!result.state.latched(c.joint)) {
            t.moving = true;
            t.rate += std::abs(joints[c.joint].multiplier) * c.lever;
          }
        if (!t.moving) continue;
        if (t.moved_since == 0.0 && t.exact < kInf) continue;  // still exact
        t.is_exact = false;
        double lower = world.object_distance_lower_bound(moved[i].link);
        if (t.exact < kInf) lower = std::max(lower, t.exact - t.moved_since);
        t.object_lower = lower;
        t.table = has_table ? world.distance_to_table(moved[i].link) : kInf;
        t.obstacle = std::min(lower, t.table);
        t.on_table = t.table <= lower;
      }
      // Exact distances where a link may be blocked or limits the step, until the limiting
      // link's value is exact.
      double max_step = kInf;
      for (;;) {
        for (size_t i = 0; i < n; ++i)
          if (track[i].moving && !track[i].is_exact && track[i].obstacle < band) make_exact(i);
        max_step = sign * (closed_end - result.state.dofs()[f]);
        int limiting = -1;
        bool limited_by_table = false;
        for (size_t i = 0; i < n; ++i) {
          const LinkTrack& t = track[i];
          if (!t.moving || t.rate <= 0.0 || t.obstacle < band) continue;
          bool by_table = false;
          const double s = certified_step(i, max_step, by_table);
          if (s < max_step)
            max_step = s, limiting = static_cast<int>(i), limited_by_table = by_table;
        }
        if (limiting < 0 || track[limiting].is_exact || limited_by_table) break;
        make_exact(static_cast<size_t>(limiting));
      }
      // Blocked links: breakaway joints latch (the link stays, the rest of the finger closes
      // on); any other joint moving the link stops the finger.
      bool stopped = false, latched_now = false;
      for (size_t i = 0; i < n && !stopped; ++i) {
        if (!track[i].moving || track[i].obstacle >= band) continue;
        result.touched_table |= track[i].on_table;
        bool all_breakaway = true;
        for (const ClosingChains::ChainJoint& c : moved[i].chain)
          if (!result.state.latched(c.joint) && !joints[c.joint].breakaway) all_breakaway = false;
        if (!all_breakaway) {
          stopped = true;
          break;
        }
        for (const ClosingChains::ChainJoint& c : moved[i].chain)
          if (!result.state.latched(c.joint)) result.state.latch(hand, c.joint);
        latched_now = true;
      }
      if (stopped) break;
      if (latched_now) continue;  // the rates changed: size the step again (nothing moved)
      bool any_moving = false;
      for (size_t i = 0; i < n; ++i) any_moving |= track[i].moving && track[i].rate > 0.0;
      if (!any_moving || max_step <= 0.0) break;

      const double dof_before = result.state.dofs()[f];
      for (int j : dofs[f].joints) {
        joints_before[j] = result.state.joints()[j];
        joints_latched_before[j] = result.state.latched(j);
      }
      auto motion_of = [&](size_t i) {
        double motion = 0.0;
        for (const ClosingChains::ChainJoint& c : moved[i].chain)
          motion += std::abs(result.state.joints()[c.joint] - joints_before[c.joint]) * c.lever;
        return motion;
      };

      // A leap: a step longer than every link's conservative one, accepted only when the
      // distances at its far end certify the whole interval. A distance is Lipschitz in the
      // DOF with the link's rate, so from each end it stays above half the band for
      // (obstacle - half_band) / rate; when the two reaches together cover the step (in the
      // actual motion of the joints), no point of the interval comes closer than half the
      // band, exactly as for conservative steps: nothing thin can be tunnelled through. Tried
      // where the last step showed a link's distance falling slower than its rate allows
      // (fingers sweeping past the object); else, or when the far end does not certify it,
      // the conservative step.
      double leap = sign * (closed_end - dof_before);
      for (size_t i = 0; i < n; ++i) {
        const LinkTrack& t = track[i];
        if (!t.moving || t.rate <= 0.0) continue;
        double fall = t.rate;  // distance lost per unit DOF the leap assumes
        if (t.is_exact && t.previous_exact < kInf && t.exact_dof > t.previous_exact_dof)
          fall = std::min(
              t.rate, kLeapFallMargin * std::max(0.0, (t.previous_exact - t.exact) /
                                                          (t.exact_dof - t.previous_exact_dof)));
        leap = std::min(leap, 2.0 * (t.obstacle - half_band) / (t.rate + fall));
      }
      bool leapt = false, leap_tried = false;
      if (leap > kLeapGain * max_step) {
        leap_tried = true;
        result.state.set_dof(hand, f, dof_before + sign * leap);
        world.set_configuration(T_object_palm, result.state);
        leapt = true;
        for (size_t i = 0; i < n && leapt; ++i) {
          LinkTrack& t = track[i];
          t.leap_measured = false;
          if (!t.moving) continue;
          const double motion = motion_of(i);
          t.leap_table = has_table ? world.distance_to_table(moved[i].link) : kInf;
          double lower = world.object_distance_lower_bound(moved[i].link);
          if (t.exact < kInf) lower = std::max(lower, t.exact - t.moved_since - motion);
          t.leap_obstacle = std::min(lower, t.leap_table);
          const double reach_before = t.obstacle - half_band;
          if (reach_before + t.leap_obstacle - half_band >= motion) continue;
          if (t.leap_table <= lower) {
            leapt = false;  // the table limits: an exact object distance cannot help
            break;
          }
          const LinkObjectDistance d = world.distance_to_object(moved[i].link, tolerance);
          ++result.distance_queries;
          t.leap_nearest = d;
          t.leap_exact = d.lower;
          t.leap_normal = d.distance > 0.0 ? Eigen::Vector3d((d.p_link - d.p_object).normalized())
                                           : Eigen::Vector3d::Zero();
          t.leap_measured = true;
          t.leap_obstacle = std::min(t.leap_exact, t.leap_table);
          leapt = reach_before + t.leap_obstacle - half_band >= motion;
        }
        if (!leapt) result.state.set_dof(hand, f, dof_before);  // the world is posed there
      }
      if (leapt) {
        const double progress_after = sign * result.state.dofs()[f];
        for (size_t i = 0; i < n; ++i) {
          LinkTrack& t = track[i];
          if (t.moving && t.leap_measured) {
            t.previous_exact = t.exact;
            t.previous_exact_dof = t.exact_dof;
            t.exact = t.leap_exact;
            t.nearest = t.leap_nearest;
            t.exact_dof = progress_after;
            t.moved_since = 0.0;
            t.is_exact = true;
            t.obstacle = t.leap_obstacle;
            t.object_lower = t.leap_exact;
            t.table = t.leap_table;
            t.on_table = t.leap_table <= t.leap_exact;
            t.normal = t.leap_normal;
            t.has_normal = convex_object && t.leap_exact > 0.0 && t.normal.allFinite() &&
                           t.normal.squaredNorm() > 0.5;
          } else {
            t.moved_since += motion_of(i);
          }
        }
        ++result.steps;
        bool joints_moved = false;
        for (int j : dofs[f].joints) joints_moved |= result.state.joints()[j] != joints_before[j];
        if (!joints_moved) break;
        continue;
      }

      // The certified step, in place. Both bounds assume every unlatched joint turns at most
      // |multiplier| per unit DOF and latched ones not at all (limits only make it less); the
      // hand's own coupling has the last word: on a violation go back to the DOF value before
      // the step, which restores its joints, and halve.
      double delta = max_step;
      for (int tries = 0; tries < 30; ++tries) {
        result.state.set_dof(hand, f, dof_before + sign * delta);
        bool ok = true;
        for (int j : dofs[f].joints) {
          const double turned = std::abs(result.state.joints()[j] - joints_before[j]);
          const double allowed =
              joints_latched_before[j] ? 0.0 : std::abs(joints[j].multiplier) * delta;
          ok = ok && turned <= allowed * (1 + 1e-9) + 1e-12;
        }
        if (ok) break;
        result.state.set_dof(hand, f, dof_before);
        delta *= 0.5;
      }
      bool joints_moved = false;
      for (int j : dofs[f].joints) joints_moved |= result.state.joints()[j] != joints_before[j];
      ++result.steps;
      for (size_t i = 0; i < n; ++i) track[i].moved_since += motion_of(i);
      if (joints_moved || leap_tried) world.set_configuration(T_object_palm, result.state);
      if (!joints_moved) break;  // every joint of the finger at a limit
    }
    // What this DOF's closing knows of its links at its end (later DOFs do not move them,
    // or overwrite this).
    for (size_t i = 0; i < n; ++i) {
      const LinkTrack& t = track[i];
      KnownDistance& k = known[static_cast<size_t>(moved[i].link)];
      k.valid = t.exact < kInf;
      k.lower = t.exact - t.moved_since;
      k.exact = k.valid && t.moved_since == 0.0;
      if (k.exact) k.nearest = t.nearest;
    }
  }
  collect_contacts_known(world, request, &known, result.contacts, result.contact_links,
                         result.distance_queries);
  return result;
}

}  // namespace primgrasp
