#include <primgrasp/hands/pregrasp.hpp>

namespace primgrasp {

std::string pregrasp_name(Pregrasp pregrasp) {
  switch (pregrasp) {
    case Pregrasp::Cylindrical:
      return "cylindrical";
    case Pregrasp::Spherical:
      return "spherical";
    case Pregrasp::Pinch:
      return "pinch";
    case Pregrasp::Hook:
      return "hook";
    case Pregrasp::Closed:
      return "closed";
  }
  return "unknown";
}

std::optional<Pregrasp> parse_pregrasp(const std::string& name) {
  for (Pregrasp p : {Pregrasp::Cylindrical, Pregrasp::Spherical, Pregrasp::Pinch, Pregrasp::Hook,
                     Pregrasp::Closed})
    if (pregrasp_name(p) == name) return p;
  return std::nullopt;
}

}  // namespace primgrasp
