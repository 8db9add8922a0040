#pragma once
// The VKC of a robot holding a loaded object by one of its grasps, built
// the way the server, the dataset pipeline and the CLI build it: the
// engine's MakeVkcTask (engine/vkc/vkc_task.h: the object's fixed link
// placed from its URDF root, its default joint values, the grasp link
// and the robot's TCP in the grasp, its task joints and its declared chain
// constraint, each overridable by the VkcTaskSpec), then BuildVkc. Tests
// that need the VkcTask itself call MakeVkcTask directly. Synthetic trees
// (no ObjectDescription, e.g. tests/vkc's MakeTestCabinet) take
// SyntheticVkcTask.

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/vkc.h"
#include "engine/vkc/vkc_task.h"

namespace automoma::testing {

/// BuildVkc(MakeVkcRobot(robot), object.tree, MakeVkcTask(robot, object,
/// grasp, spec), options). Errors: MakeVkcTask's and BuildVkc's.
inline absl::StatusOr<Vkc> BuildObjectVkc(const RobotDescription& robot,
                                          const ObjectDescription& object, const Grasp& grasp,
                                          const VkcTaskSpec& spec = {},
                                          const VkcOptions& options = {}) {
  AUTOMOMA_ASSIGN_OR_RETURN(const VkcTask task, MakeVkcTask(robot, object, grasp, spec));
  return BuildVkc(MakeVkcRobot(robot), object.tree, task, options);
}

/// The VkcTask of a synthetic object tree: the grasp link H and the task
/// joints, optionally the joint values, X_WO, X_HE and the constraint; the
/// object fixed at its root.
inline VkcTask SyntheticVkcTask(std::string grasp_link, std::vector<std::string> task_joints,
                                std::map<std::string, double> object_joint_values = {},
                                const Eigen::Isometry3d& X_WO = Eigen::Isometry3d::Identity(),
                                const Eigen::Isometry3d& X_HE = Eigen::Isometry3d::Identity(),
                                ChainConstraint constraint = ChainConstraint::kFixed) {
  VkcTask task;
  task.X_WO = X_WO;
  task.object_joint_values = std::move(object_joint_values);
  task.grasp_link = std::move(grasp_link);
  task.X_HE = X_HE;
  task.task_joints = std::move(task_joints);
  task.constraint = constraint;
  return task;
}

}  // namespace automoma::testing
