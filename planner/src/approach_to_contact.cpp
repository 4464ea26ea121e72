#include "approach_to_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <primgrasp/objects/error.hpp>
#include <string>
#include <vector>

namespace primgrasp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The nearest of the hand's links to something, and its distance (a lower bound where the
/// query allows one); link -1 and an infinite distance when nothing was offered.
struct NearestLink {
  double distance = kInf;
  int link = -1;
  void offer(double d, int l) {
    if (d < distance) distance = d, link = l;
  }
};

/// Why the hand cannot start where the world is set ("start pose in collision: ..."): a link
/// that intersects the object, is below the table or is within `contact_band` of the observed
/// points; empty when it can.
std::string start_pose_rejection(const ContactWorld& world, double contact_band) {
  const HandCollisionModel& hand = world.hand();
  const std::vector<HandLink>& links = hand.hand().links();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (!hand.has_geometry(l)) continue;
    if (world.collides_with_object(l))
      return "start pose in collision: link '" + links[l].name + "' intersects the object";
    if (world.distance_to_table(l) <= 0.0)
      return "start pose in collision: link '" + links[l].name + "' is below the table";
    if (world.distance_to_obstacles(l, contact_band) < contact_band)
      return "start pose in collision: link '" + links[l].name + "' meets the observed points";
  }
  return {};
}

/// The link nearest the table where the world is posed.
NearestLink nearest_to_table(const ContactWorld& world) {
  const HandCollisionModel& hand = world.hand();
  NearestLink nearest;
  for (int l = 0; l < static_cast<int>(hand.hand().links().size()); ++l)
    if (hand.has_geometry(l)) nearest.offer(world.distance_to_table(l), l);
  return nearest;
}

/// What the approach remembers of each link from step to step, so that most steps need few
/// distance queries: a translation by s moves every point by s, so a link's last answer less
/// the travel since is a lower bound on its distance now.
class LinkDistanceMemory {
 public:
  explicit LinkDistanceMemory(int links)
      : exact_(links, kInf),
        exact_at_(links, 0.0),
        order_(links),
        bound_(links, kInf),
        points_known_(links, 0.0),
        points_at_(links, 0.0) {}

  /// The link nearest the object at `travel`: exact distances (within `tolerance`), asked
  /// nearest bound first and only while a link could beat the best so far. Counts the
  /// queries into `queries`.
  NearestLink nearest_to_object(const ContactWorld& world, const DistanceTolerance& tolerance,
                                double travel, int& queries) {
    refresh_object_bounds(world, travel);
    NearestLink nearest;
    for (int l : order_) {
      if (bound_[l] >= nearest.distance || bound_[l] == kInf) break;
      // Only a link nearer than the best so far matters: its query may stop at that.
      DistanceTolerance query = tolerance;
      query.cutoff = nearest.distance;
      const double d = world.distance_to_object(l, query).lower;
      ++queries;
      exact_[l] = d;
      exact_at_[l] = travel;
      nearest.offer(d, l);
    }
    return nearest;
  }

  /// The link nearest the observed points at `travel`, asked up to `limit`: a link is asked
  /// again only when its remembered bound falls below `limit`.
  NearestLink nearest_to_observed_points(const ContactWorld& world, double limit, double travel) {
    const HandCollisionModel& hand = world.hand();
    NearestLink nearest;
    for (int l = 0; l < static_cast<int>(points_known_.size()); ++l) {
      if (!hand.has_geometry(l)) continue;
      double p = points_known_[l] - (travel - points_at_[l]);
      if (p < limit) {
        p = points_known_[l] = world.distance_to_obstacles(l, limit);
        points_at_[l] = travel;
      }
      nearest.offer(p, l);
    }
    return nearest;
  }

 private:
  /// This step's lower bound on each link's object distance (the bounding-sphere bound or the
  /// remembered exact value less the travel since, whichever is larger), and the links in
  /// increasing order of it.
  void refresh_object_bounds(const ContactWorld& world, double travel) {
    const HandCollisionModel& hand = world.hand();
    const int n = static_cast<int>(bound_.size());
    for (int l = 0; l < n; ++l) {
      bound_[l] = kInf;
      if (!hand.has_geometry(l)) continue;
      bound_[l] = world.object_distance_lower_bound(l);
      if (exact_[l] < kInf) bound_[l] = std::max(bound_[l], exact_[l] - (travel - exact_at_[l]));
    }
    for (int l = 0; l < n; ++l) order_[l] = l;
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
      return bound_[a] < bound_[b] || (bound_[a] == bound_[b] && a < b);
    });
  }

  std::vector<double> exact_;         ///< each link's last exact object distance, m
  std::vector<double> exact_at_;      ///< the travel at which it was asked, m
  std::vector<int> order_;            ///< reused per step: no allocation per step
  std::vector<double> bound_;         ///< reused per step
  std::vector<double> points_known_;  ///< each link's last observed-points answer, m
  std::vector<double> points_at_;     ///< the travel at which it was asked, m
};

/// Why the approach stops short of the object at `travel`, or empty: the hand touches the
/// table, or meets the observed points. Like the table, observed points refuse the candidate
/// wherever the hand meets them on the way: the fingers are open, so any link there would
/// push into what the camera saw.
std::string obstacle_rejection(const std::vector<HandLink>& links, const NearestLink& table,
                               const NearestLink& points, double contact_band, double travel) {
  if (table.distance < contact_band)
    return "hand touches the table: link '" + links[table.link].name +
           "' reaches the table after " + std::to_string(travel) + " m of approach";
  if (points.distance < contact_band)
    return "hand meets the observed points: link '" + links[points.link].name +
           "' reaches them after " + std::to_string(travel) + " m of approach";
  return {};
}

}  // namespace

ApproachResult approach_to_contact(ContactWorld& world, const HandState& state,
                                   const Eigen::Isometry3d& T_object_palm_start,
                                   const ApproachRequest& request) {
  if (!(request.distance_tolerance >= 0.0 && request.distance_tolerance < 1.0))
    throw InputError("ApproachRequest.distance_tolerance: must be in [0, 1), got " +
                     std::to_string(request.distance_tolerance));
  ApproachResult result;
  result.palm_pose = T_object_palm_start;
  world.set_configuration(T_object_palm_start, state);
  const std::vector<HandLink>& links = world.hand().hand().links();

  result.rejected = start_pose_rejection(world, request.contact_band);
  if (!result.rejected.empty()) return result;

  const Eigen::Vector3d z = T_object_palm_start.linear().col(2);  // the approach, object frame
  // How fast the table distance shrinks per metre of travel (0 when moving away or no table).
  const double table_rate = world.table() ? std::max(0.0, -world.table()->normal.dot(z)) : 0.0;
  const double band = request.contact_band;
  const double half_band = 0.5 * band;
  // Lower bounds size the steps; below the band they are exact, and so is the contact.
  const DistanceTolerance tolerance{request.distance_tolerance, band};
  LinkDistanceMemory memory(static_cast<int>(links.size()));

  for (result.steps = 0; result.steps < request.max_steps; ++result.steps) {
    const NearestLink table = table_rate > 0.0 ? nearest_to_table(world) : NearestLink{};
    const NearestLink object =
        memory.nearest_to_object(world, tolerance, result.travel, result.distance_queries);
    result.distance = object.distance;
    result.touching_link = object.link;
    // The observed points matter only as near as the step the object and the table allow
    // (and the band): a query may stop there.
    NearestLink points;
    if (world.has_obstacles()) {
      double limit = object.distance;
      if (table_rate > 0.0)
        limit = std::min(limit, (table.distance - half_band) / table_rate + half_band);
      points = memory.nearest_to_observed_points(world, std::max(limit, band), result.travel);
    }

    result.rejected = obstacle_rejection(links, table, points, band, result.travel);
    if (!result.rejected.empty()) return result;
    if (object.distance < band) {
      result.made_contact = true;
      return result;
    }
    if (result.travel >= request.max_travel) return result;
    // Every step is the nearest obstacle's distance less half the band: nothing is crossed.
    double step = object.distance - half_band;
    if (table_rate > 0.0) step = std::min(step, (table.distance - half_band) / table_rate);
    step = std::min({step, points.distance - half_band, request.max_travel - result.travel});
    result.travel += step;
    result.palm_pose.translation() = T_object_palm_start.translation() + result.travel * z;
    world.set_palm_pose(result.palm_pose);
  }
  return result;
}

}  // namespace primgrasp
