#pragma once
// --hand NAME|PATH and --package-path, shared by the commands that take a hand.
#include <CLI/CLI.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <string>
#include <vector>

namespace primgrasp::cli {

struct HandArgs {
  std::string hand;                       ///< a shipped hand's name or a path; empty: barrett
  std::vector<std::string> package_path;  ///< folders for package:// URIs (before ROS's)
  std::string root_link;                  ///< the hand's root link in a larger robot's URDF
};

/// Adds --package-path and --root-link; the hand itself is added by the caller (an option
/// for plan, the positional argument for hand).
void add_hand_source_options(CLI::App* command, HandArgs& args);
/// The help text of the hand argument.
std::string hand_argument_help();
/// HandModel::find with the arguments; the Barrett hand when none is named.
HandModel load_hand(const HandArgs& args);

}  // namespace primgrasp::cli
