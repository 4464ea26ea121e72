#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/planner/close_fingers.hpp>
#include <vector>

namespace primgrasp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Per moved link of the DOF being closed: what the step sizing knows of its distances.
struct LinkTrack {
  double exact = kInf;       ///< last exact object distance (m)
  double moved_since = 0.0;  ///< bound of how far it moved since `exact` was measured (m)
  double obstacle = kInf;    ///< lower bound of its distance to the object or the table (m)
  double rate = 0.0;         ///< bound of its points' motion per unit DOF (m)
  bool is_exact = false;     ///< `obstacle` is exact (no motion since the FCL query)
  bool moving = false;       ///< some joint of its chain is not latched
  bool on_table = false;     ///< `obstacle` is the table's distance
  /// The exact distance measured before `exact` and the DOF values of both (for the rate at
  /// which the distance actually falls).
  double previous_exact = kInf, previous_exact_dof = 0.0, exact_dof = 0.0;
  /// At a leap's far end (see close_fingers): the lower bound of the obstacle distance there,
  /// whether it is an exact object distance, and the table distance.
  double leap_obstacle = kInf, leap_exact = kInf, leap_table = kInf;
  bool leap_measured = false;
};

/// A leap is tried only when it is at least this much longer than the conservative step.
constexpr double kLeapGain = 1.25;
/// The rate at which a distance fell over the last step, times this, is what a leap assumes.
constexpr double kLeapFallMargin = 1.5;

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
      if (!m.chain.empty()) per_dof_[static_cast<size_t>(dof)].push_back(std::move(m));
    }
  }
}

void collect_contacts(const ContactWorld& world, const CloseRequest& request,
                      std::vector<Contact>& contacts, std::vector<int>& contact_links) {
  contacts.clear();
  contact_links.clear();
  const HandCollisionModel& hand = world.hand();
  const int n = static_cast<int>(hand.hand().links().size());
  for (int l = 0; l < n; ++l) {
    if (!hand.has_geometry(l) || world.object_distance_lower_bound(l) >= request.contact_band)
      continue;
    const LinkObjectDistance d = world.distance_to_object(l);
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

CloseResult close_fingers(ContactWorld& world, const HandState& start,
                          const CloseRequest& request) {
  return close_fingers(world, start, request, ClosingChains(world.hand()));
}

CloseResult close_fingers(ContactWorld& world, const HandState& start, const CloseRequest& request,
                          const ClosingChains& chains) {
  CloseResult result;
  result.state = start;
  const HandModel& hand = world.hand().hand();
  const std::vector<HandJoint>& joints = hand.joints();
  const std::vector<HandDof>& dofs = hand.dofs();
  const Eigen::Isometry3d T_object_palm = world.palm_pose();
  world.set_configuration(T_object_palm, result.state);
  const double band = request.contact_band;
  const double half_band = 0.5 * band;
  const bool has_table = world.table().has_value();

  // Scratch for every DOF, sized once: no allocation per step.
  size_t most_links = 0;
  for (size_t f = 0; f < dofs.size(); ++f)
    most_links = std::max(most_links, chains.moved_links(static_cast<int>(f)).size());
  std::vector<LinkTrack> track(most_links);
  std::vector<double> joints_before(joints.size(), 0.0);

  for (int f = 0; f < static_cast<int>(dofs.size()); ++f) {
    if (!dofs[f].closes) continue;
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
      t.exact_dof = result.state.dofs()[f];
      t.exact = world.distance_to_object(moved[i].link).distance;
      t.moved_since = 0.0;
      t.is_exact = true;
      const double table = has_table ? world.distance_to_table(moved[i].link) : kInf;
      t.obstacle = std::min(t.exact, table);
      t.on_table = table <= t.exact;
    };
    for (int step = 0; step < request.max_steps_per_dof; ++step) {
      // Lower bounds of every moving link's obstacle distance.
      for (size_t i = 0; i < n; ++i) {
        LinkTrack& t = track[i];
        t.moving = false;
        t.rate = 0.0;  // m per unit DOF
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
        const double table = has_table ? world.distance_to_table(moved[i].link) : kInf;
        t.obstacle = std::min(lower, table);
        t.on_table = table <= lower;
      }
      // Exact distances where a link may be blocked or limits the step, until the limiting
      // link's value is exact.
      double max_step = kInf;
      for (;;) {
        for (size_t i = 0; i < n; ++i)
          if (track[i].moving && !track[i].is_exact && track[i].obstacle < band) make_exact(i);
        max_step = dofs[f].upper - result.state.dofs()[f];
        int limiting = -1;
        for (size_t i = 0; i < n; ++i) {
          const LinkTrack& t = track[i];
          if (!t.moving || t.rate <= 0.0 || t.obstacle < band) continue;
          const double s = (t.obstacle - half_band) / t.rate;
          if (s < max_step) max_step = s, limiting = static_cast<int>(i);
        }
        if (limiting < 0 || track[limiting].is_exact || track[limiting].on_table) break;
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
      for (int j : dofs[f].joints) joints_before[j] = result.state.joints()[j];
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
      double leap = dofs[f].upper - dof_before;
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
        result.state.set_dof(hand, f, dof_before + leap);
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
          t.leap_exact = world.distance_to_object(moved[i].link).distance;
          t.leap_measured = true;
          t.leap_obstacle = std::min(t.leap_exact, t.leap_table);
          leapt = reach_before + t.leap_obstacle - half_band >= motion;
        }
        if (!leapt) result.state.set_dof(hand, f, dof_before);  // the world is posed there
      }
      if (leapt) {
        const double dof_after = result.state.dofs()[f];
        for (size_t i = 0; i < n; ++i) {
          LinkTrack& t = track[i];
          if (t.moving && t.leap_measured) {
            t.previous_exact = t.exact;
            t.previous_exact_dof = t.exact_dof;
            t.exact = t.leap_exact;
            t.exact_dof = dof_after;
            t.moved_since = 0.0;
            t.is_exact = true;
            t.obstacle = t.leap_obstacle;
            t.on_table = t.leap_table <= t.leap_exact;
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

      // The conservative step, in place; check the joints' actual motion against the bound
      // (limits and latches only make it smaller, but the hand's own coupling has the last
      // word: on a violation go back to the DOF value before the step, which restores its
      // joints, and halve).
      double delta = max_step;
      for (int tries = 0; tries < 30; ++tries) {
        result.state.set_dof(hand, f, dof_before + delta);
        bool ok = true;
        for (size_t i = 0; i < n && ok; ++i)
          ok = !track[i].moving || motion_of(i) <= track[i].obstacle - half_band + 1e-12;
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
  }
  collect_contacts(world, request, result.contacts, result.contact_links);
  return result;
}

}  // namespace primgrasp
