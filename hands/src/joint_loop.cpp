#include "joint_loop.hpp"

#include <algorithm>
#include <map>
#include <vector>

namespace primgrasp {

namespace {

struct Edge {
  std::string joint, child;
};

const char* link_attribute(const TiXmlElement& joint, const char* tag) {
  const TiXmlElement* element = joint.FirstChildElement(tag);
  return element ? element->Attribute("link") : nullptr;
}

/// The loop's links from `from` back to itself along the DFS path.
std::string loop_text(const std::vector<std::string>& path, const std::string& from) {
  std::string text;
  for (auto it = std::find(path.begin(), path.end(), from); it != path.end(); ++it)
    text += *it + " -> ";
  return text + from;
}

}  // namespace

std::optional<std::string> joint_loop(const TiXmlElement& robot) {
  std::map<std::string, std::vector<Edge>> children;
  for (const TiXmlElement* joint = robot.FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    const char* parent = link_attribute(*joint, "parent");
    const char* child = link_attribute(*joint, "child");
    if (name && parent && child) children[parent].push_back({name, child});
  }
  // Iterative depth-first search (a chain of 20,000 links must not recurse): a link is open
  // while it is on the path; an edge to an open link closes a loop.
  enum class Mark { Open, Done };
  std::map<std::string, Mark> marks;
  for (const auto& [start, unused] : children) {
    if (marks.count(start)) continue;
    std::vector<std::string> path{start};
    std::vector<std::size_t> next_edge{0};
    marks[start] = Mark::Open;
    while (!path.empty()) {
      const auto found = children.find(path.back());
      const std::size_t edges = found == children.end() ? 0 : found->second.size();
      if (next_edge.back() == edges) {
        marks[path.back()] = Mark::Done;
        path.pop_back();
        next_edge.pop_back();
        continue;
      }
      const Edge& edge = found->second[next_edge.back()++];
      const auto mark = marks.find(edge.child);
      if (mark == marks.end()) {
        marks[edge.child] = Mark::Open;
        path.push_back(edge.child);
        next_edge.push_back(0);
      } else if (mark->second == Mark::Open) {
        return "joint '" + edge.joint + "': link '" + edge.child + "' is its own ancestor (" +
               loop_text(path, edge.child) + ")";
      }
    }
  }
  return std::nullopt;
}

}  // namespace primgrasp
