#pragma once
/// The four pre-grasps of the Barrett hand (docs/design.md section 4) and the closed posture;
/// other hands name the ones they have.
#include <optional>
#include <string>

namespace primgrasp {

/// Cylindrical, Spherical, Pinch and Hook are open postures the planner closes from; Closed is
/// every finger DOF at its closing limit (HandDof::closed_value()), e.g. for a robot's
/// "fully closed" command or to check the closed hand's reach.
enum class Pregrasp { Cylindrical, Spherical, Pinch, Hook, Closed };

/// "cylindrical", "spherical", "pinch", "hook", "closed".
std::string pregrasp_name(Pregrasp pregrasp);
std::optional<Pregrasp> parse_pregrasp(const std::string& name);

}  // namespace primgrasp
