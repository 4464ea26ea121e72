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

/// The link nearest the observed points at `travel` and its distance, into `nearest` and
/// `link` (which hold the best so far). A link's last answer `known[l]` less the travel since
/// `at[l]` bounds its distance (a translation by s moves every point by s); it is asked again,
/// up to `limit`, only when that bound falls below `limit`.
void nearest_observed_points(const ContactWorld& world, double limit, double travel,
                             std::vector<double>& known, std::vector<double>& at, double& nearest,
                             int& link) {
  const HandCollisionModel& hand = world.hand();
  for (int l = 0; l < static_cast<int>(known.size()); ++l) {
    if (!hand.has_geometry(l)) continue;
    double p = known[l] - (travel - at[l]);
    if (p < limit) {
      p = known[l] = world.distance_to_obstacles(l, limit);
      at[l] = travel;
    }
    if (p < nearest) nearest = p, link = l;
  }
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
  const HandCollisionModel& hand = world.hand();
  const std::vector<HandLink>& links = hand.hand().links();
  const int n = static_cast<int>(links.size());

  result.rejected = start_pose_rejection(world, request.contact_band);
  if (!result.rejected.empty()) return result;

  const Eigen::Vector3d z = T_object_palm_start.linear().col(2);  // the approach, object frame
  // How fast the table distance shrinks per metre of travel (0 when moving away or no table).
  const double table_rate = world.table() ? std::max(0.0, -world.table()->normal.dot(z)) : 0.0;
  const double half_band = 0.5 * request.contact_band;
  const bool has_obstacles = world.has_obstacles();
  // Lower bounds size the steps; below the band they are exact, and so is the contact.
  const DistanceTolerance tolerance{request.distance_tolerance, request.contact_band};

  // Lower bounds on each link's object distance: the last exact value minus the travel since
  // (a translation by s moves every point by s), refreshed with the bounding-sphere bound.
  std::vector<double> exact(n, kInf);
  std::vector<double> exact_at(n, 0.0);
  std::vector<int> order(n);
  std::vector<double> bound(n, kInf);  // this step's lower bounds, reused: no allocation per step
  // The same for the observed points: the last answer (a lower bound) and the travel then.
  std::vector<double> points_known(n, 0.0);
  std::vector<double> points_at(n, 0.0);

  for (result.steps = 0; result.steps < request.max_steps; ++result.steps) {
    double d_object = kInf;
    int nearest = -1;
    double d_table = kInf;
    int table_link = -1;
    double d_points = kInf;  // the observed points: a translation by s moves every point by s
    int points_link = -1;
    for (int l = 0; l < n; ++l) {
      bound[l] = kInf;
      if (!hand.has_geometry(l)) continue;
      bound[l] = world.object_distance_lower_bound(l);
      if (exact[l] < kInf) bound[l] = std::max(bound[l], exact[l] - (result.travel - exact_at[l]));
      if (table_rate > 0.0) {
        const double t = world.distance_to_table(l);
        if (t < d_table) d_table = t, table_link = l;
      }
    }
    // Exact distances, nearest bound first, only while a link could beat the best so far.
    for (int l = 0; l < n; ++l) order[l] = l;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return bound[a] < bound[b] || (bound[a] == bound[b] && a < b); });
    for (int l : order) {
      if (bound[l] >= d_object || bound[l] == kInf) break;
      // Only a link nearer than the best so far matters: its query may stop at that.
      DistanceTolerance query = tolerance;
      query.cutoff = d_object;
      const double d = world.distance_to_object(l, query).lower;
      ++result.distance_queries;
      exact[l] = d;
      exact_at[l] = result.travel;
      if (d < d_object) d_object = d, nearest = l;
    }
    result.distance = d_object;
    result.touching_link = nearest;
    // The observed points matter only as near as the step the object and the table allow
    // (and the band): a query may stop there, and a link's last answer less the travel since
    // bounds its distance without one.
    if (has_obstacles) {
      double limit = d_object;
      if (table_rate > 0.0) limit = std::min(limit, (d_table - half_band) / table_rate + half_band);
      limit = std::max(limit, request.contact_band);
      nearest_observed_points(world, limit, result.travel, points_known, points_at, d_points,
                              points_link);
    }

    if (d_table < request.contact_band) {
      result.rejected = "hand touches the table: link '" + links[table_link].name +
                        "' reaches the table after " + std::to_string(result.travel) +
                        " m of approach";
      return result;
    }
    // Like the table, observed points refuse the candidate wherever the hand meets them on
    // the way: the fingers are open, so any link there would push into what the camera saw.
    if (d_points < request.contact_band) {
      result.rejected = "hand meets the observed points: link '" + links[points_link].name +
                        "' reaches them after " + std::to_string(result.travel) + " m of approach";
      return result;
    }
    if (d_object < request.contact_band) {
      result.made_contact = true;
      return result;
    }
    double step = d_object - half_band;
    if (table_rate > 0.0) step = std::min(step, (d_table - half_band) / table_rate);
    step = std::min(step, d_points - half_band);
    if (result.travel >= request.max_travel) return result;
    step = std::min(step, request.max_travel - result.travel);
    result.travel += step;
    result.palm_pose.translation() = T_object_palm_start.translation() + result.travel * z;
    world.set_palm_pose(result.palm_pose);
  }
  return result;
}

}  // namespace primgrasp
