#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/planner/close_fingers.hpp>
#include <vector>

namespace primgrasp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One joint of a DOF in the chain of a link it moves, with the lever arm that bounds how far
/// the link's points move per unit of that joint.
struct ChainJoint {
  int joint = -1;
  double lever = 0.0;  ///< m per rad (revolute) or 1 (prismatic)
};

/// A link a DOF moves.
struct MovedLink {
  int link = -1;
  std::vector<ChainJoint> chain;  ///< the DOF's joints between the root and the link
};

/// The links a DOF moves and their lever arms. Config-independent bound: the distance of a
/// link's point from an upstream joint axis is at most the sum of the joint-to-joint
/// distances down the chain plus the link's own reach.
std::vector<MovedLink> moved_links(const HandCollisionModel& collision, int dof) {
  const HandModel& hand = collision.hand();
  const std::vector<HandLink>& links = hand.links();
  const std::vector<HandJoint>& joints = hand.joints();
  std::vector<MovedLink> moved;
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
    if (!m.chain.empty()) moved.push_back(std::move(m));
  }
  return moved;
}

}  // namespace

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
  CloseResult result;
  result.state = start;
  const HandCollisionModel& collision = world.hand();
  const HandModel& hand = collision.hand();
  const std::vector<HandJoint>& joints = hand.joints();
  const std::vector<HandDof>& dofs = hand.dofs();
  const Eigen::Isometry3d T_object_palm = world.palm_pose();
  world.set_configuration(T_object_palm, result.state);
  const double band = request.contact_band;
  const double half_band = 0.5 * band;

  for (int f = 0; f < static_cast<int>(dofs.size()); ++f) {
    if (!dofs[f].closes) continue;
    const std::vector<MovedLink> moved = moved_links(collision, f);
    const size_t n = moved.size();
    // Per moved link: the last exact object distance and how far the link may have moved
    // since (sum of the motion bounds of the steps taken): exact - moved is a lower bound that
    // saves FCL queries for links that do not limit the step.
    std::vector<double> exact(n, kInf), moved_since(n, 0.0), obstacle(n, kInf), rate(n, 0.0);
    std::vector<char> is_exact(n, 0), moving(n, 0), on_table(n, 0);
    auto make_exact = [&](size_t i) {
      exact[i] = world.distance_to_object(moved[i].link).distance;
      moved_since[i] = 0.0;
      is_exact[i] = 1;
      const double t = world.distance_to_table(moved[i].link);
      obstacle[i] = std::min(exact[i], t);
      on_table[i] = t <= exact[i];
    };
    for (int step = 0; step < request.max_steps_per_dof; ++step) {
      // Lower bounds of every moving link's obstacle distance.
      for (size_t i = 0; i < n; ++i) {
        moving[i] = 0;
        for (const ChainJoint& c : moved[i].chain) moving[i] |= !result.state.latched(c.joint);
        if (!moving[i]) continue;
        rate[i] = 0.0;  // m per unit DOF
        for (const ChainJoint& c : moved[i].chain)
          if (!result.state.latched(c.joint))
            rate[i] += std::abs(joints[c.joint].multiplier) * c.lever;
        if (moved_since[i] == 0.0 && exact[i] < kInf) continue;  // still exact
        is_exact[i] = 0;
        double lower = world.object_distance_lower_bound(moved[i].link);
        if (exact[i] < kInf) lower = std::max(lower, exact[i] - moved_since[i]);
        const double t = world.distance_to_table(moved[i].link);
        obstacle[i] = std::min(lower, t);
        on_table[i] = t <= lower;
      }
      // Exact distances where a link may be blocked or limits the step, until the limiting
      // link's value is exact.
      double max_step = kInf;
      for (;;) {
        for (size_t i = 0; i < n; ++i)
          if (moving[i] && !is_exact[i] && obstacle[i] < band) make_exact(i);
        max_step = dofs[f].upper - result.state.dofs()[f];
        int limiting = -1;
        for (size_t i = 0; i < n; ++i) {
          if (!moving[i] || rate[i] <= 0.0 || obstacle[i] < band) continue;
          const double s = (obstacle[i] - half_band) / rate[i];
          if (s < max_step) max_step = s, limiting = static_cast<int>(i);
        }
        if (limiting < 0 || is_exact[limiting] || on_table[limiting]) break;
        make_exact(static_cast<size_t>(limiting));
      }
      // Blocked links: breakaway joints latch (the link stays, the rest of the finger closes
      // on); any other joint moving the link stops the finger.
      bool stopped = false, latched_now = false;
      for (size_t i = 0; i < n && !stopped; ++i) {
        if (!moving[i] || obstacle[i] >= band) continue;
        result.touched_table |= on_table[i] != 0;
        bool all_breakaway = true;
        for (const ChainJoint& c : moved[i].chain)
          if (!result.state.latched(c.joint) && !joints[c.joint].breakaway) all_breakaway = false;
        if (!all_breakaway) {
          stopped = true;
          break;
        }
        for (const ChainJoint& c : moved[i].chain)
          if (!result.state.latched(c.joint)) result.state.latch(hand, c.joint);
        latched_now = true;
      }
      if (stopped) break;
      if (latched_now) continue;  // the rates changed: size the step again (nothing moved)
      bool any_moving = false;
      for (size_t i = 0; i < n; ++i) any_moving |= moving[i] && rate[i] > 0.0;
      if (!any_moving || max_step <= 0.0) break;

      // Take the step; check the joints' actual motion against the bound (limits and latches
      // only make it smaller, but the hand's own coupling has the last word).
      const Eigen::VectorXd before = result.state.joints();
      HandState next = result.state;
      std::vector<double> motion(n, 0.0);
      double delta = max_step;
      for (int tries = 0; tries < 30; ++tries) {
        next = result.state;
        next.set_dof(hand, f, result.state.dofs()[f] + delta);
        bool ok = true;
        for (size_t i = 0; i < n; ++i) {
          motion[i] = 0.0;
          for (const ChainJoint& c : moved[i].chain)
            motion[i] += std::abs(next.joints()[c.joint] - before[c.joint]) * c.lever;
          if (moving[i] && motion[i] > obstacle[i] - half_band + 1e-12) ok = false;
        }
        if (ok) break;
        delta *= 0.5;
      }
      const bool joints_moved = (next.joints() - before).cwiseAbs().maxCoeff() > 0.0;
      result.state = next;
      ++result.steps;
      for (size_t i = 0; i < n; ++i) moved_since[i] += motion[i];
      world.set_configuration(T_object_palm, result.state);
      if (!joints_moved) break;  // every joint of the finger at a limit
    }
  }
  world.set_configuration(T_object_palm, result.state);
  collect_contacts(world, request, result.contacts, result.contact_links);
  return result;
}

}  // namespace primgrasp
