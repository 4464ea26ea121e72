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
#include <optional>
#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/json_input.hpp>
#include <primgrasp/objects/limits.hpp>
#include <primgrasp/objects/xml_nesting.hpp>
#include <sstream>

#include "derive_description.hpp"
#include "hand_model_impl.hpp"
#include "joint_loop.hpp"
#include "link_mesh.hpp"
#include "mesh_cache.hpp"
#include "package_uri.hpp"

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
  if (const TiXmlElement* robot = document.FirstChildElement("robot"))
    if (const auto loop = joint_loop(*robot))
      throw InputError(file.string() + ": " + *loop + ": the joints must form a tree");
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

/// Refuses a primitive's size beyond what a hand link may be (kMaxHandLinkSize).
void check_hand_sized(double size, const std::string& element, const std::string& what) {
  if (!(size <= kMaxHandLinkSize))
    throw InputError(element + ": " + what + " of " + format_number(size) +
                     " m is larger than a hand link may be (" + format_number(kMaxHandLinkSize) +
                     " m)");
}

/// One <collision> primitive as a LinkShape; nullopt for a <mesh>.
std::optional<LinkShape> primitive_shape(const urdf::Collision& collision,
                                         const std::string& element) {
  LinkShape shape;
  shape.origin = to_isometry(collision.origin);
  const auto& g = collision.geometry;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*g);
      shape.type = LinkShape::Type::Box;
      shape.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      if ((shape.box_size.array() <= 0.0).any())
        throw InputError(element + ": <box size> must be positive");
      check_hand_sized(shape.box_size.maxCoeff(), element, "<box size>");
      return shape;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*g);
      shape.type = LinkShape::Type::Cylinder;
      shape.radius = cylinder.radius;
      shape.length = cylinder.length;
      if (shape.radius <= 0.0 || shape.length <= 0.0)
        throw InputError(element + ": <cylinder> radius and length must be positive");
      check_hand_sized(2.0 * shape.radius, element, "<cylinder> diameter");
      check_hand_sized(shape.length, element, "<cylinder> length");
      return shape;
    }
    case urdf::Geometry::SPHERE:
      shape.type = LinkShape::Type::Sphere;
      shape.radius = static_cast<const urdf::Sphere&>(*g).radius;
      if (shape.radius <= 0.0) throw InputError(element + ": <sphere radius> must be positive");
      check_hand_sized(2.0 * shape.radius, element, "<sphere> diameter");
      return shape;
    default:
      return std::nullopt;
  }
}

/// A <mesh> collision in the link frame: the file (resolved, read once per file), scaled per
/// axis, then placed by the collision's origin.
TriangleMesh mesh_collision(const urdf::Collision& collision, const fs::path& urdf_file,
                            const HandLoadOptions& options, const std::string& element) {
  const auto& mesh = static_cast<const urdf::Mesh&>(*collision.geometry);
  const std::string where = element + ": <mesh filename=\"" + mesh.filename + "\">";
  const fs::path file = resolve_reference(mesh.filename, urdf_file.parent_path(), options, where);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(where + ": " + file.string() + " not found");
  const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
  if (!(scale.array() > 0.0).all() || !scale.allFinite())
    throw InputError(where + ": scale must be positive");
  std::shared_ptr<const TriangleMesh> shared;
  try {
    shared = cached_mesh(file);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  TriangleMesh placed = *shared;
  const Eigen::Isometry3d origin = to_isometry(collision.origin);
  for (Eigen::Vector3d& v : placed.vertices) v = origin * scale.cwiseProduct(v);
  return placed;
}

/// Every <collision> of a link: primitives as shapes (and tessellated into the link's mesh),
/// <mesh> elements into the mesh. A link with a <mesh> keeps its geometry as the mesh alone
/// (no shapes), so the planner collides the whole link as one BVH.
void read_collisions(const urdf::Link& link, const fs::path& urdf_file,
                     const HandLoadOptions& options, HandLink& out) {
  TriangleMesh meshes;
  for (std::size_t c = 0; c < link.collision_array.size(); ++c) {
    const auto& collision = link.collision_array[c];
    if (!collision || !collision->geometry) continue;
    const std::string element =
        urdf_file.string() + ": link '" + link.name + "': <collision>" +
        (link.collision_array.size() > 1 ? "[" + std::to_string(c) + "]" : std::string());
    if (auto shape = primitive_shape(*collision, element))
      out.shapes.push_back(*shape);
    else
      append(meshes, mesh_collision(*collision, urdf_file, options, element));
  }
  out.mesh = link_mesh(out.shapes);
  if (meshes.empty()) return;
  append(out.mesh, meshes);
  out.shapes.clear();
}

/// A URDF joint as ours (its child link not yet placed).
HandJoint read_joint(const urdf::Joint& joint, const fs::path& urdf_file, int parent_link) {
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
  if (j.type == JointType::Fixed) return j;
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
      throw InputError(element + ": <limit> lower " + std::to_string(j.lower) + " is above upper " +
                       std::to_string(j.upper));
  }
  return j;
}

/// The subtree below `root_link` as our tree: links parents first (depth first, children by
/// name), joints[k - 1] the parent joint of links[k]. With an explicit stack, so a chain of
/// any length builds without deep recursion.
void build_tree(const fs::path& urdf_file, const urdf::ModelInterface& urdf,
                const std::string& root_link, const HandLoadOptions& options,
                HandModel::Impl& hand) {
  urdf::LinkConstSharedPtr root = root_link.empty() ? urdf.getRoot() : urdf.getLink(root_link);
  if (!root) {
    if (root_link.empty()) throw InputError(urdf_file.string() + ": URDF has no root link");
    throw InputError(urdf_file.string() + ": root link '" + root_link +
                     "': no link of that name in the URDF");
  }
  auto add_link = [&](const urdf::Link& link, int parent_joint) {
    HandLink out;
    out.name = link.name;
    out.parent_joint = parent_joint;
    if (link.inertial) out.mass = link.inertial->mass;
    read_collisions(link, urdf_file, options, out);
    const int index = static_cast<int>(hand.links.size());
    hand.link_by_name[out.name] = index;
    hand.links.push_back(std::move(out));
    return index;
  };
  // Pending joints, the next to take on top: a link's children go on in reverse name order.
  std::vector<std::pair<urdf::JointConstSharedPtr, int>> pending;
  auto push_children = [&](const urdf::Link& link, int index) {
    std::vector<urdf::JointConstSharedPtr> children(link.child_joints.begin(),
                                                    link.child_joints.end());
    std::sort(children.begin(), children.end(),
              [](const auto& a, const auto& b) { return a->child_link_name > b->child_link_name; });
    for (const auto& joint : children) pending.emplace_back(joint, index);
  };
  push_children(*root, add_link(*root, -1));
  while (!pending.empty()) {
    const auto [joint, parent] = pending.back();
    pending.pop_back();
    const int joint_index = static_cast<int>(hand.joints.size());
    HandJoint j = read_joint(*joint, urdf_file, parent);
    j.child_link = static_cast<int>(hand.links.size());
    hand.joint_by_name[j.name] = joint_index;
    hand.joints.push_back(std::move(j));
    const auto child = urdf.getLink(joint->child_link_name);
    push_children(*child, add_link(*child, joint_index));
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

/// dofs[].closing as a closing sign: +1 positive (default), -1 negative, 0 none.
int read_closing(const Description& d, const json& entry, const std::string& where) {
  const json& closing = d.member(entry, "closing", where, json::value_t::string, false);
  const std::string text = closing.is_null() ? "positive" : closing.get<std::string>();
  if (text == "positive") return 1;
  if (text == "negative") return -1;
  if (text == "none") return 0;
  d.fail(where + ".closing", "must be positive, negative or none, got '" + text + "'");
}

/// One dofs[].joints entry: the joint's name and the coupling it gives (none for a plain name).
std::pair<std::string, std::optional<Coupling>> read_joint_entry(const Description& d,
                                                                 const json& entry,
                                                                 const std::string& where) {
  if (entry.is_string()) return {entry.get<std::string>(), std::nullopt};
  if (!entry.is_object()) d.fail(where, "must be a joint name or {joint, multiplier, offset}");
  check_fields(d, entry, where, {"joint", "multiplier", "offset"});
  Coupling c;
  const json& multiplier = d.member(entry, "multiplier", where, json::value_t::number_float, false);
  const json& offset = d.member(entry, "offset", where, json::value_t::number_float, false);
  if (!multiplier.is_null()) c.multiplier = multiplier.get<double>();
  if (!offset.is_null()) c.offset = offset.get<double>();
  return {d.string(entry, "joint", where), c};
}

/// The state read_dofs builds up: each joint's coupling to its DOF once known.
struct DofReader {
  const Description& d;
  const urdf::ModelInterface& urdf;
  std::string urdf_name;
  HandModel::Impl& hand;
  std::vector<std::optional<Coupling>> coupling;

  /// Joint entry n of DOF `dof` (index dof_index): checked, coupled and driven by it.
  void add_joint(const json& entry, std::size_t n, const std::string& where, HandDof& dof,
                 int dof_index) {
    auto [name, given] = read_joint_entry(d, entry, where);
    const auto found = hand.joint_by_name.find(name);
    if (found == hand.joint_by_name.end()) d.fail(where, "no joint '" + name + "' in " + urdf_name);
    HandJoint& joint = hand.joints[static_cast<std::size_t>(found->second)];
    if (joint.type == JointType::Fixed)
      d.fail(where, "joint '" + name + "' is fixed in " + urdf_name);
    if (joint.dof == dof_index)
      d.fail(where, "joint '" + name + "' is listed twice in DOF '" + dof.name + "'");
    if (joint.dof >= 0)
      d.fail(where, "joint '" + name + "' is driven by DOF '" +
                        hand.dofs[static_cast<std::size_t>(joint.dof)].name + "' already");
    if (!given) given = mimic_coupling(name, where, dof, dof_index);
    if (!given) {
      if (n != 0)
        d.fail(where,
               "joint '" + name + "' has no <mimic> in " + urdf_name + " and no multiplier here");
      given = Coupling{};
    }
    coupling[static_cast<std::size_t>(found->second)] = given;
    joint.dof = dof_index;
    joint.multiplier = given->multiplier;
    joint.offset = given->offset;
    dof.joints.push_back(found->second);
  }

  /// The URDF's <mimic> of joint `name`, composed along the chain to a joint this DOF drives;
  /// nullopt for a joint without one.
  std::optional<Coupling> mimic_coupling(const std::string& name, const std::string& where,
                                         const HandDof& dof, int dof_index) const {
    const auto mimic = urdf.getJoint(name)->mimic;
    if (!mimic) return std::nullopt;
    const int t = hand.joint_by_name.at(mimic->joint_name);
    if (hand.joints[static_cast<std::size_t>(t)].dof != dof_index)
      d.fail(where, "joint '" + name + "' mimics '" + mimic->joint_name + "', which DOF '" +
                        dof.name + "' does not drive (list it first)");
    const Coupling& base = *coupling[static_cast<std::size_t>(t)];
    return Coupling{mimic->multiplier * base.multiplier,
                    mimic->offset + mimic->multiplier * base.offset};
  }

  /// The DOF's range: given, or that of its first joint mapped back through its coupling.
  void read_limits(const json& entry, const std::string& where, HandDof& dof) const {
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
  }

  /// dofs[].breakaway: joints of this DOF that latch (HandState).
  void read_breakaway(const json& entry, const std::string& where, const HandDof& dof,
                      int dof_index) {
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
      if (!dof.closes()) d.fail(bwhere, "a DOF that does not close cannot break away");
      joint.breakaway = true;
    }
  }

  /// dofs[i] of the description.
  void read_dof(const json& entry, std::size_t i) {
    const std::string where = "dofs[" + std::to_string(i) + "]";
    if (!entry.is_object()) d.fail(where, "must be an object");
    check_fields(d, entry, where, {"name", "joints", "closing", "breakaway", "lower", "upper"});
    HandDof dof;
    dof.name = d.string(entry, "name", where);
    if (hand.dof_by_name.count(dof.name))
      d.fail(where + ".name", "duplicate DOF '" + dof.name + "'");
    dof.closing_sign = read_closing(d, entry, where);
    const int dof_index = static_cast<int>(hand.dofs.size());
    const json& joints = d.member(entry, "joints", where, json::value_t::array);
    if (joints.empty()) d.fail(where + ".joints", "needs at least one joint");
    for (std::size_t n = 0; n < joints.size(); ++n)
      add_joint(joints[n], n, where + ".joints[" + std::to_string(n) + "]", dof, dof_index);
    read_limits(entry, where, dof);
    read_breakaway(entry, where, dof, dof_index);
    hand.dof_by_name[dof.name] = dof_index;
    hand.dofs.push_back(std::move(dof));
  }
};

/// URDF joints that mimic a driven joint but are not listed follow it too (composed).
void adopt_unlisted_mimics(const urdf::ModelInterface& urdf, HandModel::Impl& hand) {
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t j = 0; j < hand.joints.size(); ++j) {
      HandJoint& joint = hand.joints[j];
      if (joint.dof >= 0 || joint.type == JointType::Fixed) continue;
      const auto mimic = urdf.getJoint(joint.name)->mimic;
      if (!mimic) continue;
      const HandJoint& target =
          hand.joints[static_cast<std::size_t>(hand.joint_by_name.at(mimic->joint_name))];
      if (target.dof < 0) continue;
      joint.dof = target.dof;
      joint.multiplier = mimic->multiplier * target.multiplier;
      joint.offset = mimic->offset + mimic->multiplier * target.offset;
      hand.dofs[static_cast<std::size_t>(joint.dof)].joints.push_back(static_cast<int>(j));
      changed = true;
    }
  }
}

void read_dofs(const Description& d, const fs::path& urdf_file, const urdf::ModelInterface& urdf,
               HandModel::Impl& hand) {
  const json& dofs = d.member(d.root, "dofs", "", json::value_t::array);
  if (dofs.empty()) d.fail("dofs", "needs at least one DOF");
  DofReader reader{d, urdf, urdf_file.filename().string(), hand,
                   std::vector<std::optional<Coupling>>(hand.joints.size())};
  for (std::size_t i = 0; i < dofs.size(); ++i) reader.read_dof(dofs[i], i);
  adopt_unlisted_mimics(urdf, hand);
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
    for (int j = link.parent_joint; j >= 0;) {
      const HandJoint& joint = hand.joints[static_cast<std::size_t>(j)];
      if (joint.dof >= 0 && hand.dofs[static_cast<std::size_t>(joint.dof)].closes()) {
        link.finger = joint.dof;
        break;
      }
      j = hand.links[static_cast<std::size_t>(joint.parent_link)].parent_joint;
    }
  }
}

/// Pose of link `link` in the root link's frame. Every joint between them must be fixed: the
/// name of the first one that moves is returned otherwise.
std::optional<std::string> rigid_pose_in_root(const HandModel::Impl& hand, int link,
                                              Eigen::Isometry3d& T_root_link) {
  T_root_link = Eigen::Isometry3d::Identity();
  for (int j = hand.links[static_cast<std::size_t>(link)].parent_joint; j >= 0;) {
    const HandJoint& joint = hand.joints[static_cast<std::size_t>(j)];
    if (joint.type != JointType::Fixed) return joint.name;
    T_root_link = joint.origin * T_root_link;
    j = hand.links[static_cast<std::size_t>(joint.parent_link)].parent_joint;
  }
  return std::nullopt;
}

/// {"position": [x, y, z], "orientation": [x, y, z, w]} (m, unit quaternion) at `where`.
Eigen::Isometry3d read_pose(const Description& d, const json& frame, const std::string& where) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() =
      vector3(d, d.member(frame, "position", where, json::value_t::array), where + ".position");
  const json& q = d.member(frame, "orientation", where, json::value_t::array);
  if (q.size() != 4 ||
      !std::all_of(q.begin(), q.end(), [](const json& v) { return v.is_number(); }))
    d.fail(where + ".orientation", "must be [x, y, z, w], got " + q.dump());
  const Eigen::Quaterniond rotation(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                    q[2].get<double>());
  if (std::abs(rotation.norm() - 1.0) > 1e-6)
    d.fail(where + ".orientation", "must be a unit quaternion, got " + q.dump());
  T.linear() = rotation.normalized().toRotationMatrix();
  return T;
}

void read_palm(const Description& d, const fs::path& urdf_file, HandModel::Impl& hand) {
  const std::string palm = d.string(d.root, "palm_link", "");
  const auto found = hand.link_by_name.find(palm);
  if (found == hand.link_by_name.end())
    d.fail("palm_link", "no link '" + palm + "' in " + urdf_file.filename().string());
  hand.palm_link = found->second;
  // Root -> palm must be rigid, so the hand frame is fixed in the root link.
  Eigen::Isometry3d T_root_palm;
  if (const auto moving = rigid_pose_in_root(hand, found->second, T_root_palm))
    d.fail("palm_link", "joint '" + *moving + "' between the root and the palm moves");
  Eigen::Isometry3d T_palm_hand = Eigen::Isometry3d::Identity();
  const json& frame = d.member(d.root, "palm_frame", "", json::value_t::object, false);
  if (!frame.is_null()) {
    check_fields(d, frame, "palm_frame", {"position", "orientation"});
    T_palm_hand = read_pose(d, frame, "palm_frame");
  }
  hand.T_hand_root = (T_root_palm * T_palm_hand).inverse();
}

/// The flange and the tool frame (hands/README.md): links rigidly attached to the palm, or
/// (the TCP) a pose in the palm frame.
void read_tool_frames(const Description& d, const fs::path& urdf_file, HandModel::Impl& hand) {
  const std::string urdf_name = urdf_file.filename().string();
  auto rigid_link_in_hand = [&](const std::string& name, const std::string& element) {
    const auto found = hand.link_by_name.find(name);
    if (found == hand.link_by_name.end()) d.fail(element, "no link '" + name + "' in " + urdf_name);
    Eigen::Isometry3d T_root_link;
    if (const auto moving = rigid_pose_in_root(hand, found->second, T_root_link))
      d.fail(element,
             "link '" + name + "' is not rigid with the palm (joint '" + *moving + "' moves)");
    return Eigen::Isometry3d(hand.T_hand_root * T_root_link);
  };
  const json& flange = d.member(d.root, "flange", "", json::value_t::string, false);
  hand.flange_link = flange.is_null() ? hand.links.front().name : flange.get<std::string>();
  hand.T_palm_flange = rigid_link_in_hand(hand.flange_link, "flange");
  const json& tcp = d.member(d.root, "tcp", "", json::value_t::object, false);
  if (tcp.is_null()) return;
  check_fields(d, tcp, "tcp", {"link", "position", "orientation"});
  if (tcp.contains("link")) {
    if (tcp.contains("position") || tcp.contains("orientation"))
      d.fail("tcp", "give either a link or a position and orientation, not both");
    hand.T_palm_tcp = rigid_link_in_hand(d.string(tcp, "link", "tcp"), "tcp.link");
  } else {
    hand.T_palm_tcp = read_pose(d, tcp, "tcp");
  }
}

void check_collision_geometry(const fs::path& urdf_file, const HandModel::Impl& hand) {
  for (std::size_t k = 0; k < hand.links.size(); ++k) {
    const HandLink& link = hand.links[k];
    const bool needed = static_cast<int>(k) == hand.palm_link || link.finger >= 0;
    if (needed && link.mesh.empty())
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
             "unknown pre-grasp '" + name + "' (cylindrical, spherical, pinch, hook, closed)");
    for (const PregraspPosture& p : hand.pregrasps)
      if (p.kind == *kind) d.fail(where + ".name", "duplicate pre-grasp '" + name + "'");
    PregraspPosture posture;
    posture.kind = *kind;
    posture.dofs.resize(static_cast<Eigen::Index>(hand.dofs.size()));
    // A DOF the entry does not name is open, or at its closing limit in the closed posture.
    for (std::size_t k = 0; k < hand.dofs.size(); ++k)
      posture.dofs[static_cast<Eigen::Index>(k)] =
          *kind == Pregrasp::Closed ? hand.dofs[k].closed_value() : hand.dofs[k].open_value();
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

/// The description's JSON: the file, or (a URDF with none beside it) nothing yet.
Description read_description(const fs::path& file, bool& derived) {
  Description d;
  d.file = file;
  derived = false;
  if (file.extension() == ".urdf") {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw InputError(file.string() + ": URDF file not found");
    const fs::path beside = file.parent_path() / (file.stem().string() + ".hand.json");
    if (!fs::is_regular_file(beside, ec)) {
      derived = true;
      return d;
    }
    d.file = beside;
  }
  std::istringstream text(read_text(d.file, "hand description"));
  d.root = parse_json_input(text, d.file.string());
  if (!d.root.is_object()) throw InputError(d.file.string() + ": must be a JSON object");
  check_fields(d, d.root, "",
               {"name", "urdf", "root_link", "palm_link", "palm_frame", "flange", "tcp", "dofs",
                "fingertips", "materials", "pregrasps"});
  return d;
}

}  // namespace

HandModel HandModel::load(const fs::path& file, const HandLoadOptions& options) {
  bool derived = false;
  Description d = read_description(file, derived);
  auto hand = std::make_shared<Impl>();
  hand->description_file = d.file;
  const fs::path urdf_file =
      derived ? file
              : resolve_reference(d.string(d.root, "urdf", ""), d.file.parent_path(), options,
                                  d.file.string() + ": urdf");
  hand->urdf_file = urdf_file;
  const auto urdf = parse_urdf(urdf_file, read_text(urdf_file, "URDF file"));
  std::string root_link = options.root_link;
  if (root_link.empty() && !derived) {
    const json& given = d.member(d.root, "root_link", "", json::value_t::string, false);
    if (!given.is_null()) root_link = given.get<std::string>();
  }
  build_tree(urdf_file, *urdf, root_link, options, *hand);
  check_mimics(urdf_file, *urdf, *hand);
  if (derived) d.root = derive_description(urdf_file, *urdf, *hand);
  hand->name = d.string(d.root, "name", "");
  read_dofs(d, urdf_file, *urdf, *hand);
  assign_fingers(*hand);
  read_palm(d, urdf_file, *hand);
  read_tool_frames(d, urdf_file, *hand);
  check_collision_geometry(urdf_file, *hand);
  read_materials(d, *hand);
  read_fingertips(d, *hand);
  read_pregrasps(d, *hand);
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
