#pragma once
// A URDF's joints must form a tree of links. urdfdom does not check for a loop: its links hold
// their children by shared_ptr, so a loop leaks the whole model, and a loop under a chosen root
// would make the loader walk forever. The check runs on the XML before urdfdom sees it.
#include <tinyxml.h>

#include <optional>
#include <string>

namespace primgrasp {

/// The first joint found whose child link is already an ancestor of its parent link (itself
/// included), described as "joint 'j': link 'a' is its own ancestor (a -> b -> a)"; nullopt
/// when the joints' parent -> child links form no loop. Elements without both names are left
/// for urdfdom to report.
std::optional<std::string> joint_loop(const TiXmlElement& robot);

}  // namespace primgrasp
