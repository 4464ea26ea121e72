#pragma once
/// Contact materials and the friction table (docs/design.md section 5, as GraspIt! has it).
#include <optional>
#include <string>

namespace primgrasp {

enum class Material { Glass, Metal, Plastic, Wood, Rubber, Stone };

/// "glass", "metal", "plastic", "wood", "rubber", "stone".
std::string material_name(Material material);

/// The material of that name, or nullopt.
std::optional<Material> parse_material(const std::string& name);

/// Coulomb friction coefficient between two materials (symmetric). GraspIt!'s values where it
/// has them: wood-glass 0.3, plastic-glass 0.2, wood-plastic 0.4.
double friction_coefficient(Material a, Material b);

}  // namespace primgrasp
