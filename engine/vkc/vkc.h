#pragma once
// The virtual kinematic chain (VKC, DESIGN.md §2): robot (with its virtual
// planar base) + virtual fixed grasp joint + the object tree re-rooted at the
// grasped link, compiled into one Model.
//
// Frames: W world; R the robot's root link (world-fixed, X_W_R given in
// VkcOptions, identity by default); E the end-effector (TCP) link; H the
// grasped object link (handle); O the object link fixed to the world (its
// root unless VkcTask::fixed_link says otherwise), with original frame F and
// VKC frame O' (tree_inversion.h: X_{O' F} = X_NewOld[O]).
//
// The chain R → … → E →(grasp, fixed, origin X_EH = X_HE⁻¹)→ H → … → O'
// reaches the world-fixed link; the chain constraint (chain_constraint.h)
// asks X_WF(x) = X_WO, the object's given world placement.
//
// Cost of BuildVkc: O(size of both trees) + CompileModel; build once per
// (robot, object, grasp, object state, task joints) and share the result.
//
// State x (size 3 + n + m, Model::dof_names in this order):
//   x = [q_B (base_x, base_y, base_yaw: m, m, rad),
//        q_M (arm joints, rad or m),
//        q_O (the task's object joints in VKC convention: x_i = sign_i · q_i,
//             q_i the value in the original object, sign_i from InvertTree)].
// Every other object joint is locked at its current value (baked into a fixed
// joint); mimic object joints follow their source. m = 0 for rigid objects
// (or when no object joint is actuated): the object then rides rigidly on E.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/kinematics/kinematic_tree.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"  // ChainConstraint
#include "engine/vkc/tree_inversion.h"

namespace automoma {

/// The robot side: its tree (with the virtual planar base already inserted,
/// see kinematics/robot.h) and which joints are DoFs.
struct VkcRobot {
  KinematicTree tree;
  std::string end_effector_link;  // E, the TCP frame's link
  /// q_B, in order. May be empty for a fixed-base manipulator.
  std::vector<std::string> base_joints{"base_x", "base_y", "base_yaw"};
  /// q_M, in order. Empty: every movable, non-mimic, unlocked joint that is
  /// not a base joint, in depth-first order of the tree.
  std::vector<std::string> arm_joints;
  /// Joints held at fixed values (fingers, wheels), rad or m. Mimic joints of
  /// a locked joint are locked with it.
  std::map<std::string, double> locked_joints;
};

/// The object side of one task: placement, current state, grasp, task joints.
struct VkcTask {
  /// O, the object link fixed to the world; "" = the object's root link. When
  /// it is not the root, the object is first re-rooted there (InvertTree).
  std::string fixed_link;
  Eigen::Isometry3d X_WO =
      Eigen::Isometry3d::Identity();  // X_WO, O's world pose (its original frame)
  /// Current object joint values in the original object's convention (rad or
  /// m), by joint name. Missing joints are 0. Mimic joints follow their
  /// source (a value given for one must agree to 1e-9).
  std::map<std::string, double> object_joint_values;
  std::string grasp_link;                                  // H
  Eigen::Isometry3d X_HE = Eigen::Isometry3d::Identity();  // grasp: TCP pose in H (X_HG)
  /// Object joints that stay actuated, in the order of q_O. Must be movable,
  /// non-mimic joints; may lie on or off the grasp path.
  std::vector<std::string> task_joints;
  ChainConstraint constraint = ChainConstraint::kFixed;
};

struct VkcOptions {
  InversionOptions inversion;
  /// Prepended to every object link and joint name in the VKC tree/model
  /// (robot and object names must not collide after it).
  std::string object_prefix;
  std::string grasp_joint_name = "vkc_grasp";
  Eigen::Isometry3d X_W_robot_root = Eigen::Isometry3d::Identity();  // X_WR
};

/// Where a VKC DoF comes from.
struct VkcDof {
  enum class Part { kBase, kArm, kObject };
  Part part = Part::kArm;
  std::string joint;  // name in the robot tree, or in the ORIGINAL object tree
  double sign = 1.0;  // x_i = sign · q_original (always +1 for base and arm)
};

/// One link of the original object inside the VKC.
struct VkcObjectLink {
  std::string name;  // in the original object
  int link = -1;     // index in Vkc::model
  Eigen::Isometry3d X_NewOld =
      Eigen::Isometry3d::Identity();  // original frame in the VKC link frame
};

/// The VKC robot side of an assembled robot (kinematics/robot.h): its tree,
/// end effector, virtual base DoFs, the other model DoFs as arm joints, and
/// its locked joints.
VkcRobot MakeVkcRobot(const RobotDescription& robot);

/// A compiled VKC. Immutable after BuildVkc; share as shared_ptr<const Vkc>.
struct Vkc {
  KinematicTree tree;  // composed tree (locked joints baked), keeps all geometry
  Model model;         // compiled from `tree`, dof order = x
  /// The object re-rooted at the grasp link with O as its old root (names
  /// without prefix, nothing locked); signs and X_NewOld relative to the
  /// ORIGINAL object, also when O was not the original root.
  InvertedTree inverted_object;

  int num_base_dofs = 0;
  int num_arm_dofs = 0;
  int num_object_dofs = 0;
  std::vector<VkcDof> dofs;  // size model.num_dofs

  ChainConstraint constraint = ChainConstraint::kFixed;
  Eigen::Isometry3d X_W_robot_root = Eigen::Isometry3d::Identity();
  int end_effector_link = -1;  // E in model
  int grasp_link = -1;         // H in model
  int fixed_link = -1;         // O' in model: the object's world-fixed link
  Eigen::Isometry3d X_LF = Eigen::Isometry3d::Identity();         // F (original frame of O) in O'
  Eigen::Isometry3d X_WF_target = Eigen::Isometry3d::Identity();  // = VkcTask::X_WO
  /// Planar constraint: unit vectors a, b ⊥ c = R_WF_targetᵀ e_z (in F), b = c × a.
  Eigen::Vector3d planar_a = Eigen::Vector3d::UnitX();
  Eigen::Vector3d planar_b = Eigen::Vector3d::UnitY();

  /// Value of every movable object joint (original convention) at build time;
  /// the locked ones are baked at these values.
  std::map<std::string, double> object_joint_values;
  std::vector<VkcObjectLink> object_links;  // every link of the original object

  int num_dofs() const { return model.num_dofs; }
  /// Rows of h_chain: 6, 3 or 0.
  int num_residuals() const;
  /// Index into object_links of an original object link, or -1.
  int ObjectLinkIndex(const std::string& original_link) const;
};

/// Builds the VKC. Cost: O(size of both trees) plus CompileModel.
/// Errors (InvalidArgument unless noted), each naming the element:
///   robot: end-effector link unknown; base/arm/locked joint unknown, fixed,
///     mimic or listed twice; a movable robot joint that is neither a DoF nor
///     locked (with explicit arm_joints);
///   object: grasp link not in the object ("grasp link 'X' is not a link of
///     object 'Y'"), fixed link not in the object ("fixed link 'X' ..."); task joint unknown ("task joint 'X' is not a joint of
///     object 'Y'"), fixed, mimic or listed twice; an object joint value for an
///     unknown or fixed joint, non-finite, or inconsistent with a mimic;
///   composition: a robot/object name collision (set object_prefix);
///   and whatever CompileModel reports (missing limits, ...).
absl::StatusOr<Vkc> BuildVkc(const VkcRobot& robot, const KinematicTree& object,
                             const VkcTask& task, const VkcOptions& options = {});

/// Narrows the planar base's x and y limits (the first two base DoFs) to a
/// box given in the world frame W (a scene's bounds): the box is seen from
/// the robot root frame (vkc.X_W_robot_root, where base_x/base_y live) and
/// its x/y extent intersected with the current limits. No base (fewer than
/// two base DoFs): nothing to do. InvalidArgument when the intersection is
/// empty (the robot's limits and the scene do not overlap).
absl::Status NarrowBaseToBounds(Vkc& vkc, const Eigen::AlignedBox3d& bounds_W);

/// The three parts of a state.
struct VkcState {
  Eigen::VectorXd q_B, q_M, q_O;
};

/// Per-DoF weights and limits of the VKC from a robot description: base and
/// arm DoFs by name, object DoFs weight object_weight, velocity from the
/// object URDF (vkc.model.velocity_limit), acceleration / jerk +∞.
struct VkcDofVectors {
  Eigen::VectorXd joint_weights, velocity_limits, acceleration_limits, jerk_limits;
};
/// InvalidArgument when a base/arm DoF of the VKC is not a DoF of `robot`.
absl::StatusOr<VkcDofVectors> MakeVkcDofVectors(const Vkc& vkc, const RobotDescription& robot,
                                                double object_weight = 1.0);

/// x = [q_B, q_M, q_O] (q_O in VKC convention). InvalidArgument on size mismatch.
absl::StatusOr<Eigen::VectorXd> JoinState(const Vkc& vkc, const Eigen::VectorXd& q_B,
                                          const Eigen::VectorXd& q_M, const Eigen::VectorXd& q_O);
/// Inverse of JoinState. InvalidArgument when x.size() != vkc.num_dofs().
absl::StatusOr<VkcState> SplitState(const Vkc& vkc, const Eigen::VectorXd& x);

/// q_O (VKC convention, size num_object_dofs) from original-convention values
/// by joint name; every task joint must be present (InvalidArgument naming it).
absl::StatusOr<Eigen::VectorXd> ObjectValuesToVkc(const Vkc& vkc,
                                                  const std::map<std::string, double>& values);
/// Original-convention values of every movable object joint for q_O: task
/// joints from q_O (q = sign · x), locked joints at their locked values, mimic
/// joints from their source. InvalidArgument on size mismatch.
absl::StatusOr<std::map<std::string, double>> VkcToObjectValues(const Vkc& vkc,
                                                                const Eigen::VectorXd& q_O);

/// X_WL of original object link `object_links[i]` in its ORIGINAL frame,
/// after ForwardKinematics on `data`: X_WL' · X_NewOld. O(1).
inline Eigen::Isometry3d ObjectLinkPose(const Vkc& vkc, const Data& data, int object_link) {
  const VkcObjectLink& l = vkc.object_links[object_link];
  return data.X_WL[l.link] * l.X_NewOld;
}

}  // namespace automoma
