#include <array>
#include <primgrasp/physics/check_grasp.hpp>
#include <utility>

namespace primgrasp {

namespace {
constexpr std::array<std::pair<LiftStage, const char*>, 7> kStageNames = {{
    {LiftStage::Held, "held"},
    {LiftStage::Approach, "approach"},
    {LiftStage::Table, "table"},
    {LiftStage::Closing, "closing"},
    {LiftStage::Lift, "lift"},
    {LiftStage::Hold, "hold"},
    {LiftStage::Shake, "shake"},
}};
}  // namespace

std::string lift_stage_name(LiftStage stage) {
  for (const auto& [s, name] : kStageNames)
    if (s == stage) return name;
  return "unknown";
}

std::optional<LiftStage> parse_lift_stage(const std::string& name) {
  for (const auto& [s, n] : kStageNames)
    if (name == n) return s;
  return std::nullopt;
}

}  // namespace primgrasp
