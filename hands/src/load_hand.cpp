// HandModel::load: a URDF (urdfdom) plus the hand description (JSON, hands/README.md).
// Every problem ends in one InputError "<file>: <element>: <problem>".
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/json_input.hpp>
#include <sstream>

#include "hand_model_impl.hpp"
#include "link_mesh.hpp"

namespace primgrasp {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string read_text(const fs::path& file, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string() + ": " + what + " not found");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read the " + what);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Collects urdfdom's messages (it reports through console_bridge) so the first error can go
/// into the InputError instead of stderr. console_bridge's handler is global: one parse at a
/// time.
class UrdfMessages : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

/// Deepest element nesting a URDF may have: TinyXML parses (and urdfdom walks) elements
/// recursively, so 100,000 nested elements would overflow the stack. A URDF nests about 4 deep.
constexpr int kMaxXmlDepth = 256;

/// Whether the elements of `text` nest at most `limit` deep, counted by tags alone ("<a" opens,
/// "</a" and "/>" close; comments, declarations and processing instructions are skipped): an
/// over-count at worst, so a real URDF always passes.
bool xml_nesting_within(const std::string& text, int limit) {
  int depth = 0;
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    if (text[i] == '<') {
      const char next = text[i + 1];
      if (next == '/') {
        --depth;
      } else if (next != '!' && next != '?') {
        if (++depth > limit) return false;
      }
    } else if (text[i] == '/' && text[i + 1] == '>') {
      --depth;
    }
  }
  return true;
}

urdf::ModelInterfaceSharedPtr parse_urdf(const fs::path& file, const std::string& text) {
  if (!xml_nesting_within(text, kMaxXmlDepth))
    throw InputError(file.string() + ": XML nested deeper than " + std::to_string(kMaxXmlDepth) +
                     " elements");
  // urdfdom reports bad XML without a position; TinyXML (which urdfdom uses) gives line/column.
  TiXmlDocument document;
  document.Parse(text.c_str());
  if (document.Error())
    throw InputError(file.string() + ":" + std::to_string(document.ErrorRow()) + ":" +
                     std::to_string(document.ErrorCol()) +
                     ": malformed XML: " + document.ErrorDesc());
  static std::mutex console_mutex;
  std::lock_guard<std::mutex> lock(console_mutex);
  UrdfMessages messages;
  console_bridge::useOutputHandler(&messages);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw InputError(file.string() + ": not a valid URDF: " +
                     (messages.first_error.empty() ? "urdfdom rejected it" : messages.first_error));
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

/// The description's JSON with the file name for messages.
struct Description {
  fs::path file;
  json root;

  [[noreturn]] void fail(const std::string& element, const std::string& problem) const {
    throw InputError(file.string() + ": " + element + ": " + problem);
  }
  const json& member(const json& object, const std::string& key, const std::string& where,
                     json::value_t type, bool required = true) const {
    static const json absent;
    const auto it = object.find(key);
    const std::string element = where.empty() ? key : where + "." + key;
    if (it == object.end()) {
      if (required) fail(element, "required field missing");
      return absent;
    }
    const bool ok = type == json::value_t::number_float ? it->is_number() : it->type() == type;
    if (!ok) {
      static const std::map<json::value_t, const char*> names = {
          {json::value_t::string, "a string"},
          {json::value_t::array, "an array"},
          {json::value_t::object, "an object"},
          {json::value_t::number_float, "a number"},
          {json::value_t::boolean, "a boolean"}};
      fail(element, std::string("must be ") + names.at(type) + ", got " + it->dump());
    }
    return *it;
  }
  std::string string(const json& object, const std::string& key, const std::string& where) const {
    return member(object, key, where, json::value_t::string).get<std::string>();
  }
};

Eigen::Vector3d vector3(const Description& d, const json& value, const std::string& element) {
  if (!value.is_array() || value.size() != 3 ||
      !std::all_of(value.begin(), value.end(), [](const json& v) { return v.is_number(); }))
    d.fail(element, "must be [x, y, z], got " + value.dump());
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

/// A misspelt optional field would be silently ignored: refuse fields we do not know.
void check_fields(const Description& d, const json& object, const std::string& where,
                  const std::vector<std::string>& known) {
  for (auto it = object.begin(); it != object.end(); ++it)
    if (std::find(known.begin(), known.end(), it.key()) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      d.fail(where.empty() ? it.key() : where + "." + it.key(),
             "unknown field (known: " + list + ")");
    }
}

/// A link's collision shapes and mass, as HandLink.
HandLink read_link(const fs::path& urdf_file, const urdf::Link* link, int parent_joint) {
  HandLink out;
  out.name = link->name;
  out.parent_joint = parent_joint;
  if (link->inertial) out.mass = link->inertial->mass;
  for (const auto& collision : link->collision_array) {
    if (!collision || !collision->geometry) continue;
    LinkShape shape;
    shape.origin = to_isometry(collision->origin);
    const auto& g = collision->geometry;
    const std::string element = urdf_file.string() + ": link '" + link->name + "': <collision>";
    switch (g->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*g);
        shape.type = LinkShape::Type::Box;
        shape.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        if ((shape.box_size.array() <= 0.0).any())
          throw InputError(element + ": <box size> must be positive");
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*g);
        shape.type = LinkShape::Type::Cylinder;
        shape.radius = cylinder.radius;
        shape.length = cylinder.length;
        if (shape.radius <= 0.0 || shape.length <= 0.0)
          throw InputError(element + ": <cylinder> radius and length must be positive");
        break;
      }
      case urdf::Geometry::SPHERE: {
        shape.type = LinkShape::Type::Sphere;
        shape.radius = static_cast<const urdf::Sphere&>(*g).radius;
        if (shape.radius <= 0.0) throw InputError(element + ": <sphere radius> must be positive");
        break;
      }
      default:
        throw InputError(element +
                         ": <mesh> geometry is not supported (use box, cylinder, sphere)");
    }
    out.shapes.push_back(shape);
  }
  return out;
}

/// A joint's type, origin, axis and limits, as HandJoint (child_link set by the caller).
HandJoint read_joint(const fs::path& urdf_file, const urdf::Joint& joint, int parent_link) {
  HandJoint j;
  j.name = joint.name;
  j.parent_link = parent_link;
  j.origin = to_isometry(joint.parent_to_joint_origin_transform);
  const std::string element = urdf_file.string() + ": joint '" + joint.name + "'";
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      j.type = JointType::Revolute;
      break;
    case urdf::Joint::PRISMATIC:
      j.type = JointType::Prismatic;
      break;
    case urdf::Joint::FIXED:
      j.type = JointType::Fixed;
      break;
    default:
      throw InputError(element + ": type must be revolute, continuous, prismatic or fixed");
  }
  if (j.type != JointType::Fixed) {
    j.axis = Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!(j.axis.norm() > 1e-9)) throw InputError(element + ": <axis> must not be zero");
    j.axis.normalize();
    if (joint.type == urdf::Joint::CONTINUOUS || !joint.limits) {
      j.lower = -std::numeric_limits<double>::infinity();
      j.upper = std::numeric_limits<double>::infinity();
    } else {
      j.lower = joint.limits->lower;
      j.upper = joint.limits->upper;
      if (!(j.lower <= j.upper))
        throw InputError(element + ": <limit> lower " + std::to_string(j.lower) +
                         " is above upper " + std::to_string(j.upper));
    }
  }
  return j;
}

/// The URDF as our tree: links parents first, joints[k - 1] the parent joint of links[k]; a
/// depth-first walk with children by name, so the order does not depend on urdfdom's
/// containers. An explicit stack, not recursion: a chain of 20,000 links is a valid URDF.
void build_tree(const fs::path& urdf_file, const urdf::ModelInterface& urdf,
                HandModel::Impl& hand) {
  const auto root = urdf.getRoot();
  if (!root) throw InputError(urdf_file.string() + ": URDF has no root link");
  struct PendingJoint {
    const urdf::Joint* joint;
    int parent_link;
  };
  std::vector<PendingJoint> pending;
  const auto add_link = [&](const urdf::Link* link, int parent_joint) {
    const int index = static_cast<int>(hand.links.size());
    HandLink out = read_link(urdf_file, link, parent_joint);
    hand.link_by_name[out.name] = index;
    hand.links.push_back(std::move(out));
    std::vector<const urdf::Joint*> children;
    for (const auto& joint : link->child_joints) children.push_back(joint.get());
    // Reverse name order on the stack: the first by name is walked first.
    std::sort(children.begin(), children.end(),
              [](const auto* a, const auto* b) { return a->child_link_name > b->child_link_name; });
    for (const urdf::Joint* joint : children) pending.push_back({joint, index});
  };
  add_link(root.get(), -1);
  while (!pending.empty()) {
    const PendingJoint next = pending.back();
    pending.pop_back();
    const int joint_index = static_cast<int>(hand.joints.size());
    HandJoint j = read_joint(urdf_file, *next.joint, next.parent_link);
    j.child_link = static_cast<int>(hand.links.size());
    hand.joint_by_name[j.name] = joint_index;
    hand.joints.push_back(j);
    add_link(urdf.getLink(next.joint->child_link_name).get(), joint_index);
  }
}

/// joint = offset + multiplier * dof for one joint of a DOF.
struct Coupling {
  double multiplier = 1.0;
  double offset = 0.0;
};

void check_mimics(const fs::path& urdf_file, const urdf::ModelInterface& urdf,
                  const HandModel::Impl& hand) {
  for (const HandJoint& j : hand.joints) {
    const auto joint = urdf.getJoint(j.name);
    if (!joint->mimic) continue;
    const std::string element = urdf_file.string() + ": joint '" + j.name + "': <mimic joint=\"" +
                                joint->mimic->joint_name + "\">";
    if (!hand.joint_by_name.count(joint->mimic->joint_name))
      throw InputError(element + ": no joint of that name");
    // Follow the chain; coming back to a joint already on it is a cycle.
    std::vector<std::string> chain = {j.name};
    auto current = joint;
    while (current->mimic) {
      const std::string next = current->mimic->joint_name;
      if (std::find(chain.begin(), chain.end(), next) != chain.end()) {
        std::string path;
        for (const auto& name : chain) path += name + " -> ";
        throw InputError(element + ": mimic cycle " + path + next);
      }
      chain.push_back(next);
      current = urdf.getJoint(next);
      if (!current) break;
    }
  }
}

void read_dofs(const Description& d, const fs::path& urdf_file, const urdf::ModelInterface& urdf,
               HandModel::Impl& hand) {
  const json& dofs = d.member(d.root, "dofs", "", json::value_t::array);
  if (dofs.empty()) d.fail("dofs", "needs at least one DOF");
  std::vector<std::optional<Coupling>> coupling(hand.joints.size());
  const std::string urdf_name = urdf_file.filename().string();
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const std::string where = "dofs[" + std::to_string(i) + "]";
    const json& entry = dofs[i];
    if (!entry.is_object()) d.fail(where, "must be an object");
    check_fields(d, entry, where, {"name", "joints", "closing", "breakaway", "lower", "upper"});
    HandDof dof;
    dof.name = d.string(entry, "name", where);
    if (hand.dof_by_name.count(dof.name))
      d.fail(where + ".name", "duplicate DOF '" + dof.name + "'");
    const json& closing = d.member(entry, "closing", where, json::value_t::string, false);
    const std::string closing_text = closing.is_null() ? "positive" : closing.get<std::string>();
    if (closing_text == "positive")
      dof.closing_sign = 1;
    else if (closing_text == "negative")
      dof.closing_sign = -1;
    else if (closing_text == "none")
      dof.closing_sign = 0;
    else
      d.fail(where + ".closing", "must be positive, negative or none, got '" + closing_text + "'");
    dof.closes = dof.closing_sign != 0;
    const int dof_index = static_cast<int>(hand.dofs.size());
    const json& joints = d.member(entry, "joints", where, json::value_t::array);
    if (joints.empty()) d.fail(where + ".joints", "needs at least one joint");
    for (std::size_t n = 0; n < joints.size(); ++n) {
      const std::string jwhere = where + ".joints[" + std::to_string(n) + "]";
      const json& jentry = joints[n];
      std::string name;
      std::optional<Coupling> given;
      if (jentry.is_string()) {
        name = jentry.get<std::string>();
      } else if (jentry.is_object()) {
        check_fields(d, jentry, jwhere, {"joint", "multiplier", "offset"});
        name = d.string(jentry, "joint", jwhere);
        Coupling c;
        c.multiplier =
            d.member(jentry, "multiplier", jwhere, json::value_t::number_float, false).is_null()
                ? 1.0
                : jentry["multiplier"].get<double>();
        c.offset = d.member(jentry, "offset", jwhere, json::value_t::number_float, false).is_null()
                       ? 0.0
                       : jentry["offset"].get<double>();
        given = c;
      } else {
        d.fail(jwhere, "must be a joint name or {joint, multiplier, offset}");
      }
      const auto found = hand.joint_by_name.find(name);
      if (found == hand.joint_by_name.end())
        d.fail(jwhere, "no joint '" + name + "' in " + urdf_name);
      HandJoint& joint = hand.joints[static_cast<std::size_t>(found->second)];
      if (joint.type == JointType::Fixed)
        d.fail(jwhere, "joint '" + name + "' is fixed in " + urdf_name);
      if (joint.dof == dof_index)
        d.fail(jwhere, "joint '" + name + "' is listed twice in DOF '" + dof.name + "'");
      if (joint.dof >= 0)
        d.fail(jwhere, "joint '" + name + "' is driven by DOF '" +
                           hand.dofs[static_cast<std::size_t>(joint.dof)].name + "' already");
      const auto mimic = urdf.getJoint(name)->mimic;
      if (!given && mimic) {
        // The URDF's <mimic>, composed along the chain to a joint this DOF drives.
        const auto target = hand.joint_by_name.find(mimic->joint_name);
        const int t = target->second;
        if (hand.joints[static_cast<std::size_t>(t)].dof != dof_index)
          d.fail(jwhere, "joint '" + name + "' mimics '" + mimic->joint_name + "', which DOF '" +
                             dof.name + "' does not drive (list it first)");
        const Coupling& base = *coupling[static_cast<std::size_t>(t)];
        given = Coupling{mimic->multiplier * base.multiplier,
                         mimic->offset + mimic->multiplier * base.offset};
      }
      if (!given) {
        if (n != 0)
          d.fail(jwhere,
                 "joint '" + name + "' has no <mimic> in " + urdf_name + " and no multiplier here");
        given = Coupling{};
      }
      coupling[static_cast<std::size_t>(found->second)] = given;
      joint.dof = dof_index;
      joint.multiplier = given->multiplier;
      joint.offset = given->offset;
      dof.joints.push_back(found->second);
    }
    // Limits: given, or those of the first joint mapped back through its coupling.
    const HandJoint& first = hand.joints[static_cast<std::size_t>(dof.joints.front())];
    double lower = (first.lower - first.offset) / first.multiplier;
    double upper = (first.upper - first.offset) / first.multiplier;
    if (lower > upper) std::swap(lower, upper);
    const json& given_lower = d.member(entry, "lower", where, json::value_t::number_float, false);
    const json& given_upper = d.member(entry, "upper", where, json::value_t::number_float, false);
    dof.lower = given_lower.is_null() ? lower : given_lower.get<double>();
    dof.upper = given_upper.is_null() ? upper : given_upper.get<double>();
    if (!(dof.lower <= dof.upper))
      d.fail(where,
             "lower " + std::to_string(dof.lower) + " is above upper " + std::to_string(dof.upper));
    const json& breakaway = d.member(entry, "breakaway", where, json::value_t::array, false);
    for (std::size_t n = 0; n < breakaway.size(); ++n) {
      const std::string bwhere = where + ".breakaway[" + std::to_string(n) + "]";
      if (!breakaway[n].is_string()) d.fail(bwhere, "must be a joint name");
      const std::string name = breakaway[n].get<std::string>();
      const auto found = hand.joint_by_name.find(name);
      if (found == hand.joint_by_name.end())
        d.fail(bwhere, "no joint '" + name + "' in " + urdf_name);
      HandJoint& joint = hand.joints[static_cast<std::size_t>(found->second)];
      if (joint.dof != dof_index)
        d.fail(bwhere, "joint '" + name + "' is not one of this DOF's joints");
      if (!dof.closes) d.fail(bwhere, "a DOF that does not close cannot break away");
      joint.breakaway = true;
    }
    hand.dof_by_name[dof.name] = dof_index;
    hand.dofs.push_back(std::move(dof));
  }
  // URDF joints that mimic a driven joint but are not listed follow it too.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t j = 0; j < hand.joints.size(); ++j) {
      HandJoint& joint = hand.joints[j];
      if (joint.dof >= 0 || joint.type == JointType::Fixed) continue;
      const auto mimic = urdf.getJoint(joint.name)->mimic;
      if (!mimic) continue;
      const int t = hand.joint_by_name.at(mimic->joint_name);
      const HandJoint& target = hand.joints[static_cast<std::size_t>(t)];
      if (target.dof < 0) continue;
      joint.dof = target.dof;
      joint.multiplier = mimic->multiplier * target.multiplier;
      joint.offset = mimic->offset + mimic->multiplier * target.offset;
      hand.dofs[static_cast<std::size_t>(joint.dof)].joints.push_back(static_cast<int>(j));
      changed = true;
    }
  }
  // Proximal first: links are ordered parents first, so joint order is proximal first.
  for (HandDof& dof : hand.dofs) std::sort(dof.joints.begin(), dof.joints.end());
  hand.rest_value.assign(hand.joints.size(), 0.0);
  for (std::size_t j = 0; j < hand.joints.size(); ++j)
    hand.rest_value[j] = std::clamp(0.0, hand.joints[j].lower, hand.joints[j].upper);
}

/// Which finger DOF moves each link: the nearest closing DOF on the way to the root. Links are
/// parents first, so each takes its parent joint's DOF or its parent link's finger (linear in
/// the links: a walk to the root from each would be quadratic in a long chain).
void assign_fingers(HandModel::Impl& hand) {
  for (HandLink& link : hand.links) {
    link.finger = -1;
    if (link.parent_joint < 0) continue;
    const HandJoint& joint = hand.joints[static_cast<std::size_t>(link.parent_joint)];
    if (joint.dof >= 0 && hand.dofs[static_cast<std::size_t>(joint.dof)].closes)
      link.finger = joint.dof;
    else
      link.finger = hand.links[static_cast<std::size_t>(joint.parent_link)].finger;
  }
}

void read_palm(const Description& d, const fs::path& urdf_file, HandModel::Impl& hand) {
  const std::string palm = d.string(d.root, "palm_link", "");
  const auto found = hand.link_by_name.find(palm);
  if (found == hand.link_by_name.end())
    d.fail("palm_link", "no link '" + palm + "' in " + urdf_file.filename().string());
  hand.palm_link = found->second;
  // Root -> palm must be rigid, so the hand frame is fixed in the root link.
  Eigen::Isometry3d T_root_palm = Eigen::Isometry3d::Identity();
  for (int j = hand.links[static_cast<std::size_t>(found->second)].parent_joint; j >= 0;) {
    const HandJoint& joint = hand.joints[static_cast<std::size_t>(j)];
    if (joint.type != JointType::Fixed)
      d.fail("palm_link", "joint '" + joint.name + "' between the root and the palm moves");
    T_root_palm = joint.origin * T_root_palm;
    j = hand.links[static_cast<std::size_t>(joint.parent_link)].parent_joint;
  }
  Eigen::Isometry3d T_palm_hand = Eigen::Isometry3d::Identity();
  const json& frame = d.member(d.root, "palm_frame", "", json::value_t::object, false);
  if (!frame.is_null()) {
    check_fields(d, frame, "palm_frame", {"position", "orientation"});
    T_palm_hand.translation() = vector3(
        d, d.member(frame, "position", "palm_frame", json::value_t::array), "palm_frame.position");
    const json& q = d.member(frame, "orientation", "palm_frame", json::value_t::array);
    if (q.size() != 4 ||
        !std::all_of(q.begin(), q.end(), [](const json& v) { return v.is_number(); }))
      d.fail("palm_frame.orientation", "must be [x, y, z, w], got " + q.dump());
    const Eigen::Quaterniond rotation(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                      q[2].get<double>());
    if (std::abs(rotation.norm() - 1.0) > 1e-6)
      d.fail("palm_frame.orientation", "must be a unit quaternion, got " + q.dump());
    T_palm_hand.linear() = rotation.normalized().toRotationMatrix();
  }
  hand.T_hand_root = (T_root_palm * T_palm_hand).inverse();
}

void check_collision_geometry(const fs::path& urdf_file, const HandModel::Impl& hand) {
  for (std::size_t k = 0; k < hand.links.size(); ++k) {
    const HandLink& link = hand.links[k];
    const bool needed = static_cast<int>(k) == hand.palm_link || link.finger >= 0;
    if (needed && link.shapes.empty())
      throw InputError(urdf_file.string() + ": link '" + link.name +
                       "': no <collision> geometry (the palm and every finger link need one)");
  }
}

void read_materials(const Description& d, HandModel::Impl& hand) {
  const json& materials = d.member(d.root, "materials", "", json::value_t::object, false);
  if (materials.is_null()) return;
  check_fields(d, materials, "materials", {"default", "links"});
  auto parse = [&](const json& value, const std::string& element) {
    if (!value.is_string()) d.fail(element, "must be a material name");
    const auto m = parse_material(value.get<std::string>());
    if (!m)
      d.fail(element, "unknown material '" + value.get<std::string>() +
                          "' (glass, metal, plastic, wood, rubber, stone)");
    return *m;
  };
  if (materials.contains("default")) {
    const Material m = parse(materials["default"], "materials.default");
    for (HandLink& link : hand.links) link.material = m;
  }
  const json& links = d.member(materials, "links", "materials", json::value_t::object, false);
  if (links.is_null()) return;
  for (auto it = links.begin(); it != links.end(); ++it) {
    const std::string element = "materials.links." + it.key();
    const auto found = hand.link_by_name.find(it.key());
    if (found == hand.link_by_name.end()) d.fail(element, "no link of that name");
    hand.links[static_cast<std::size_t>(found->second)].material = parse(it.value(), element);
  }
}

void read_fingertips(const Description& d, HandModel::Impl& hand) {
  const json& tips = d.member(d.root, "fingertips", "", json::value_t::array, false);
  if (tips.is_null()) {
    // Every leaf link a closing DOF moves, at its origin.
    std::vector<bool> has_child(hand.links.size(), false);
    for (const HandJoint& j : hand.joints)
      has_child[static_cast<std::size_t>(j.parent_link)] = true;
    for (std::size_t k = 0; k < hand.links.size(); ++k)
      if (!has_child[k] && hand.links[k].finger >= 0)
        hand.fingertips.push_back(Fingertip{static_cast<int>(k), Eigen::Vector3d::Zero()});
    return;
  }
  for (std::size_t i = 0; i < tips.size(); ++i) {
    const std::string where = "fingertips[" + std::to_string(i) + "]";
    if (!tips[i].is_object()) d.fail(where, "must be {link, point}");
    check_fields(d, tips[i], where, {"link", "point"});
    const std::string link = d.string(tips[i], "link", where);
    const auto found = hand.link_by_name.find(link);
    if (found == hand.link_by_name.end()) d.fail(where + ".link", "no link '" + link + "'");
    Fingertip tip;
    tip.link = found->second;
    const json& point = d.member(tips[i], "point", where, json::value_t::array, false);
    if (!point.is_null()) tip.point = vector3(d, point, where + ".point");
    hand.fingertips.push_back(tip);
  }
}

void read_pregrasps(const Description& d, HandModel::Impl& hand) {
  const json& pregrasps = d.member(d.root, "pregrasps", "", json::value_t::array);
  for (std::size_t i = 0; i < pregrasps.size(); ++i) {
    const std::string where = "pregrasps[" + std::to_string(i) + "]";
    if (!pregrasps[i].is_object()) d.fail(where, "must be {name, dofs}");
    check_fields(d, pregrasps[i], where, {"name", "dofs"});
    const std::string name = d.string(pregrasps[i], "name", where);
    const auto kind = parse_pregrasp(name);
    if (!kind)
      d.fail(where + ".name",
             "unknown pre-grasp '" + name + "' (cylindrical, spherical, pinch, hook)");
    for (const PregraspPosture& p : hand.pregrasps)
      if (p.kind == *kind) d.fail(where + ".name", "duplicate pre-grasp '" + name + "'");
    PregraspPosture posture;
    posture.kind = *kind;
    posture.dofs.resize(static_cast<Eigen::Index>(hand.dofs.size()));
    for (std::size_t k = 0; k < hand.dofs.size(); ++k)
      posture.dofs[static_cast<Eigen::Index>(k)] = hand.dofs[k].open_value();
    const json& dofs = d.member(pregrasps[i], "dofs", where, json::value_t::object, false);
    if (!dofs.is_null()) {
      for (auto it = dofs.begin(); it != dofs.end(); ++it) {
        const std::string element = where + ".dofs." + it.key();
        const auto found = hand.dof_by_name.find(it.key());
        if (found == hand.dof_by_name.end()) d.fail(element, "no DOF of that name");
        if (!it.value().is_number()) d.fail(element, "must be a number, got " + it.value().dump());
        const double value = it.value().get<double>();
        const HandDof& dof = hand.dofs[static_cast<std::size_t>(found->second)];
        // A little slack: values written in decimal degrees-to-radians may round past a limit.
        if (value < dof.lower - 1e-9 || value > dof.upper + 1e-9)
          d.fail(element, "must be within [" + std::to_string(dof.lower) + ", " +
                              std::to_string(dof.upper) + "], got " + std::to_string(value));
        posture.dofs[found->second] = std::clamp(value, dof.lower, dof.upper);
      }
    }
    hand.pregrasps.push_back(std::move(posture));
  }
  if (hand.pregrasps.empty()) d.fail("pregrasps", "needs at least one pre-grasp");
}

}  // namespace

HandModel HandModel::load(const fs::path& file) {
  fs::path description_file = file;
  if (file.extension() == ".urdf") {
    description_file = file.parent_path() / (file.stem().string() + ".hand.json");
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw InputError(file.string() + ": URDF file not found");
    if (!fs::is_regular_file(description_file, ec))
      throw InputError(file.string() + ": no hand description " +
                       description_file.filename().string() +
                       " beside it (a URDF loads as a hand with its description)");
  }
  auto hand = std::make_shared<Impl>();
  Description d;
  d.file = description_file;
  std::istringstream text(read_text(description_file, "hand description"));
  d.root = parse_json_input(text, description_file.string());
  if (!d.root.is_object()) throw InputError(description_file.string() + ": must be a JSON object");
  hand->description_file = description_file;
  check_fields(
      d, d.root, "",
      {"name", "urdf", "palm_link", "palm_frame", "dofs", "fingertips", "materials", "pregrasps"});
  hand->name = d.string(d.root, "name", "");
  const fs::path urdf_file = description_file.parent_path() / d.string(d.root, "urdf", "");
  hand->urdf_file = urdf_file;
  const auto urdf = parse_urdf(urdf_file, read_text(urdf_file, "URDF file"));
  build_tree(urdf_file, *urdf, *hand);
  check_mimics(urdf_file, *urdf, *hand);
  read_dofs(d, urdf_file, *urdf, *hand);
  assign_fingers(*hand);
  read_palm(d, urdf_file, *hand);
  check_collision_geometry(urdf_file, *hand);
  read_materials(d, *hand);
  read_fingertips(d, *hand);
  read_pregrasps(d, *hand);
  for (HandLink& link : hand->links) link.mesh = link_mesh(link.shapes);
  for (const HandJoint& j : hand->joints) {
    Impl::KinematicStep step;
    step.type = j.type;
    step.parent_link = j.parent_link;
    step.R0 = j.origin.linear();
    step.t0 = j.origin.translation();
    Eigen::Matrix3d cross;
    cross << 0, -j.axis.z(), j.axis.y(), j.axis.z(), 0, -j.axis.x(), -j.axis.y(), j.axis.x(), 0;
    step.B = step.R0 * cross;
    step.C = step.R0 * j.axis * j.axis.transpose();
    step.R0_axis = step.R0 * j.axis;
    hand->steps.push_back(step);
  }
  HandModel model;
  model.impl_ = std::move(hand);
  return model;
}

}  // namespace primgrasp
