#pragma once
// The compiled, immutable kinematic Model and its per-thread Data workspace
// (Pinocchio's split), plus the free-function algorithms over them.
//
// State vector q (size model.num_dofs): one entry per actuated joint, in
// model.dof_names order. Mimic joints follow q via multiplier/offset; locked
// joints are baked into fixed transforms at compile time.
//
// Link i (0 = root, topological order: parent[i] < i) has world pose
//   X_WL[i] = X_WL[parent[i]] * X_PJ[i] * M(axis[i], joint_value_i(q)).
// Jacobians are geometric, expressed in world: rows 0..2 linear velocity of
// the point, rows 3..5 angular velocity, so that [v; ω] = J * qdot.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/kinematics/kinematic_tree.h"

namespace automoma {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct Model {
  std::string name;
  int num_links = 0;
  int num_dofs = 0;

  // Per link (size num_links).
  std::vector<std::string> link_names;
  std::vector<std::string> joint_names;  // joint connecting the link to its parent ("" for root)
  std::vector<int> parent;               // -1 for the root
  std::vector<JointType> joint_type;     // kFixed for the root and for locked joints
  std::vector<Eigen::Isometry3d> X_PJ;   // fixed part of the joint transform
  std::vector<Eigen::Vector3d> axis;     // unit, in J
  std::vector<int> dof_of_link;          // index into q, -1 for fixed
  std::vector<double> dof_multiplier;    // joint value = multiplier * q[dof] + offset
  std::vector<double> dof_offset;

  // Per DoF (size num_dofs).
  std::vector<std::string> dof_names;
  Eigen::VectorXd lower;           // rad or m; -inf for continuous
  Eigen::VectorXd upper;           // rad or m; +inf for continuous
  Eigen::VectorXd velocity_limit;  // rad/s or m/s; +inf when unspecified
  std::vector<JointType> dof_type;

  /// Index of a link / DoF by name, or -1.
  int LinkIndex(std::string_view link_name) const;
  int DofIndex(std::string_view dof_name) const;
};

struct CompileOptions {
  /// Joints held at a fixed value (name → rad or m); they become fixed joints.
  std::map<std::string, double> locked_joints;
  /// Optional explicit DoF order; every actuated, unlocked, non-mimic joint
  /// must appear exactly once. Empty = depth-first order of the tree.
  std::vector<std::string> dof_order;
};

/// Compiles a tree. Errors: unknown locked joint or dof_order entry, mimic of
/// an unknown or locked-inconsistent joint, missing limits, non-finite values.
absl::StatusOr<Model> CompileModel(const KinematicTree& tree, const CompileOptions& options = {});

/// Per-query workspace; one per thread. Sized once from the Model.
struct Data {
  explicit Data(const Model& model);
  std::vector<Eigen::Isometry3d> X_WL;  // world pose of every link after ForwardKinematics
  Eigen::VectorXd joint_value;          // per link, the value of its joint (0 for fixed)
};

/// Fills data.X_WL for every link. q: size model.num_dofs (checked by assert).
/// X_WB: pose of the root link in world. O(num_links); no allocation.
void ForwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());

/// Geometric Jacobian (6 × num_dofs, world frame) of point Q fixed on `link`,
/// given by p_LQ in the link frame. Needs ForwardKinematics(q) first. Columns of
/// DoFs not on the link's path are zero; mimic joints add multiplier × column.
/// O(depth); no allocation (J is resized by the caller).
void PointJacobian(const Model& model, const Data& data, int link, const Eigen::Vector3d& p_LQ,
                   Eigen::Ref<Matrix6Xd> J);

/// Batch FK: Q is num_dofs × N (one configuration per column); writes the
/// world pose of `link` for each column into X_WL_out (size N). Threads over
/// columns when num_threads > 1; results do not depend on the thread count.
void ForwardKinematicsBatch(const Model& model, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            int link, std::vector<Eigen::Isometry3d>& X_WL_out,
                            int num_threads = 1);

// ---------------------------------------------------------------------------
// Additions beyond the original contract (nothing above was renamed).

/// q with every DoF at 0 clamped into [lower, upper]. O(num_dofs).
Eigen::VectorXd NeutralConfiguration(const Model& model);

/// Frame in which LinkJacobian expresses [v; ω].
enum class JacobianFrame {
  kWorld,  // v = velocity of the link origin Lo in W, ω in W (= PointJacobian at p_LQ = 0)
  kLocal,  // both blocks expressed in L: [R_WL^T v; R_WL^T ω] (Pinocchio's LOCAL)
};

/// Jacobian (6 × num_dofs) of link frame L's origin in the given frame.
/// Needs ForwardKinematics(q) first. O(depth); no allocation.
void LinkJacobian(const Model& model, const Data& data, int link, JacobianFrame frame,
                  Eigen::Ref<Matrix6Xd> J);

/// Batch FK + PointJacobian of point Q (p_LQ on `link`): for column k of Q
/// (num_dofs × N), X_WL_out[k] is the world pose of `link` and
/// J_out.middleCols(k * num_dofs, num_dofs) its 6 × num_dofs world Jacobian
/// at Q. X_WL_out and J_out (6 × N·num_dofs) are resized here, once.
/// Threads over columns; results do not depend on num_threads.
/// O(N · num_links).
void ForwardKinematicsJacobianBatch(const Model& model, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    int link, const Eigen::Vector3d& p_LQ,
                                    std::vector<Eigen::Isometry3d>& X_WL_out,
                                    Eigen::MatrixXd& J_out, int num_threads = 1);

}  // namespace automoma
