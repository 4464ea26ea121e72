#pragma once
/// An immutable hand: URDF kinematics and collision geometry plus the hand description
/// (actuated DOFs, coupling, breakaway, pre-grasps, materials, palm frame). Shared between
/// threads; every query carries its own HandState (the Model/Data split of Pinocchio).
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <primgrasp/hands/pregrasp.hpp>
#include <primgrasp/objects/material.hpp>
#include <primgrasp/objects/triangle_mesh.hpp>
#include <string>
#include <vector>

namespace primgrasp {

/// One collision shape of a link, in the link frame.
struct LinkShape {
  enum class Type { Box, Cylinder, Capsule, Sphere };
  Type type = Type::Box;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< full edge lengths (Box)
  double radius = 0.0;                                 ///< Cylinder, Capsule, Sphere
  double length = 0.0;  ///< Cylinder, Capsule: along the shape's z, between the cap centres
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape frame in link frame
};

struct HandLink {
  std::string name;
  int parent_joint = -1;  ///< index into joints(); -1 for the root link
  /// The link's primitive collision shapes; empty for a link without collision geometry and
  /// for a link with a URDF <mesh> collision (then `mesh` holds all of its geometry).
  std::vector<LinkShape> shapes;
  /// All collision geometry as one triangle mesh, in the link frame: the shapes tessellated
  /// and every <mesh> collision (read through assimp once per file and scale).
  TriangleMesh mesh;
  Material material = Material::Plastic;
  double mass = 0.0;  ///< kg
  int finger = -1;    ///< index into dofs() of the finger DOF that moves it; -1 if none
};

enum class JointType { Revolute, Prismatic, Fixed };

struct HandJoint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child joint frame in parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit, in the joint frame
  double lower = 0.0, upper = 0.0;                           ///< rad or m
  int dof = -1;             ///< the actuated DOF driving it; -1 for a fixed joint
  double multiplier = 1.0;  ///< joint = offset + multiplier * dof (URDF mimic, or the description)
  double offset = 0.0;
  bool breakaway = false;  ///< latches when its link is blocked while the DOF closes on
};

/// An actuated degree of freedom (a motor).
struct HandDof {
  std::string name;  ///< "spread", "f1", ...
  double lower = 0.0, upper = 0.0;
  /// +1: closing increases the DOF (Barrett fingers), -1: closing decreases it (a gripper's
  /// opening); 0 when the DOF does not close (spread, held while the fingers close).
  int closing_sign = 1;
  std::vector<int> joints;  ///< joints it drives, proximal first
  /// The DOF value of the open hand: the end of its range away from closing (lower for
  /// closing_sign +1, upper for -1; 0 clamped to the range for a DOF that does not close or
  /// whose open end is unbounded).
  double open_value() const;
  /// The DOF value of the closed hand: the end of its range towards closing (upper for
  /// closing_sign +1, lower for -1); open_value() for a DOF that does not close or whose
  /// closing end is unbounded.
  double closed_value() const;
  /// A finger DOF that closing moves (closing_sign != 0).
  bool closes() const { return closing_sign != 0; }
};

/// A point on a finger that the CLI and reports show, e.g. the middle of a fingertip's end.
struct Fingertip {
  int link = -1;                                    ///< index into links()
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< m, in the link frame
};

struct PregraspPosture {
  Pregrasp kind = Pregrasp::Cylindrical;
  Eigen::VectorXd dofs;  ///< DOF values (fingers open; at their closing limits for Closed)
};

class HandState;

/// How HandModel::load finds what a description or URDF refers to.
struct HandLoadOptions {
  /// Folders that package://NAME/... URIs resolve against, searched first: each either holds
  /// package NAME as a sub-folder or is itself the folder NAME. Then the folders of the
  /// ROS_PACKAGE_PATH environment variable (':'-separated), the same way. Default: none.
  std::vector<std::filesystem::path> package_path;
  /// The hand's root link when the hand is part of a larger robot (the hand is the subtree
  /// below it, e.g. "panda_link8"). Empty (default): the description's "root_link", else the
  /// URDF's root.
  std::string root_link;
};

class HandModel {
 public:
  /// Loads a hand description (JSON, documented in hands/README.md) and the URDF it names
  /// (relative to the description). A path ending in ".urdf" stands for the description beside
  /// it with the same stem ("x.urdf" -> "x.hand.json"). Throws InputError
  /// "<file>: <element>: <problem>".
  /// A URDF without a description beside it loads alone: its DOFs, closing directions and
  /// pre-grasp are derived (hands/README.md).
  static HandModel load(const std::filesystem::path& description_file,
                        const HandLoadOptions& options = {});
  /// A shipped hand by name (one of hand_names()), else a path to a description or URDF.
  /// Throws InputError "unknown hand '<name>' (shipped: ...)" when it is neither.
  static HandModel find(const std::string& name_or_path, const HandLoadOptions& options = {});
  /// The names find() knows, sorted: "allegro", "barrett", "gripper", "panda".
  static std::vector<std::string> hand_names();
  /// The description file a shipped hand's name stands for (found as barrett() finds its
  /// own); nullopt for another name.
  static std::optional<std::filesystem::path> shipped_hand_file(const std::string& name);
  /// The Barrett BH8-282 shipped with primgrasp (found in the source or install tree).
  static HandModel barrett();

  const std::string& name() const;
  const std::vector<HandLink>& links() const;
  const std::vector<HandJoint>& joints() const;
  const std::vector<HandDof>& dofs() const;
  const std::vector<PregraspPosture>& pregrasps() const;
  /// The fingertips the description names (or, when it names none, the origin of every leaf
  /// link moved by a closing DOF).
  const std::vector<Fingertip>& fingertips() const;
  /// The files it was loaded from.
  const std::filesystem::path& description_file() const;
  const std::filesystem::path& urdf_file() const;
  /// Index of the palm link (the hand frame is fixed to it).
  int palm_link() const;
  /// The URDF link the hand is mounted by (the end effector's parent link, e.g. panda_link8):
  /// the description's "flange", by default the hand's root link.
  const std::string& flange_link() const;
  /// The flange link's frame in the hand (palm) frame.
  const Eigen::Isometry3d& T_palm_flange() const;
  /// The tool frame (TCP) in the hand (palm) frame: the description's "tcp" (a link, or a
  /// pose in the palm frame), by default the palm frame itself (identity).
  const Eigen::Isometry3d& T_palm_tcp() const;
  std::optional<int> link_index(const std::string& name) const;
  std::optional<int> joint_index(const std::string& name) const;
  std::optional<int> dof_index(const std::string& name) const;
  /// The posture of a pre-grasp; throws InputError when this hand does not have it.
  const PregraspPosture& pregrasp(Pregrasp kind) const;

  /// Joint values for DOF values: DOF limits, coupling (multiplier, offset), then joint limits.
  /// Joints no DOF drives (fixed ones, or movable ones the description leaves out) are held at
  /// 0 clamped to their limits. Throws InputError when dofs has the wrong size.
  Eigen::VectorXd joint_values(const Eigen::VectorXd& dofs) const;
  /// The value of one joint for a value of its DOF (coupling, then the joint's limits); the
  /// joint's rest value (see joint_values) when no DOF drives it.
  double coupled_joint_value(int joint, double dof_value) const;
  /// Pose of every link in the hand frame (origin at the palm surface centre, +z approach),
  /// indexed like links(). Links are ordered parents first (links()[0] is the root).
  std::vector<Eigen::Isometry3d> link_poses(const Eigen::VectorXd& joint_values) const;
  /// The same without allocating once `poses` has the capacity: for the inner loops of the
  /// contact simulator. Throws InputError when joint_values has the wrong size.
  void link_poses(const Eigen::VectorXd& joint_values, std::vector<Eigen::Isometry3d>& poses) const;
  /// Incremental link_poses for a sequence of postures (the contact simulator's steps move one
  /// finger at a time, so most links keep their poses). `posed_joint_values` holds the joint
  /// values `poses` were last computed for by this function (empty, or any other size than
  /// joints() or `poses` sized other than links(): none, every link is computed). Recomputes
  /// only the links whose chain holds a joint whose value differs bitwise from the posed one,
  /// each by the same operations link_poses uses, so `poses` end bit for bit equal to
  /// link_poses(joint_values) (and no sin/cos is taken for an unchanged joint). On return
  /// `posed_joint_values` = joint_values and `moved[k]` (sized like links()) is 1 when link k
  /// was recomputed, else 0. Returns the number of links recomputed. The caller keeps the three
  /// buffers together per call (they are state, never shared: the model stays immutable).
  /// Throws InputError when joint_values has the wrong size.
  int update_link_poses(const Eigen::VectorXd& joint_values, Eigen::VectorXd& posed_joint_values,
                        std::vector<Eigen::Isometry3d>& poses,
                        std::vector<unsigned char>& moved) const;
  /// Forward kinematics for DOF values: link_poses(joint_values(dofs)).
  std::vector<Eigen::Isometry3d> link_poses_for_dofs(const Eigen::VectorXd& dofs) const;
  /// Position of fingertip `tip` in the hand frame, given link_poses().
  Eigen::Vector3d fingertip_position(const std::vector<Eigen::Isometry3d>& poses, int tip) const;

  /// A state at the given DOF values, no latches.
  HandState state_at(const Eigen::VectorXd& dofs) const;

  /// Opaque: defined in the module's sources (public only so its loader can build one).
  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace primgrasp
