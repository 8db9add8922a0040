#include "engine/vkc/vkc_task.h"

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/model.h"

namespace automoma {

ChainConstraint ToChainConstraint(const ObjectDescription& object) {
  return object.is_rigid() ? ChainConstraint::kFree : object.constraint;
}

absl::StatusOr<Eigen::Isometry3d> ObjectFixedLinkPose(
    const ObjectDescription& object, const Eigen::Isometry3d& X_W_root,
    const std::map<std::string, double>& joint_values) {
  if (object.is_rigid() || object.fixed_link == object.tree.root_link) return X_W_root;
  AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(object.tree));
  Eigen::VectorXd q = NeutralConfiguration(model);
  for (const auto& [joint, value] : joint_values) {
    const int i = model.DofIndex(joint);
    if (i >= 0) q[i] = value;
  }
  Data data(model);
  ForwardKinematics(model, data, q, X_W_root);
  const int fixed = model.LinkIndex(object.fixed_link);
  if (fixed < 0) {
    return absl::InternalError(
        absl::StrCat("object '", object.name, "' has no link '", object.fixed_link, "'"));
  }
  return data.X_WL[fixed];
}

absl::StatusOr<VkcTask> MakeVkcTask(const RobotDescription& robot, const ObjectDescription& object,
                                    const Grasp& grasp, const VkcTaskSpec& spec) {
  if (!spec.X_W_root.matrix().allFinite()) {
    return absl::InvalidArgumentError(
        absl::StrCat("object '", object.name, "': the placement is not finite"));
  }
  VkcTask task;
  task.fixed_link = object.fixed_link;
  task.object_joint_values = object.default_joint_values;
  for (const auto& [name, value] : spec.joint_values) {
    if (!object.default_joint_values.contains(name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("'", name, "' is not an actuated joint of object '", object.name, "'"));
    }
    task.object_joint_values[name] = value;
  }
  AUTOMOMA_ASSIGN_OR_RETURN(task.X_WO,
                            ObjectFixedLinkPose(object, spec.X_W_root, task.object_joint_values));
  task.grasp_link = grasp.link.empty() ? object.handle_link : grasp.link;
  task.X_HE = RobotTcpInGrasp(robot, grasp.X_HG);
  task.task_joints = spec.task_joints.empty() ? object.task_joints : spec.task_joints;
  task.constraint = object.is_rigid() ? ChainConstraint::kFree
                                      : spec.constraint.value_or(ToChainConstraint(object));
  return task;
}

}  // namespace automoma
