// primgrasp hand [HAND] [--json]: what a hand model holds, and where its fingertips are at
// each pre-grasp (a check of a new hand description, and of the palm-frame conventions).
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/material.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hand_option.hpp"
#include "output.hpp"

namespace primgrasp::cli {

namespace {

struct HandOptions {
  HandArgs hand;  ///< the hand, --package-path, --root-link
  bool list = false;
  bool json = false;
  std::string output;
};

const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Fixed:
      return "fixed";
  }
  return "unknown";
}

const char* closing_name(int sign) {
  return sign > 0 ? "positive" : sign < 0 ? "negative" : "none";
}

/// Rounding noise (1e-17 for a zero) printed as 0, not -0.0000.
double clean(double v) { return std::abs(v) < 1e-12 ? 0.0 : v; }
std::vector<double> to_vector(const Eigen::Vector3d& v) {
  return {clean(v.x()), clean(v.y()), clean(v.z())};
}

/// A limit as text; continuous joints have none.
std::string limit_text(double value) { return std::isfinite(value) ? fixed(value) : "-"; }

nlohmann::json limit_json(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

nlohmann::json hand_json(const HandModel& hand) {
  nlohmann::json out;
  out["hand"] = hand.name();
  out["description"] = hand.description_file().string();
  out["urdf"] = hand.urdf_file().string();
  out["units"] = "SI";
  out["palm_link"] = hand.links()[static_cast<std::size_t>(hand.palm_link())].name;
  out["dofs"] = nlohmann::json::array();
  for (const HandDof& dof : hand.dofs()) {
    nlohmann::json joints = nlohmann::json::array();
    for (int j : dof.joints) joints.push_back(hand.joints()[static_cast<std::size_t>(j)].name);
    out["dofs"].push_back({{"name", dof.name},
                           {"lower", dof.lower},
                           {"upper", dof.upper},
                           {"closing", closing_name(dof.closing_sign)},
                           {"joints", joints}});
  }
  out["joints"] = nlohmann::json::array();
  for (const HandJoint& j : hand.joints()) {
    nlohmann::json joint = {{"name", j.name},
                            {"type", joint_type_name(j.type)},
                            {"parent", hand.links()[static_cast<std::size_t>(j.parent_link)].name},
                            {"child", hand.links()[static_cast<std::size_t>(j.child_link)].name}};
    if (j.type != JointType::Fixed) {
      joint["lower"] = limit_json(j.lower);
      joint["upper"] = limit_json(j.upper);
      joint["axis"] = to_vector(j.axis);
    }
    if (j.dof >= 0) {
      joint["dof"] = hand.dofs()[static_cast<std::size_t>(j.dof)].name;
      joint["multiplier"] = j.multiplier;
      joint["offset"] = j.offset;
      joint["breakaway"] = j.breakaway;
    }
    out["joints"].push_back(joint);
  }
  out["links"] = nlohmann::json::array();
  for (const HandLink& link : hand.links())
    out["links"].push_back({{"name", link.name},
                            {"material", material_name(link.material)},
                            {"mass", link.mass},
                            {"shapes", link.shapes.size()}});
  out["pregrasps"] = nlohmann::json::array();
  for (const PregraspPosture& p : hand.pregrasps()) {
    nlohmann::json dofs = nlohmann::json::object();
    for (std::size_t d = 0; d < hand.dofs().size(); ++d)
      dofs[hand.dofs()[d].name] = p.dofs[static_cast<Eigen::Index>(d)];
    const auto poses = hand.link_poses(hand.joint_values(p.dofs));
    nlohmann::json tips = nlohmann::json::array();
    for (std::size_t t = 0; t < hand.fingertips().size(); ++t) {
      const Fingertip& tip = hand.fingertips()[t];
      tips.push_back(
          {{"link", hand.links()[static_cast<std::size_t>(tip.link)].name},
           {"position", to_vector(hand.fingertip_position(poses, static_cast<int>(t)))}});
    }
    out["pregrasps"].push_back(
        {{"name", pregrasp_name(p.kind)}, {"dofs", dofs}, {"fingertips", tips}});
  }
  return out;
}

std::string hand_text(const HandModel& hand) {
  std::ostringstream out;
  out << "hand " << hand.name() << "  (" << hand.description_file().string() << ", URDF "
      << hand.urdf_file().filename().string() << ")\n"
      << "hand frame: origin at the palm surface centre, +z the approach direction; SI units "
         "(m, rad)\n\n";
  Table dofs({"dof", "lower", "upper", "closing", "joints"});
  for (const HandDof& dof : hand.dofs()) {
    std::vector<std::string> joints;
    for (int j : dof.joints) joints.push_back(hand.joints()[static_cast<std::size_t>(j)].name);
    dofs.add_row({dof.name, fixed(dof.lower), fixed(dof.upper), closing_name(dof.closing_sign),
                  join(joints)});
  }
  out << dofs.str() << '\n';
  Table joints(
      {"joint", "type", "parent", "child", "lower", "upper", "dof", "coupling", "breakaway"});
  for (const HandJoint& j : hand.joints()) {
    const bool moving = j.type != JointType::Fixed;
    const bool driven = j.dof >= 0;
    joints.add_row({j.name, joint_type_name(j.type),
                    hand.links()[static_cast<std::size_t>(j.parent_link)].name,
                    hand.links()[static_cast<std::size_t>(j.child_link)].name,
                    moving ? limit_text(j.lower) : "-", moving ? limit_text(j.upper) : "-",
                    driven ? hand.dofs()[static_cast<std::size_t>(j.dof)].name : "-",
                    driven ? fixed(j.multiplier) + " dof + " + fixed(j.offset) : "-",
                    j.breakaway ? "yes" : "-"});
  }
  out << joints.str() << '\n';
  Table links({"link", "material", "mass", "shapes"});
  for (const HandLink& link : hand.links())
    links.add_row({link.name, material_name(link.material), fixed(link.mass, 3),
                   std::to_string(link.shapes.size())});
  out << links.str() << '\n';
  std::vector<std::string> header = {"pregrasp"};
  for (const HandDof& dof : hand.dofs()) header.push_back(dof.name);
  header.push_back("fingertip");
  header.push_back("position (m)");
  Table pregrasps(header);
  for (const PregraspPosture& p : hand.pregrasps()) {
    const auto poses = hand.link_poses(hand.joint_values(p.dofs));
    for (std::size_t t = 0; t < hand.fingertips().size(); ++t) {
      std::vector<std::string> row = {t == 0 ? pregrasp_name(p.kind) : ""};
      for (Eigen::Index d = 0; d < p.dofs.size(); ++d)
        row.push_back(t == 0 ? fixed(p.dofs[d]) : "");
      const Fingertip& tip = hand.fingertips()[t];
      row.push_back(hand.links()[static_cast<std::size_t>(tip.link)].name);
      row.push_back(fixed(to_vector(hand.fingertip_position(poses, static_cast<int>(t)))));
      pregrasps.add_row(row);
    }
  }
  out << pregrasps.str();
  return out.str();
}

/// The shipped hands by name, with the description each stands for.
std::string hand_list(bool as_json) {
  nlohmann::json out = nlohmann::json::array();
  std::string text;
  for (const std::string& name : HandModel::hand_names()) {
    std::string file;
    try {
      file = HandModel::shipped_hand_file(name)->string();
    } catch (const std::exception& e) {
      file = e.what();
    }
    out.push_back({{"name", name}, {"description", file}});
    text += name + "  " + file + "\n";
  }
  return as_json ? out.dump(2) + "\n" : text;
}

void run_hand(const HandOptions& options) {
  if (options.list) {
    write_output(options.output, hand_list(options.json));
    return;
  }
  const HandModel hand = load_hand(options.hand);
  write_output(options.output, options.json ? hand_json(hand).dump(2) + "\n" : hand_text(hand));
}

}  // namespace

void add_hand_command(CLI::App& app) {
  auto options = std::make_shared<HandOptions>();
  CLI::App* command = app.add_subcommand(
      "hand", "Print a hand model: DOFs, joints, limits, pre-grasps and fingertip positions");
  command->add_option("hand", options->hand.hand, hand_argument_help());
  add_hand_source_options(command, options->hand);
  command->add_flag("--list", options->list, "list the shipped hands by name and file");
  command->add_flag("--json", options->json, "JSON on stdout instead of tables");
  command->add_option("-o,--output", options->output, "write to this file instead of stdout");
  command->callback([options] { run_hand(*options); });
}

}  // namespace primgrasp::cli
