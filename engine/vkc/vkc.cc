#include "engine/vkc/vkc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/vkc/tree_util_internal.h"

namespace automoma {
namespace {

using vkc_internal::IsMovable;

const JointDescription* Joint(const KinematicTree& tree, const vkc_internal::TreeIndex& index,
                              const std::string& name) {
  auto it = index.joint.find(name);
  return it == index.joint.end() ? nullptr : &tree.joints[it->second];
}

// Checks that `name` is a movable, non-mimic joint of the robot, listed once.
absl::Status CheckRobotDof(const VkcRobot& robot, const vkc_internal::TreeIndex& index,
                           const std::string& name, const char* role,
                           std::unordered_set<std::string>& seen) {
  const JointDescription* joint = Joint(robot.tree, index, name);
  if (joint == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat(role, " joint '", name, "' is not a joint of robot '", robot.tree.name, "'"));
  }
  if (!IsMovable(joint->type)) {
    return absl::InvalidArgumentError(absl::StrCat(role, " joint '", name, "' of robot '",
                                                   robot.tree.name, "' is a fixed joint"));
  }
  if (joint->mimic.has_value()) {
    return absl::InvalidArgumentError(absl::StrCat(role, " joint '", name, "' of robot '",
                                                   robot.tree.name, "' is a mimic of '",
                                                   joint->mimic->joint, "'"));
  }
  if (robot.locked_joints.contains(name)) {
    return absl::InvalidArgumentError(
        absl::StrCat(role, " joint '", name, "' of robot '", robot.tree.name, "' is also locked"));
  }
  if (!seen.insert(name).second) {
    return absl::InvalidArgumentError(absl::StrCat("joint '", name, "' of robot '", robot.tree.name,
                                                   "' is listed twice as a DoF"));
  }
  return absl::OkStatus();
}

// Original-convention value of every movable object joint: given, or 0, and
// mimic joints from their source.
absl::StatusOr<std::map<std::string, double>> ObjectValues(
    const KinematicTree& object, const vkc_internal::TreeIndex& index,
    const std::map<std::string, double>& given) {
  for (const auto& [name, value] : given) {
    const JointDescription* joint = Joint(object, index, name);
    if (joint == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("object joint value for '", name,
                                                     "', which is not a joint of object '",
                                                     object.name, "'"));
    }
    if (!IsMovable(joint->type)) {
      return absl::InvalidArgumentError(absl::StrCat("object joint value for '", name,
                                                     "' of object '", object.name,
                                                     "', which is a fixed joint"));
    }
    if (!std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "object joint value for '", name, "' of object '", object.name, "' is not finite"));
    }
  }
  std::map<std::string, double> values;
  for (const JointDescription& joint : object.joints) {
    if (!IsMovable(joint.type) || joint.mimic.has_value()) continue;
    auto it = given.find(joint.name);
    values[joint.name] = it == given.end() ? 0.0 : it->second;
  }
  for (const JointDescription& joint : object.joints) {
    if (!IsMovable(joint.type) || !joint.mimic.has_value()) continue;
    auto source = values.find(joint.mimic->joint);
    if (source == values.end()) {
      return absl::InvalidArgumentError(absl::StrCat("object '", object.name, "': mimic joint '",
                                                     joint.name, "' follows '", joint.mimic->joint,
                                                     "', which is not a movable non-mimic joint"));
    }
    const double value = joint.mimic->multiplier * source->second + joint.mimic->offset;
    if (auto it = given.find(joint.name);
        it != given.end() && std::abs(it->second - value) > 1e-9) {
      return absl::InvalidArgumentError(absl::StrCat(
          "object joint value ", it->second, " for mimic joint '", joint.name, "' of object '",
          object.name, "' disagrees with its source '", joint.mimic->joint, "' (", value, ")"));
    }
    values[joint.name] = value;
  }
  return values;
}

void Prefix(KinematicTree& tree, const std::string& prefix) {
  if (prefix.empty()) return;
  tree.root_link = prefix + tree.root_link;
  for (LinkDescription& link : tree.links) link.name = prefix + link.name;
  for (JointDescription& joint : tree.joints) {
    joint.name = prefix + joint.name;
    joint.parent_link = prefix + joint.parent_link;
    joint.child_link = prefix + joint.child_link;
    if (joint.mimic.has_value()) joint.mimic->joint = prefix + joint.mimic->joint;
  }
}

}  // namespace

VkcRobot MakeVkcRobot(const RobotDescription& robot) {
  VkcRobot out;
  out.tree = robot.tree;
  out.end_effector_link = robot.end_effector_link;
  out.base_joints = robot.base_dofs;
  out.arm_joints.clear();
  for (const std::string& dof : robot.model.dof_names) {
    if (std::find(robot.base_dofs.begin(), robot.base_dofs.end(), dof) == robot.base_dofs.end()) {
      out.arm_joints.push_back(dof);
    }
  }
  out.locked_joints = robot.locked_joints;
  return out;
}

int Vkc::num_residuals() const {
  switch (constraint) {
    case ChainConstraint::kFixed:
      return 6;
    case ChainConstraint::kPlanar:
      return 3;
    case ChainConstraint::kFree:
      return 0;
  }
  return 0;
}

int Vkc::ObjectLinkIndex(const std::string& original_link) const {
  for (int i = 0; i < static_cast<int>(object_links.size()); ++i) {
    if (object_links[i].name == original_link) return i;
  }
  return -1;
}

namespace {

// The robot side: its arm DoFs (given, or every movable, unlocked joint in
// depth-first order) and its tree with the locked joints baked in.
struct RobotSide {
  std::vector<std::string> arm_joints;
  KinematicTree tree;
};

absl::StatusOr<RobotSide> PrepareRobot(const VkcRobot& robot) {
  AUTOMOMA_ASSIGN_OR_RETURN(const vkc_internal::TreeIndex robot_index,
                            vkc_internal::IndexTree(robot.tree));
  if (!robot_index.link.contains(robot.end_effector_link)) {
    return absl::InvalidArgumentError(absl::StrCat("end-effector link '", robot.end_effector_link,
                                                   "' is not a link of robot '", robot.tree.name,
                                                   "'"));
  }
  std::unordered_set<std::string> seen;
  for (const std::string& name : robot.base_joints) {
    AUTOMOMA_RETURN_IF_ERROR(CheckRobotDof(robot, robot_index, name, "base", seen));
  }
  RobotSide side;
  side.arm_joints = robot.arm_joints;
  if (side.arm_joints.empty()) {
    std::vector<int> joint_order, link_order;
    vkc_internal::DepthFirstOrder(robot.tree, robot_index, &joint_order, &link_order);
    for (int j : joint_order) {
      const JointDescription& joint = robot.tree.joints[j];
      if (IsMovable(joint.type) && !joint.mimic.has_value() &&
          !robot.locked_joints.contains(joint.name) && !seen.contains(joint.name)) {
        side.arm_joints.push_back(joint.name);
      }
    }
  }
  for (const std::string& name : side.arm_joints) {
    AUTOMOMA_RETURN_IF_ERROR(CheckRobotDof(robot, robot_index, name, "arm", seen));
  }
  side.tree = robot.tree;
  AUTOMOMA_RETURN_IF_ERROR(vkc_internal::BakeLockedJoints(
      side.tree, {robot.locked_joints.begin(), robot.locked_joints.end()}, "robot"));
  for (const JointDescription& joint : side.tree.joints) {
    if (IsMovable(joint.type) && !joint.mimic.has_value() && !seen.contains(joint.name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("joint '", joint.name, "' of robot '", robot.tree.name,
                       "' is movable but neither a base/arm DoF nor locked"));
    }
  }
  return side;
}

// Task joints must be distinct, movable, non-mimic joints of the object.
absl::StatusOr<std::unordered_set<std::string>> CheckTaskJoints(
    const KinematicTree& object, const vkc_internal::TreeIndex& object_index, const VkcTask& task) {
  std::unordered_set<std::string> task_set;
  for (const std::string& name : task.task_joints) {
    const JointDescription* joint = Joint(object, object_index, name);
    if (joint == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("task joint '", name, "' is not a joint of object '", object.name, "'"));
    }
    if (!IsMovable(joint->type)) {
      return absl::InvalidArgumentError(
          absl::StrCat("task joint '", name, "' of object '", object.name, "' is a fixed joint"));
    }
    if (joint->mimic.has_value()) {
      return absl::InvalidArgumentError(
          absl::StrCat("task joint '", name, "' of object '", object.name, "' is a mimic of '",
                       joint->mimic->joint, "'; name '", joint->mimic->joint, "' instead"));
    }
    if (!task_set.insert(name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("task joint '", name, "' of object '", object.name, "' is listed twice"));
    }
  }
  return task_set;
}

// The object side: re-rooted at the world-fixed link if needed, inverted at
// the grasp link, the non-task joints locked at their values, names prefixed.
struct ObjectSide {
  std::string fixed_link;
  InvertedTree inverted;
  KinematicTree tree;
  std::map<std::string, double> values;  // every actuated joint, original convention
};

absl::StatusOr<ObjectSide> PrepareObject(const KinematicTree& object, const VkcTask& task,
                                         const VkcOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(const vkc_internal::TreeIndex object_index,
                            vkc_internal::IndexTree(object));
  if (!object_index.link.contains(task.grasp_link)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "grasp link '", task.grasp_link, "' is not a link of object '", object.name, "'"));
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const std::unordered_set<std::string> task_set,
                            CheckTaskJoints(object, object_index, task));
  ObjectSide side;
  AUTOMOMA_ASSIGN_OR_RETURN(side.values,
                            ObjectValues(object, object_index, task.object_joint_values));
  if (!task.X_WO.matrix().allFinite() || !task.X_HE.matrix().allFinite()) {
    return absl::InvalidArgumentError("object placement or grasp pose is not finite");
  }
  side.fixed_link = task.fixed_link.empty() ? object.root_link : task.fixed_link;
  if (!object_index.link.contains(side.fixed_link)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "fixed link '", side.fixed_link, "' is not a link of object '", object.name, "'"));
  }
  AUTOMOMA_ASSIGN_OR_RETURN(side.inverted, InvertTree(object, side.fixed_link, options.inversion));
  if (task.grasp_link != side.fixed_link) {
    AUTOMOMA_ASSIGN_OR_RETURN(InvertedTree second,
                              InvertTree(side.inverted.tree, task.grasp_link, options.inversion));
    for (auto& [name, sign] : second.joint_sign) sign *= side.inverted.joint_sign.at(name);
    for (auto& [name, X] : second.X_NewOld) X = X * side.inverted.X_NewOld.at(name);
    side.inverted = std::move(second);
  } else {
    side.inverted.old_root_link = side.fixed_link;  // grasping the world-fixed link itself
    side.inverted.path_joints.clear();
  }
  side.tree = side.inverted.tree;
  std::unordered_map<std::string, double> object_locks;
  for (const JointDescription& joint : object.joints) {
    if (!IsMovable(joint.type) || joint.mimic.has_value() || task_set.contains(joint.name))
      continue;
    object_locks[joint.name] = side.inverted.Sign(joint.name) * side.values.at(joint.name);
  }
  AUTOMOMA_RETURN_IF_ERROR(vkc_internal::BakeLockedJoints(side.tree, object_locks, "object"));
  Prefix(side.tree, options.object_prefix);
  return side;
}

// The VKC tree: robot, the fixed grasp joint E → H (X_EH = X_HE⁻¹), object.
// Robot and object names must not collide.
absl::StatusOr<KinematicTree> ComposeTree(const VkcRobot& robot, const KinematicTree& robot_tree,
                                          const KinematicTree& object, KinematicTree object_tree,
                                          const VkcTask& task, const VkcOptions& options) {
  KinematicTree tree;
  tree.name = absl::StrCat(robot.tree.name, "+", object.name);
  tree.root_link = robot_tree.root_link;
  tree.warnings = robot_tree.warnings;
  for (const std::string& w : object_tree.warnings) tree.warnings.push_back(w);
  std::set<std::string> names;
  for (const LinkDescription& link : robot_tree.links) names.insert("link:" + link.name);
  for (const JointDescription& joint : robot_tree.joints) names.insert("joint:" + joint.name);
  names.insert("joint:" + options.grasp_joint_name);
  for (const LinkDescription& link : object_tree.links) {
    if (!names.insert("link:" + link.name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("link name '", link.name, "' is used by both robot '", robot.tree.name,
                       "' and object '", object.name, "'; set VkcOptions::object_prefix"));
    }
  }
  for (const JointDescription& joint : object_tree.joints) {
    if (!names.insert("joint:" + joint.name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("joint name '", joint.name, "' is used by both robot '", robot.tree.name,
                       "' and object '", object.name,
                       "' (or is the grasp joint); set VkcOptions::object_prefix"));
    }
  }
  tree.links = robot_tree.links;
  tree.joints = robot_tree.joints;
  JointDescription grasp;
  grasp.name = options.grasp_joint_name;
  grasp.type = JointType::kFixed;
  grasp.parent_link = robot.end_effector_link;
  grasp.child_link = object_tree.root_link;
  grasp.X_PJ = task.X_HE.inverse();  // X_EH
  tree.joints.push_back(grasp);
  for (LinkDescription& link : object_tree.links) tree.links.push_back(std::move(link));
  for (JointDescription& joint : object_tree.joints) tree.joints.push_back(std::move(joint));
  return tree;
}

// The chain's frames and sizes once the model is compiled (vkc.h).
absl::Status FillChain(const VkcRobot& robot, const KinematicTree& object, const VkcTask& task,
                       const VkcOptions& options, int num_arm_dofs, ObjectSide& side, Vkc& vkc) {
  vkc.num_base_dofs = static_cast<int>(robot.base_joints.size());
  vkc.num_arm_dofs = num_arm_dofs;
  vkc.num_object_dofs = static_cast<int>(task.task_joints.size());
  vkc.constraint = task.constraint;
  vkc.X_W_robot_root = options.X_W_robot_root;
  vkc.end_effector_link = vkc.model.LinkIndex(robot.end_effector_link);
  vkc.grasp_link = vkc.model.LinkIndex(options.object_prefix + task.grasp_link);
  vkc.fixed_link = vkc.model.LinkIndex(options.object_prefix + side.fixed_link);
  vkc.X_LF = side.inverted.X_NewOld.at(side.fixed_link);
  vkc.X_WF_target = task.X_WO;
  const Eigen::Vector3d c = task.X_WO.linear().transpose() * Eigen::Vector3d::UnitZ();
  Eigen::Vector3d a = Eigen::Vector3d::UnitX() - c.x() * c;
  if (a.norm() < 0.1) a = Eigen::Vector3d::UnitY() - c.y() * c;
  vkc.planar_a = a.normalized();
  vkc.planar_b = c.cross(vkc.planar_a);
  vkc.object_joint_values = std::move(side.values);
  for (const LinkDescription& link : object.links) {
    vkc.object_links.push_back({link.name, vkc.model.LinkIndex(options.object_prefix + link.name),
                                side.inverted.X_NewOld.at(link.name)});
    if (vkc.object_links.back().link < 0) {
      return absl::InternalError(absl::StrCat("VKC '", vkc.tree.name, "': object link '", link.name,
                                              "' missing from the compiled model"));
    }
  }
  if (vkc.end_effector_link < 0 || vkc.grasp_link < 0 || vkc.fixed_link < 0) {
    return absl::InternalError(
        absl::StrCat("VKC '", vkc.tree.name, "': chain links missing from the model"));
  }
  vkc.inverted_object = std::move(side.inverted);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Vkc> BuildVkc(const VkcRobot& robot, const KinematicTree& object,
                             const VkcTask& task, const VkcOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(RobotSide robot_side, PrepareRobot(robot));
  AUTOMOMA_ASSIGN_OR_RETURN(ObjectSide object_side, PrepareObject(object, task, options));
  Vkc vkc;
  AUTOMOMA_ASSIGN_OR_RETURN(
      vkc.tree, ComposeTree(robot, robot_side.tree, object, object_side.tree, task, options));
  // DoF order x = (q_B, q_M, q_O).
  CompileOptions compile;
  for (const std::string& name : robot.base_joints) {
    compile.dof_order.push_back(name);
    vkc.dofs.push_back({VkcDof::Part::kBase, name, 1.0});
  }
  for (const std::string& name : robot_side.arm_joints) {
    compile.dof_order.push_back(name);
    vkc.dofs.push_back({VkcDof::Part::kArm, name, 1.0});
  }
  for (const std::string& name : task.task_joints) {
    compile.dof_order.push_back(options.object_prefix + name);
    vkc.dofs.push_back({VkcDof::Part::kObject, name, object_side.inverted.Sign(name)});
  }
  AUTOMOMA_ASSIGN_OR_RETURN(vkc.model, CompileModel(vkc.tree, compile));
  if (vkc.model.dof_names != compile.dof_order) {
    return absl::InternalError(
        absl::StrCat("VKC '", vkc.tree.name, "': compiled DoF order differs from x"));
  }
  AUTOMOMA_RETURN_IF_ERROR(FillChain(robot, object, task, options,
                                     static_cast<int>(robot_side.arm_joints.size()), object_side,
                                     vkc));
  return vkc;
}

absl::StatusOr<VkcDofVectors> MakeVkcDofVectors(const Vkc& vkc, const RobotDescription& robot,
                                                double object_weight) {
  const int n = vkc.num_dofs();
  VkcDofVectors v;
  v.joint_weights.setConstant(n, object_weight);
  v.velocity_limits = vkc.model.velocity_limit;
  v.acceleration_limits.setConstant(n, std::numeric_limits<double>::infinity());
  v.jerk_limits.setConstant(n, std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    if (vkc.dofs[i].part == VkcDof::Part::kObject) continue;
    const int r = robot.model.DofIndex(vkc.model.dof_names[i]);
    if (r < 0) {
      return absl::InvalidArgumentError(absl::StrCat("VKC DoF '", vkc.model.dof_names[i],
                                                     "' is not a DoF of robot '", robot.name, "'"));
    }
    v.joint_weights[i] = robot.joint_weights[r];
    v.velocity_limits[i] = robot.velocity_limits[r];
    v.acceleration_limits[i] = robot.acceleration_limits[r];
    v.jerk_limits[i] = robot.jerk_limits[r];
  }
  return v;
}

absl::StatusOr<Eigen::VectorXd> JoinState(const Vkc& vkc, const Eigen::VectorXd& q_B,
                                          const Eigen::VectorXd& q_M, const Eigen::VectorXd& q_O) {
  if (q_B.size() != vkc.num_base_dofs || q_M.size() != vkc.num_arm_dofs ||
      q_O.size() != vkc.num_object_dofs) {
    return absl::InvalidArgumentError(
        absl::StrCat("JoinState: sizes (", q_B.size(), ", ", q_M.size(), ", ", q_O.size(), ") != (",
                     vkc.num_base_dofs, ", ", vkc.num_arm_dofs, ", ", vkc.num_object_dofs, ")"));
  }
  Eigen::VectorXd x(vkc.num_dofs());
  x << q_B, q_M, q_O;
  return x;
}

absl::StatusOr<VkcState> SplitState(const Vkc& vkc, const Eigen::VectorXd& x) {
  if (x.size() != vkc.num_dofs()) {
    return absl::InvalidArgumentError(absl::StrCat("SplitState: x has size ", x.size(),
                                                   ", the VKC has ", vkc.num_dofs(), " DoFs"));
  }
  VkcState s;
  s.q_B = x.head(vkc.num_base_dofs);
  s.q_M = x.segment(vkc.num_base_dofs, vkc.num_arm_dofs);
  s.q_O = x.tail(vkc.num_object_dofs);
  return s;
}

absl::StatusOr<Eigen::VectorXd> ObjectValuesToVkc(const Vkc& vkc,
                                                  const std::map<std::string, double>& values) {
  Eigen::VectorXd q_O(vkc.num_object_dofs);
  const int first = vkc.num_base_dofs + vkc.num_arm_dofs;
  for (int i = 0; i < vkc.num_object_dofs; ++i) {
    const VkcDof& dof = vkc.dofs[first + i];
    auto it = values.find(dof.joint);
    if (it == values.end()) {
      return absl::InvalidArgumentError(absl::StrCat("no value for task joint '", dof.joint, "'"));
    }
    q_O[i] = dof.sign * it->second;
  }
  return q_O;
}

absl::StatusOr<std::map<std::string, double>> VkcToObjectValues(const Vkc& vkc,
                                                                const Eigen::VectorXd& q_O) {
  if (q_O.size() != vkc.num_object_dofs) {
    return absl::InvalidArgumentError(absl::StrCat("VkcToObjectValues: q_O has size ", q_O.size(),
                                                   ", the VKC has ", vkc.num_object_dofs,
                                                   " object DoFs"));
  }
  std::map<std::string, double> values = vkc.object_joint_values;
  const int first = vkc.num_base_dofs + vkc.num_arm_dofs;
  for (int i = 0; i < vkc.num_object_dofs; ++i) {
    const VkcDof& dof = vkc.dofs[first + i];
    values[dof.joint] = dof.sign * q_O[i];
  }
  for (const JointDescription& joint : vkc.inverted_object.tree.joints) {
    if (!joint.mimic.has_value() || joint.type == JointType::kFixed) continue;
    // Original relation q_m = c q_s + d (the inverted tree's mimic fields are
    // in VKC convention: undo them with the signs).
    const double s_m = vkc.inverted_object.Sign(joint.name);
    const double s_s = vkc.inverted_object.Sign(joint.mimic->joint);
    const double c = joint.mimic->multiplier * s_m * s_s;
    const double d = joint.mimic->offset * s_m;
    values[joint.name] = c * values.at(joint.mimic->joint) + d;
  }
  return values;
}

absl::Status NarrowBaseToBounds(Vkc& vkc, const Eigen::AlignedBox3d& bounds_W) {
  if (vkc.num_base_dofs < 2 || bounds_W.isEmpty()) return absl::OkStatus();
  const Eigen::Isometry3d X_RW = vkc.X_W_robot_root.inverse();
  Eigen::AlignedBox3d box_R;
  for (int c = 0; c < 8; ++c)
    box_R.extend(X_RW * bounds_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  for (int i = 0; i < 2; ++i) {
    const double lo = std::max(vkc.model.lower[i], box_R.min()[i]);
    const double hi = std::min(vkc.model.upper[i], box_R.max()[i]);
    if (!(lo <= hi)) {
      return absl::InvalidArgumentError(
          absl::StrCat("base DoF '", vkc.model.dof_names[i], "' limits [", vkc.model.lower[i], ", ",
                       vkc.model.upper[i], "] do not overlap the scene's [", box_R.min()[i], ", ",
                       box_R.max()[i], "]"));
    }
    vkc.model.lower[i] = lo;
    vkc.model.upper[i] = hi;
  }
  return absl::OkStatus();
}

}  // namespace automoma
