#pragma once
// The VKC task of a robot holding a loaded object by one of its grasps: the
// one place that turns (object description, grasp, placement, state) into
// the VkcTask that BuildVkc takes, for the server, the dataset pipeline, the
// scene generator's reach check and the CLI alike.
//
// Frames: the object is placed by X_W_root, the pose of its URDF root in W.
// The VKC fixes the object's fixed_link O (its root for a rigid object), so
// X_WO = X_W_root · X_root,O(q) with q the task's object joint values (FK of
// the object tree; identity when O is the root). The grasp's TCP in the
// grasped link H is the robot's TCP for the grasp frame G written in the
// object YAML: X_HT = X_HG · X_GT (RobotTcpInGrasp).

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/vkc.h"

namespace automoma {

/// The chain constraint an object declares (object_config.h); a rigid
/// object (no fixed link) is always carried, kFree.
ChainConstraint ToChainConstraint(const ObjectDescription& object);

struct VkcTaskSpec {
  Eigen::Isometry3d X_W_root = Eigen::Isometry3d::Identity();  // the object's URDF root in W
  /// Object joint values (original convention, by joint name) over the
  /// object's defaults. Names must be actuated joints of the object.
  std::map<std::string, double> joint_values;
  /// Empty: the object's task joints.
  std::vector<std::string> task_joints;
  /// Unset: the object's declared constraint (ToChainConstraint). A rigid
  /// object is kFree whatever is asked.
  std::optional<ChainConstraint> constraint;
};

/// The VkcTask of `robot` holding `object` by `grasp` (an empty grasp link
/// means the object's handle link). Errors: InvalidArgument for a joint
/// value on a name that is not an actuated joint of the object or a
/// non-finite placement (BuildVkc checks the rest).
absl::StatusOr<VkcTask> MakeVkcTask(const RobotDescription& robot, const ObjectDescription& object,
                                    const Grasp& grasp, const VkcTaskSpec& spec);

/// X_WO: the pose in W of the object's fixed link (its root for a rigid
/// object) with its root at X_W_root and its joints at `joint_values`
/// (missing joints at their neutral values).
absl::StatusOr<Eigen::Isometry3d> ObjectFixedLinkPose(
    const ObjectDescription& object, const Eigen::Isometry3d& X_W_root,
    const std::map<std::string, double>& joint_values);

}  // namespace automoma
