#pragma once
// Private: the hand description a URDF implies when none is given (hands/README.md).
#include <urdf_model/model.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "hand_model_impl.hpp"

namespace primgrasp {

/// A description for the tree `hand` holds (built from `urdf`, no DOFs yet): the palm is the
/// root link, or the first link rigid with it that has collision geometry; one DOF per movable
/// joint without a <mimic> (its mimics follow it); each DOF closes towards the end of its
/// range that brings the collision geometry it moves nearer the palm's approach axis (the
/// palm link's z axis through its origin), or not at all when neither end is nearer by
/// 0.1 mm; one open pre-grasp (pinch for a hand with one closing DOF, else cylindrical).
/// Throws InputError naming `urdf_file` when the hand has no movable joint.
nlohmann::json derive_description(const std::filesystem::path& urdf_file,
                                  const urdf::ModelInterface& urdf, const HandModel::Impl& hand);

}  // namespace primgrasp
