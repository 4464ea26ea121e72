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

/// Nearest obstacle of a link: the object (exact) or the table.
struct Obstacle {
  double distance = kInf;
  bool table = false;
};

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

  auto obstacle = [&](int link) {
    Obstacle o;
    const double t = world.distance_to_table(link);
    if (world.object_distance_lower_bound(link) < t) {
      o.distance = world.distance_to_object(link).distance;
    } else {
      o.distance = world.object_distance_lower_bound(link);
    }
    if (t <= o.distance) o.distance = t, o.table = true;
    return o;
  };

  for (int f = 0; f < static_cast<int>(dofs.size()); ++f) {
    if (!dofs[f].closes) continue;
    const std::vector<MovedLink> moved = moved_links(collision, f);
    std::vector<Obstacle> obstacles(moved.size());
    for (int step = 0; step < request.max_steps_per_dof; ++step) {
      // Distances of the links that still move; block and latch.
      bool stopped = false;
      double max_step = dofs[f].upper - result.state.dofs()[f];
      bool any_moving = false;
      for (size_t i = 0; i < moved.size() && !stopped; ++i) {
        const MovedLink& m = moved[i];
        bool moving = false;
        for (const ChainJoint& c : m.chain) moving |= !result.state.latched(c.joint);
        if (!moving) continue;
        obstacles[i] = obstacle(m.link);
        if (obstacles[i].distance < band) {
          result.touched_table |= obstacles[i].table;
          // Blocked: breakaway joints latch (the link stays, the rest of the finger closes
          // on); any other joint moving the link stops the finger.
          bool all_breakaway = true;
          for (const ChainJoint& c : m.chain)
            if (!result.state.latched(c.joint) && !joints[c.joint].breakaway) all_breakaway = false;
          if (!all_breakaway) {
            stopped = true;
            break;
          }
          for (const ChainJoint& c : m.chain)
            if (!result.state.latched(c.joint)) result.state.latch(hand, c.joint);
          continue;
        }
        double rate = 0.0;  // m per unit DOF
        for (const ChainJoint& c : m.chain)
          if (!result.state.latched(c.joint))
            rate += std::abs(joints[c.joint].multiplier) * c.lever;
        if (rate <= 0.0) continue;
        any_moving = true;
        max_step = std::min(max_step, (obstacles[i].distance - half_band) / rate);
      }
      if (stopped || !any_moving || max_step <= 0.0) break;

      // Take the step; check the joints' actual motion against the bound (limits and latches
      // only make it smaller, but the hand's own coupling has the last word).
      const Eigen::VectorXd before = result.state.joints();
      HandState next = result.state;
      double delta = max_step;
      for (int tries = 0; tries < 30; ++tries) {
        next = result.state;
        next.set_dof(hand, f, result.state.dofs()[f] + delta);
        bool ok = true;
        for (size_t i = 0; i < moved.size() && ok; ++i) {
          double motion = 0.0;
          for (const ChainJoint& c : moved[i].chain)
            motion += std::abs(next.joints()[c.joint] - before[c.joint]) * c.lever;
          bool moving = false;
          for (const ChainJoint& c : moved[i].chain) moving |= !result.state.latched(c.joint);
          if (moving && motion > obstacles[i].distance - half_band + 1e-12) ok = false;
        }
        if (ok) break;
        delta *= 0.5;
      }
      const bool joints_moved = (next.joints() - before).cwiseAbs().maxCoeff() > 0.0;
      result.state = next;
      ++result.steps;
      world.set_configuration(T_object_palm, result.state);
      if (!joints_moved) break;  // every joint of the finger at a limit
    }
  }
  world.set_configuration(T_object_palm, result.state);
  collect_contacts(world, request, result.contacts, result.contact_links);
  return result;
}

}  // namespace primgrasp
