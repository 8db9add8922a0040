#pragma once
// CLI subcommands that call a running server (automoma --server ADDR ...).

#include <cstdint>
#include <ostream>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/client.h"

namespace automoma::cli {

/// `automoma ik`: one pose goal for a link of a robot (or VKC) on the server.
struct IkCommand {
  std::string robot_file;   // robot config/URDF, loaded on the server first (a server path), or
  std::string model_id;     // a robot-/vkc- id already loaded
  std::string link;         // empty = the robot's end effector
  std::vector<double> xyz;  // target position in world, m (3 values)
  std::vector<double> quat_wxyz;  // target orientation (4 values); empty = position only
  std::vector<double> axis_mask;  // 6 values of 0/1; empty = all six (or position only, see above)
  uint32_t num_seeds = 0;         // 0 = server default
  uint32_t max_solutions = 0;
  uint64_t random_seed = 0;
};

/// Runs the command and prints {"model_id", "status", "message",
/// "solutions": [{"joints": {name: value}, "position_error", "rotation_error"}]}
/// as JSON. The RPC's error comes back as the Status; an IK failure is a
/// status in the JSON (and exit code 4 in main.cc).
absl::Status SolveIkCommand(Client& client, const IkCommand& command, std::ostream& out,
                            bool* solved);

/// `automoma --server ADDR fk ROBOT.yaml --joint NAME=VALUE ... [--link L]`:
/// the robot is loaded on the server (by its absolute path) and its link
/// poses come from the ForwardKinematics RPC; the JSON is the local `fk`'s
/// ({"model", "joints", "links": {name: {"position", "orientation_wxyz"}}})
/// plus "model_id". Unnamed DoF take the neutral value (0 clamped to the
/// limits the server reports).
struct FkCommand {
  std::string robot_file;
  std::vector<std::string> joints;  // NAME=VALUE
  std::vector<std::string> links;   // empty = all
};
absl::Status ForwardKinematicsOnServer(Client& client, const FkCommand& command, std::ostream& out);

/// A VKC built on the server from a robot config and an object config
/// (local paths, sent absolute: the server must see the same files).
struct VkcSource {
  std::string robot_file;
  std::string object_file;
  int grasp_index = 0;
  std::string grasp_name;          // when set, the grasp of this name (instead of grasp_index)
  std::vector<double> object_xyz;  // object root in world, m (3 values or empty)
  double object_yaw = 0.0;         // about world z, rad
  std::vector<double> object_rpy;  // full orientation (URDF rpy, rad), or empty
  std::vector<std::string> object_joints;  // NAME=VALUE, original object convention
  std::vector<std::string> task_joints;    // empty = the object's
  std::string constraint;                  // "" | fixed | planar | free
};

/// `automoma --server ADDR vkc ROBOT.yaml OBJECT.yaml [--grasp N|--grasp-name G] ...`:
/// loads both on the server, builds the VKC and prints {"vkc_id",
/// "robot_id", "object_id", "grasp", "dof_names", "num_base_dofs",
/// "num_arm_dofs", "num_object_dofs", "object_dof_sign", "cache_hit"}.
absl::Status BuildVkcCommand(Client& client, const VkcSource& source, std::ostream& out);

/// `automoma plan`: one item moving the object's task joint from `from` to
/// `to` (original convention). Prints {"vkc_id", "status", "message",
/// "plan_time_s", "validation": {...}, "trajectory": {"joint_names", "dt",
/// "positions": [[row per waypoint]]}}; *success = status SUCCESS.
struct PlanCommand {
  VkcSource vkc;
  std::string joint;               // empty = the object's first joint
  std::optional<double> from, to;  // object joint start/goal (rad or m), or:
  /// Object pose goal (a VKC whose object moves: planar push, free carry):
  /// the world pose of its world-fixed link, xyz (m) and rpy (rad); the
  /// object starts at its placement.
  std::vector<double> goal_xyz, goal_rpy;
  uint32_t num_seeds = 0;
  uint64_t random_seed = 0;
  double time_budget_s = 0.0;
  std::string scene_file;      // optional, loaded on the server
  std::string object_element;  // the scene element that is the object
  uint32_t trajopt_seeds = 0;  // 0 = server default
  bool fixed_base = false;
};
absl::Status PlanCommandRun(Client& client, const PlanCommand& command, std::ostream& out,
                            bool* success);

/// `automoma plan --robot-only ROBOT.yaml`: one PlanMotion item for the
/// robot alone, from --start (every DoF, in the robot's DoF order as
/// LoadRobot reports it; default: the robot's retract pose, read from the
/// same file here) to
/// --goal-joints (the same order) or --goal-pose x,y,z,qw,qx,qy,qz of --link
/// (default the end effector) in world with --axis-mask. Prints {"robot_id",
/// "dof_names", "status", "message", "plan_time_s", "source",
/// "spline_repairs", "start_exact_override", "goal_exact_override",
/// "validation", "trajectory"} (the trajectory as `plan` prints it);
/// *success = status SUCCESS.
struct RobotPlanCommand {
  std::string robot_file;
  std::vector<double> start;        // empty = neutral
  std::vector<double> goal_joints;  // or
  std::vector<double> goal_pose;    // x y z qw qx qy qz
  std::string link;                 // goal_pose's link; empty = end effector
  std::vector<double> axis_mask;    // 6 values of 0/1; empty = all six
  std::string scene_file;
  bool fixed_base = false;
  uint32_t num_seeds = 0;      // IK seeds (0 = server default)
  uint32_t trajopt_seeds = 0;  // 0 = server default
  bool no_geometric_seeds = false;
  double geometric_budget_s = 0.0;  // 0 = server default
  uint64_t random_seed = 0;
  double time_budget_s = 0.0;
};
absl::Status RobotPlanCommandRun(Client& client, const RobotPlanCommand& command, std::ostream& out,
                                 bool* success);

/// `automoma validate`: a trajectory JSON (the "trajectory" object printed by
/// `automoma plan`, or the same keys at top level) checked on the server.
/// Prints the report as JSON; *valid = verdict SUCCESS.
struct ValidateCommand {
  VkcSource vkc;
  std::string trajectory_file;
  bool check_limits = true;
  bool check_collision = true;
  bool strict = false;
  std::string scene_file;
  std::string object_element;
};
absl::Status ValidateCommandRun(Client& client, const ValidateCommand& command, std::ostream& out,
                                bool* valid);

}  // namespace automoma::cli
