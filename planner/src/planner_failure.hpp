#pragma once
/// Why the planner kept no grasp of an object, in words (ObjectPlan::planner_failure).
#include <cstddef>
#include <primgrasp/planner/plan.hpp>
#include <string>

namespace primgrasp {

/// What plan() counted while executing an object's candidates.
struct CandidateTally {
  std::size_t candidates = 0;           ///< sampled
  std::size_t start_in_collision = 0;   ///< refused at the start pose
  std::size_t executed = 0;             ///< closed on the object, table or not
  std::size_t closings = 0;             ///< finger closings, back-offs included
  std::size_t force_closure = 0;        ///< in force closure, not touching the table
  std::size_t table_force_closure = 0;  ///< in force closure but touching the table
  double max_span = 0.0;                ///< m, the candidates' size gate
};

/// The first reason that applies: no candidate fits the span; every candidate collides at the
/// start; no approach reaches the object; every force-closure closing touches the table; no
/// closing reaches force closure (whose epsilon is then 0: the best found). Empty when the
/// tally has a force-closure grasp.
std::string planner_failure(const CandidateTally& tally);

}  // namespace primgrasp
