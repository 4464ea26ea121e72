#include <algorithm>
#include <array>
#include <primgrasp/objects/material.hpp>
#include <utility>

namespace primgrasp {
namespace {

constexpr std::array<std::pair<Material, const char*>, 6> kNames = {{
    {Material::Glass, "glass"},
    {Material::Metal, "metal"},
    {Material::Plastic, "plastic"},
    {Material::Wood, "wood"},
    {Material::Rubber, "rubber"},
    {Material::Stone, "stone"},
}};

// Symmetric table indexed by the enum order above. GraspIt!'s values where it defines the pair
// (wood-glass 0.3, plastic-glass 0.2, wood-plastic 0.4, rubber high on everything); the rest
// are common handbook figures for dry contact.
constexpr double kMu[6][6] = {
    //        glass metal plastic wood rubber stone
    /*glass*/ {0.9, 0.3, 0.2, 0.3, 1.0, 0.5},
    /*metal*/ {0.3, 0.2, 0.2, 0.4, 1.0, 0.4},
    /*plast*/ {0.2, 0.2, 0.3, 0.4, 1.0, 0.5},
    /*wood */ {0.3, 0.4, 0.4, 0.4, 1.0, 0.5},
    /*rubbr*/ {1.0, 1.0, 1.0, 1.0, 1.5, 1.0},
    /*stone*/ {0.5, 0.4, 0.5, 0.5, 1.0, 0.7},
};

}  // namespace

std::string material_name(Material material) {
  for (const auto& [m, name] : kNames)
    if (m == material) return name;
  return "unknown";
}

std::optional<Material> parse_material(const std::string& name) {
  for (const auto& [m, n] : kNames)
    if (name == n) return m;
  return std::nullopt;
}

double friction_coefficient(Material a, Material b) {
  return kMu[static_cast<int>(a)][static_cast<int>(b)];
}

}  // namespace primgrasp
