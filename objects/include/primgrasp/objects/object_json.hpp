#pragma once
/// One object of a scene file as JSON (docs/design.md section 2, "The scene file"): for readers
/// of other entries made of the same fields (the plan input's "obstacles").
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <primgrasp/objects/object.hpp>
#include <string>

namespace primgrasp {

/// Reads an object entry (name, mass, material, center_of_mass, primitives and/or mesh with
/// pose and scale), loading its mesh relative to `base_dir`. `where` prefixes messages: throws
/// InputError "<where>.<field>: <problem>", e.g. "scene.json: obstacles[0].mesh: no such file".
Object object_from_json(const nlohmann::json& json, const std::string& where,
                        const std::filesystem::path& base_dir);

}  // namespace primgrasp
