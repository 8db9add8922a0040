#pragma once
// Robot assembly: the paper's embodiment = a virtual planar base + a
// manipulator (DESIGN.md §2 step 1, §3 eq. 7), described by a small YAML file
// in configs/robots/ and compiled into one Model.
//
// Virtual planar base (InsertPlanarBase). New links and joints in front of
// the robot's root link B:
//   O (origin link, fixed in the planning world W)
//     --base_x   (prismatic, axis x of O)--> X link
//     --base_y   (prismatic, axis y)      --> Y link
//     --base_yaw (revolute about z, or continuous when unbounded)--> B
// all joint origins identity, so  X_OB(x, y, θ) = Trans(x, y, 0) · Rz(θ)
// and every robot link L has X_OL(q_B, q) = X_OB(q_B) · X_BL(q).
//
// Robot config file (YAML; relative paths are relative to the file):
//
//   name: summit_franka                # optional; default: the URDF's robot name
//   # Either one URDF with base and arm ...
//   urdf: summit_franka.urdf
//   # ... or a base URDF + an arm URDF joined by a fixed mount joint:
//   base_urdf: base.urdf
//   arm_urdf: panda.urdf
//   mount:                             # required with base_urdf/arm_urdf
//     parent_link: base_link           # link of the base the arm sits on
//     xyz: [0.16, 0, 0.38]             # X_PA: arm root frame A in that link (m)
//     rpy: [0, 0, 0]                   # URDF convention R = Rz(y)·Ry(p)·Rx(r) (rad)
//     joint: arm_mount_joint           # optional name of the fixed joint
//   package_roots: {pkg_name: dir}     # optional, for package:// meshes
//   missing_meshes: error              # error | warn | ignore (default error)
//   base_link: base_link               # optional check: must be the tree's root
//   end_effector_link: panda_tcp       # required (AssembleRobot of a bare URDF picks one)
//   tcp_axes: {approach: z, closing: y}  # optional: the TCP frame's approach and finger-closing
//                                      # axes (x, y, z, -x, -y, -z; perpendicular). Grasps in
//                                      # object YAML are written for z = approach, y = closing
//                                      # (configs/objects/*.yaml); a hand whose TCP approaches
//                                      # along x says {approach: x, closing: y} and the same
//                                      # object YAML serves it (RobotTcpInGrasp).
//   virtual_base:                      # optional; absent = no virtual base
//     x: [-5, 5]                       # m; optional, default unbounded
//     y: [-5, 5]                       # m; optional, default unbounded
//     yaw: continuous                  # or [lo, hi] rad; default continuous
//     velocity: [0.5, 0.5, 1.0]        # m/s, m/s, rad/s (optional)
//     acceleration: [1.0, 1.0, 2.0]    # m/s², m/s², rad/s² (optional)
//   locked_joints: {wheel_joint: 0.0}  # rad or m; mimics of locked joints follow
//   joint_weights: {base_x: 2.0, ...}  # per-DoF weight w (eq. 7), > 0, default 1
//   velocity_limits: {joint: v}        # override the URDF's, > 0
//   acceleration_limits: {joint: a}    # > 0
//   default_acceleration_limit: 10.0   # for DoFs not given otherwise
//   jerk_limits: {joint: j}            # > 0
//   default_jerk_limit: 500.0
//   retract_config: {joint: value}     # default pose; others at 0 clamped to limits
//   curobo:                            # optional cuRobo robot YAML
//     file: franka.yml                 # reads robot_cfg.kinematics.cspace
//     lock_joints: true                # also lock its kinematics.lock_joints (default true)
//   # Self-collision, for robots whose collision meshes touch by design:
//   srdf: panda.srdf                   # optional MoveIt SRDF: its <disable_collisions> pairs
//   self_collision_ignore:             # optional, cuRobo style {link: [links]} or [[a, b], ...]
//     panda_link5: [panda_hand]
//   home_pose_contacts: excuse         # excuse (default) | check: robot link pairs that touch
//                                      # in the retract pose are built into each other; excused
//                                      # with a warning naming them (validate::HomePoseContacts)
// Unknown keys are errors (typos do not pass silently). Joint-keyed maps must
// name DoFs of the assembled model (not locked, not mimic).
//
// Precedence per DoF: explicit map in this file > virtual_base block (base
// DoFs) > cuRobo cspace (joint_weights ← cspace_distance_weight,
// acceleration ← max_acceleration, jerk ← max_jerk, retract ←
// retract_config or default_joint_position) > URDF (velocity) > default_* >
// 1 for weights, 0 clamped to the limits for retract, +inf for limits (with
// a warning in RobotDescription::warnings for velocity and acceleration).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "engine/common/file_access.h"
#include "engine/kinematics/kinematic_tree.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/urdf_loader.h"

namespace automoma {

/// Names and limits of the virtual planar base (see the header comment).
struct PlanarBaseOptions {
  std::string origin_link = "base_origin";  // O, the new root (world-fixed)
  std::string x_link = "base_x_link";
  std::string y_link = "base_y_link";
  std::string x_joint = "base_x";
  std::string y_joint = "base_y";
  std::string yaw_joint = "base_yaw";
  /// Position limits (m). Unbounded by default; narrow them to the scene.
  double x_lower = -std::numeric_limits<double>::infinity();
  double x_upper = std::numeric_limits<double>::infinity();
  double y_lower = -std::numeric_limits<double>::infinity();
  double y_upper = std::numeric_limits<double>::infinity();
  /// Yaw limits (rad); nullopt = a continuous joint.
  std::optional<std::pair<double, double>> yaw_limits;
  /// Velocity limits [x (m/s), y (m/s), yaw (rad/s)]; 0 = unspecified.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

/// Inserts the virtual planar base in front of tree.root_link (which becomes
/// the child of the yaw joint); the origin link becomes the new root.
/// Errors: InvalidArgument when a new name already exists in the tree, a
/// limit is NaN or lower > upper, or the tree has no root link. O(tree size).
absl::Status InsertPlanarBase(KinematicTree& tree, const PlanarBaseOptions& options = {});

/// Adds every link and joint of `child` to `parent`, plus a fixed joint
/// `joint_name` from `parent_link` to child.root_link with origin X_PC
/// (child root frame C in the parent link P). child.warnings are appended.
/// Errors: InvalidArgument for an unknown parent_link or any link/joint name
/// present in both trees (all of them listed). O(size of both trees).
absl::Status AttachTree(KinematicTree& parent, const KinematicTree& child,
                        const std::string& parent_link, const Eigen::Isometry3d& X_PC,
                        const std::string& joint_name);

/// The `cspace` block of a cuRobo robot YAML (robot_cfg.kinematics.cspace),
/// plus the sibling kinematics.lock_joints. Vectors are indexed like
/// joint_names; max_acceleration/max_jerk given as a scalar are broadcast.
/// Empty vectors = not given.
struct CuroboCspace {
  std::vector<std::string> joint_names;
  std::vector<double> retract_config;  // retract_config, or v2's default_joint_position
  std::vector<double> null_space_weight;
  std::vector<double> cspace_distance_weight;
  std::vector<double> max_acceleration;
  std::vector<double> max_jerk;
  std::map<std::string, double> lock_joints;
};

/// Reads the cspace block, through `files` (file_access.h; null = every
/// path). Errors: NotFound (file), the resolver's PermissionDenied,
/// InvalidArgument (no cspace block, no joint_names, a list whose length
/// differs from joint_names, non-numbers; "<file>:<line>: <key>: ...").
absl::StatusOr<CuroboCspace> ReadCuroboCspace(const std::string& path,
                                              const FileResolver* files = nullptr);

struct MountConfig {
  std::string parent_link;
  Eigen::Isometry3d X_PA = Eigen::Isometry3d::Identity();  // arm root A in parent link P
  std::string joint_name = "arm_mount_joint";
};

struct VirtualBaseConfig {
  PlanarBaseOptions joints;
  /// [x (m/s²), y (m/s²), yaw (rad/s²)]; nullopt = not given.
  std::optional<Eigen::Vector3d> acceleration;
};

/// The parsed config file (all paths absolute). See the header comment.
struct RobotConfig {
  std::string source;  // the file, for messages ("" when built in code)
  std::string name;
  std::string urdf;       // single-URDF form, or
  std::string urdf_text;  // the same as text (a bare inline URDF: relative meshes unresolvable), or
  std::string base_urdf;  // base + arm form with `mount`
  std::string arm_urdf;
  std::optional<MountConfig> mount;
  UrdfLoadOptions urdf_options;
  std::string base_link;  // optional check
  std::string end_effector_link;
  std::optional<VirtualBaseConfig> virtual_base;
  std::map<std::string, double> locked_joints;
  std::map<std::string, double> joint_weights;
  std::map<std::string, double> velocity_limits;
  std::map<std::string, double> acceleration_limits;
  std::map<std::string, double> jerk_limits;
  std::map<std::string, double> retract_config;
  std::optional<double> default_acceleration_limit;
  std::optional<double> default_jerk_limit;
  std::string curobo_yaml;
  bool curobo_lock_joints = true;
  /// tcp_axes as unit vectors in the TCP frame.
  Eigen::Vector3d tcp_approach = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d tcp_closing = Eigen::Vector3d::UnitY();
  std::string srdf;  // absolute path, or ""
  std::vector<std::pair<std::string, std::string>> self_collision_ignore;
  bool excuse_home_pose_contacts = true;
};

/// An assembled robot. Per-DoF vectors have size model.num_dofs, in
/// model.dof_names order (the virtual base first: base_x, base_y, base_yaw).
struct RobotDescription {
  std::string name;
  /// The assembled tree (virtual base included) with the locked joints still
  /// movable; `model` is CompileModel(tree, {locked_joints}). Hand `tree`
  /// and `locked_joints` to the VKC builder.
  KinematicTree tree;
  Model model;
  std::map<std::string, double> locked_joints;
  std::string base_link;  // the real base (child of base_yaw), = the URDF root
  std::string end_effector_link;
  int end_effector = -1;  // index in model
  /// The robot's TCP frame T in the grasp convention's frame G (z =
  /// approach, y = closing, x = y × z): a rotation, identity for a TCP that
  /// follows the convention. A grasp X_HG (object YAML) puts T at X_HG · X_GT.
  Eigen::Isometry3d X_GraspTcp = Eigen::Isometry3d::Identity();
  bool has_virtual_base = false;
  std::vector<std::string> base_dofs;   // {"base_x", "base_y", "base_yaw"} or empty
  Eigen::VectorXd joint_weights;        // w (eq. 7)
  Eigen::VectorXd velocity_limits;      // rad/s or m/s (+inf = none)
  Eigen::VectorXd acceleration_limits;  // rad/s² or m/s² (+inf = none)
  Eigen::VectorXd jerk_limits;          // rad/s³ or m/s³ (+inf = none)
  Eigen::VectorXd retract_config;       // rad or m
  Eigen::VectorXd null_space_weights;   // cuRobo null_space_weight (1 when not given)
  /// Robot link pairs never checked for self-collision: the SRDF's
  /// <disable_collisions> and the config's self_collision_ignore, both
  /// restricted to links of the robot (unknown names become warnings).
  std::vector<std::pair<std::string, std::string>> self_collision_ignore;
  /// Also excuse the pairs that touch in the retract pose (the planner's
  /// context computes them, validate::HomePoseContacts).
  bool excuse_home_pose_contacts = true;
  /// Those pairs, once found for this robot (validate::FindHomePoseContacts
  /// at load); unset: each planning context finds them itself.
  std::optional<std::vector<std::pair<std::string, std::string>>> home_pose_contacts;
  std::vector<std::string> warnings;  // loader warnings + assembly notes
};

/// Parses robot-config YAML text; relative paths against `base_dir`. Opens
/// no file. Errors: InvalidArgument "<source>:<line>: <key>: <problem>".
absl::StatusOr<RobotConfig> ParseRobotConfig(const std::string& yaml_text,
                                             const std::string& base_dir,
                                             const std::string& source = "<string>");

/// Reads a robot config file through `files` (file_access.h; null = every
/// path) and sets urdf_options.files = files, so AssembleRobot opens every
/// file the config names (URDFs and their meshes, SRDF, cuRobo YAML, package
/// roots) through the same resolver. Errors: NotFound, InvalidArgument, the
/// resolver's PermissionDenied.
absl::StatusOr<RobotConfig> ReadRobotConfigFile(const std::string& path,
                                                const FileResolver* files = nullptr);

/// The robot's TCP pose in the grasped link H for a grasp written in the
/// project's convention (object YAML X_HG = X_HG): X_HG · X_GT.
inline Eigen::Isometry3d RobotTcpInGrasp(const RobotDescription& robot,
                                         const Eigen::Isometry3d& X_HG) {
  return X_HG * robot.X_GraspTcp;
}

/// Whether LoadRobot was handed a bare URDF rather than a robot config: a
/// path ending in ".urdf", or text whose first non-blank character is '<'.
bool IsBareUrdf(const std::string& path_or_text);

/// The config of a bare URDF, with every default: no virtual base (a
/// fixed-base arm at the world origin), no locked joints (mimic joints
/// follow their source), weights 1, limits from the URDF, retract 0 clamped
/// into the limits, and the end effector chosen by AssembleRobot (the link
/// behind the most movable joints, with a warning naming it).
RobotConfig BareUrdfRobotConfig(const std::string& path_or_text);

/// Loads the URDF(s), composes them, inserts the virtual base, reads the
/// cuRobo cspace, applies the precedence above and compiles the Model. Every
/// file is opened through config.urdf_options.files (null = every path); the
/// package_roots folders must pass it too.
/// Errors: those of the loader and CompileModel, the resolver's
/// PermissionDenied, and InvalidArgument for an unknown end-effector link, a
/// map key that is not a DoF, a non-positive weight or limit, a retract
/// value outside the limits.
absl::StatusOr<RobotDescription> AssembleRobot(const RobotConfig& config);

/// ReadRobotConfigFile + AssembleRobot, every file through `files`.
absl::StatusOr<RobotDescription> LoadRobotConfig(const std::string& path,
                                                 const FileResolver* files = nullptr);

}  // namespace automoma
