#include "hand_option.hpp"

namespace primgrasp::cli {

void add_hand_source_options(CLI::App* command, HandArgs& args) {
  command->add_option("--package-path", args.package_path,
                      "folder that package:// URIs resolve against (a folder holding the "
                      "package, or the package folder); repeatable, searched before "
                      "ROS_PACKAGE_PATH");
  command->add_option("--root-link", args.root_link,
                      "the hand's root link when the URDF is a whole robot (e.g. panda_link8)");
}

std::string hand_argument_help() {
  std::string names;
  for (const std::string& name : HandModel::hand_names())
    names += (names.empty() ? "" : "|") + name;
  return names +
         ", a hand description (.hand.json) or a URDF (with <stem>.hand.json beside it, or "
         "alone: DOFs derived); default: barrett";
}

HandModel load_hand(const HandArgs& args) {
  HandLoadOptions options;
  options.package_path.assign(args.package_path.begin(), args.package_path.end());
  options.root_link = args.root_link;
  return HandModel::find(args.hand.empty() ? "barrett" : args.hand, options);
}

}  // namespace primgrasp::cli
