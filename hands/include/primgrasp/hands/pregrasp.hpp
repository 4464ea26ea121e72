#pragma once
/// The four pre-grasps of the Barrett hand (docs/design.md section 4); other hands name the ones
/// they have.
#include <optional>
#include <string>

namespace primgrasp {

enum class Pregrasp { Cylindrical, Spherical, Pinch, Hook };

/// "cylindrical", "spherical", "pinch", "hook".
std::string pregrasp_name(Pregrasp pregrasp);
std::optional<Pregrasp> parse_pregrasp(const std::string& name);

}  // namespace primgrasp
