#pragma once
// Wire (proto) ↔ domain (Eigen, engine structs) conversions, with the input
// checks every handler needs: finite numbers, unit quaternions, complete and
// unique joint names. Errors are INVALID_ARGUMENT naming the field.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "automoma/v1/planner.pb.h"
#include "server/server_core.h"

namespace automoma::server {

/// Pose → X. An absent orientation is the identity; a present one must have
/// norm in [0.9, 1.1] and is normalised. `field` names the field in errors.
absl::StatusOr<Eigen::Isometry3d> PoseFromWire(const v1::Pose& pose, const std::string& field);
void PoseToWire(const Eigen::Isometry3d& X, v1::Pose* pose);

/// A named joint vector → a state in `dof_names` order. Every DoF must be
/// named exactly once, and nothing else.
absl::StatusOr<Eigen::VectorXd> StateFromWire(const v1::JointVector& joints,
                                              const std::vector<std::string>& dof_names,
                                              const std::string& field);
void StateToWire(const Eigen::VectorXd& x, const std::vector<std::string>& dof_names,
                 v1::JointVector* joints);

/// A partial named joint vector (object states): names unique, values finite.
absl::StatusOr<std::map<std::string, double>> JointMapFromWire(const v1::JointVector& joints,
                                                               const std::string& field);

/// goals[index] of a SolveIk request on `model` → an engine goal (its
/// stream_index = index). INVALID_ARGUMENT, naming the field, for: no target,
/// a frame that is not a link, a parent frame other than world, a non-finite
/// or non-unit pose, a mask that is not 6 values of 0/1 (or has exactly one
/// rotation flag), an object_state goal on a robot model or outside the
/// object's limits, seeds that do not name every DoF.
absl::StatusOr<IkGoal> IkGoalFromWire(const v1::IkGoal& goal, const ModelHandle& model, int index);
/// IkOptions with the wire's defaults (0 = default) and the robot's joint
/// weights; INVALID_ARGUMENT for non-positive / non-finite tolerances or
/// budgets and counts beyond the server's limits. check_collision and
/// scene_id are not engine options: the handler puts them on the IkCall.
absl::StatusOr<IkOptions> IkOptionsFromWire(const v1::IkOptions& options, const ModelHandle& model);
v1::ItemStatus IkOutcomeToWire(IkOutcome outcome);
void IkResultToWire(const IkResult& result, const std::vector<std::string>& dof_names,
                    v1::IkResult* out);

/// Validation thresholds: 0 = default (strict: 1 mm / 0.01 rad, else
/// 0.01 m / 0.05 rad); negative or non-finite values are INVALID_ARGUMENT.
absl::StatusOr<validate::ValidationOptions> ValidationOptionsFromWire(
    const v1::ValidationOptions& options, const std::string& field);
/// A trajectory → X (n × T, column t = x_t, in `dof_names` order) and dt.
/// INVALID_ARGUMENT (naming the field): names not exactly the model's DoFs,
/// positions not num_waypoints × names, non-finite values, dt ≤ 0.
absl::StatusOr<std::pair<Eigen::MatrixXd, double>> TrajectoryFromWire(
    const v1::Trajectory& trajectory, const std::vector<std::string>& dof_names,
    const std::string& field);
void TrajectoryToWire(const Eigen::MatrixXd& X, double dt,
                      const std::vector<std::string>& dof_names, v1::Trajectory* out);
v1::ItemStatus ViolationToWire(validate::ViolationKind kind);
void ValidationReportToWire(const validate::ValidationReport& report, v1::ValidationReport* out);

/// items[index] of a Plan request on `vkc` → an engine item. INVALID_ARGUMENT
/// for a missing start or goal, bad joint vectors, object values outside the
/// limits; UNIMPLEMENTED for goal_object_pose (relocation).
absl::StatusOr<tasks::PlanItem> PlanItemFromWire(const v1::PlanItem& item, const Vkc& vkc,
                                                 int index);
/// Plan options with the wire's defaults; INVALID_ARGUMENT for bad values.
absl::StatusOr<tasks::PlanOptions> PlanOptionsFromWire(const v1::PlanOptions& options);
/// The geometric-seed options of PlanOptions (disable_geometric_seeds,
/// geometric_time_budget_s: 0 = 1 s, else positive, finite and at most
/// automoma::limits::kMaxGeometricTimeBudgetS); INVALID_ARGUMENT otherwise.
absl::StatusOr<tasks::RobotMotionOptions> MotionOptionsFromWire(const v1::PlanOptions& options);
/// items[index] of a PlanMotion request for `robot` (states named by its
/// DoFs; `num_waypoints` = the options' T) → an engine item. INVALID_ARGUMENT
/// naming the item and field for: a missing start or goal, a goal with no
/// target, joint vectors that do not name every DoF once or hold NaN, a
/// link that is not the robot's, a parent frame other than world, a
/// non-unit pose, an axis mask that is not 6 values of 0/1 (or constrains
/// one rotation axis, or nothing), a mask on a non-pose goal, a grasp goal
/// without an object id or with a bad pre-grasp distance, a warm start of
/// the wrong shape or on a grasp goal. The object of a grasp goal is
/// checked by ServerCore::SubmitPlanMotion (it needs the cache).
absl::StatusOr<MotionCallItem> MotionItemFromWire(const v1::MotionItem& item,
                                                  const RobotDescription& robot, int num_waypoints,
                                                  int index);
v1::PlanSource PlanSourceToWire(tasks::PlanSource source);
v1::ItemStatus PlanStatusToWire(tasks::PlanStatus status);
void PlanResultToWire(const tasks::PlanResult& result, const std::vector<std::string>& dof_names,
                      v1::PlanResult* out);

absl::StatusOr<AssetRequest> AssetFromWire(const v1::AssetSource& source, const std::string& field);

}  // namespace automoma::server
