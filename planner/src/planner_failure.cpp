#include "planner_failure.hpp"

#include <cstdio>

namespace primgrasp {

namespace {

std::string metres(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f m", value);
  return text;
}

}  // namespace

std::string planner_failure(const CandidateTally& tally) {
  const std::string n = std::to_string(tally.candidates);
  if (tally.candidates == 0)
    return "no candidate fits the hand's span (every primitive is wider than the open hand's " +
           metres(tally.max_span) + ")";
  if (tally.start_in_collision == tally.candidates)
    return "every candidate (" + n + ") collides at its start pose";
  if (tally.executed == 0)
    return "no approach reaches the object (" + n + " candidates, " +
           std::to_string(tally.start_in_collision) +
           " colliding at the start, the others missing the object or stopped by the table)";
  if (tally.force_closure > 0) return "";
  if (tally.table_force_closure > 0)
    return "every force-closure closing (" + std::to_string(tally.table_force_closure) +
           ") touches the table";
  return "no closing reached force closure (" + std::to_string(tally.closings) + " closings of " +
         std::to_string(tally.executed) + " executed candidates; best epsilon 0)";
}

}  // namespace primgrasp
