#pragma once
/// What a person looks at: a plan or extract result as a glTF 2.0 binary (GLB), written with
/// assimp's glTF2 exporter (docs/viewer.md). Named nodes, in the input's frame and metres:
///   "table"                          the table patch under the objects
///   "<object>/body"                  the object's body (its mesh, or its primitives' union)
///   "<object>/primitives"            its primitives, translucent
///   "cloud"                          the input cloud's finite points with their colours
///   "<object>/grasp_<rank>"          a returned grasp: the hand's links in its final posture
///     ".../<link>"                   (the hand's own collision geometry), and
///     ".../contacts", ".../cones"    its contact points and friction cones,
///     ".../approach"                 the approach, from 80 mm back to the palm.
/// glTF is +y up; every node above hangs below one root node "input_frame" whose rotation
/// maps the input frame onto glTF's axes (the table's normal up), so a viewer shows the
/// scene upright; the asset's extras say so ("frame", "T_gltf_input").
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/scene.hpp>
#include <string>

namespace primgrasp::cli {

struct ViewContent {
  Scene scene;  ///< the objects, the table, the frame
  /// The cloud the scene came from (its points are drawn), when the input was a cloud.
  std::optional<std::filesystem::path> cloud_file;
  /// The result JSON (`plan --json`, `compare --json` or `extract --json`): its grasps are
  /// drawn with `hand`.
  nlohmann::json result;
};

/// The GLB bytes. Throws InputError when a grasp names a joint the hand does not have.
std::string gltf_binary(const ViewContent& content, const HandModel& hand);

/// Every grasp of a result JSON as {object, rank, method, pregrasp, epsilon, volume,
/// force_closure, node, and lift / robust fields when present}, in the order drawn: the list
/// the HTML viewer shows.
nlohmann::json grasp_list(const nlohmann::json& result);

}  // namespace primgrasp::cli
