#pragma once
// Dataset-generation jobs: what to generate (robot, scenes, objects, grasps,
// tasks, how many trajectories), how (IK seeds and clusters, validation
// thresholds, base seed) and where (output directory), read from a YAML file
// (configs/jobs/*.yaml).
//
// Job YAML (relative paths are relative to the job file; units m, rad):
//   name: default                                   # optional; default: the file's stem
//   robot: ../robots/summit_franka.yaml             # robot config (kinematics/robot.h)
//   scenes: [../scenes/kitchen_basic.yaml]          # one or more scene files (scene/scene.h)
//   objects:                                        # task objects, by scene element name
//     - element: wall_cabinet                       # an element of type object in EVERY scene
//       grasps: [front_center, front_upper]         # grasp names (or indices); default: all
//       tasks:
//         - name: open_door                         # unique within the object
//           start: {door_joint: 0.0}                # original object convention; missing = element's state
//           goal: {door_joint: 1.2}                 # task joints; must lie inside the joint limits
//           grasp_switch: false                     # optional (true/false); see "Grasp switching"
//     - element: chair                              # an object with constraint planar / free
//       tasks:
//         - name: push_forward
//           goal_offset: {xyz: [0.5, 0.0, 0.0], yaw: 0.3}   # in the element's own frame F
//         - name: to_counter
//           goal_pose: {xyz: [2.0, 1.0, 0.93], rpy: [0, 0, 0]}  # world frame, absolute
//   trajectories_per_unit: 4                        # items planned per (scene, object, grasp, task)
//   ik: {seeds: 512, clusters: 8}                   # IK seeds per state, clusters kept per state
//   validation: {max_position_drift: 0.001, max_rotation_drift: 0.01}  # m, rad; defaults, measured at the grasp
//   seed: 1                                         # base seed (uint64)
//   output: {dir: ../../out/default, format: hdf5}  # hdf5 is the only format
// Unknown keys are errors (typos do not pass silently); messages name the
// file and line.
//
// A unit is one (scene, object, grasp, task) shard: it is planned as a whole
// and written to one file. Units are enumerated scene-major, then object,
// grasp, task, in file order (EnumerateUnits).
//
// Object-pose tasks (tasks/planner.h point 5, tasks/object_pose_goal.h):
// exactly one of `goal` (joint values), `goal_offset` or `goal_pose` per task.
// A pose target is X_WF*, the world pose of the object's world-fixed link F
// (its root for the project's chair and box): goal_pose gives it in W;
// goal_offset gives X_FF* in F's own frame at the element's placement,
// X_WF* = X_WF0 · X_FF* (X_WF0 = ObjectFixedLinkPose(object, X_WE, q_scene), vkc_task.h), so one task
// fits every scene. Poses are {xyz: [x, y, z], rpy: [r, p, y]} or {xyz, yaw}
// (rpy = [0, 0, yaw]); xyz defaults to 0, R = Rz(y) Ry(p) Rx(r). ValidateJob
// requires the object's constraint (objects/object_config.h) to be planar or
// free (a fixed object, e.g. a door: InvalidArgument "<file>:<line>: task 'T'
// ... object 'wall_cabinet' has constraint fixed"); for planar, the target on
// the placement's plane with the tolerances of tasks::CheckObjectPoseGoal
// (|z* − z0| ≤ 1 mm, ∠(R*ᵀ e_z, R0ᵀ e_z) ≤ 0.01 rad); the target differs from
// the placement; no grasp_switch. Joint-value tasks on an object without task
// joints (m = 0: chair, box) are refused. The VKC of every unit is built with
// the object's declared constraint. The target enters JobHash only on pose
// tasks (older hashes are unchanged).
//
// Grasp switching (`grasp_switch: true` on a task; tasks/grasp_switch.h):
// the task is ONE unit per (scene, object, task) whose grasp is the whole
// grasp list (the object's `grasps`, or all of its grasps), in list order; it
// is planned with PlanWithGraspSwitch over one planning context per listed
// grasp (each item: one grasp alone if one suffices, else grasp A up to φ_mid,
// release – move – regrasp, grasp B to the goal). Its grasp id is "switch"
// (kSwitchGraspId): unit id "<scene>__<element>__switch__<task>", unit seed
// UnitSeed(seed, scene, element, "switch", task). ValidateJob requires at
// least two distinct grasps in the list, all on the same object link (so
// every per-grasp VKC has the same state layout). The key enters JobHash only
// when true (hashes of jobs without switching are unchanged).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <optional>

#include "absl/status/statusor.h"
#include "engine/common/file_access.h"
#include "engine/dataset/output_dir.h"
#include "engine/kinematics/robot.h"
#include "engine/scene/scene.h"

namespace automoma {

/// A pose as written in a job file (m, rad): X = Trans(xyz) · Rz(rpy[2]) Ry(rpy[1]) Rx(rpy[0]).
struct JobPose {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  Eigen::Isometry3d ToIsometry() const;
};

/// What a task's goal is: object joint values, or an object pose (header comment).
enum class JobTaskKind { kJoints, kPoseOffset, kPose };

struct JobTask {
  std::string name;
  std::map<std::string, double> start;  // object joint → value (rad or m), original convention
  std::map<std::string, double> goal;   // kJoints only
  JobTaskKind kind = JobTaskKind::kJoints;
  JobPose goal_pose;          // kPoseOffset: X_FF* in F at the placement; kPose: X_WF* in W
  bool grasp_switch = false;  // one unit over the grasp list, PlanWithGraspSwitch (header comment)
  int line = 0;  // 1-based line of the task in the job file (0 = unknown), for messages
  bool is_pose() const { return kind != JobTaskKind::kJoints; }
};

/// "joints" / "pose_offset" / "pose" (episode attributes, env_args).
const char* JobTaskKindName(JobTaskKind kind);

struct JobObject {
  std::string element;              // scene element name
  std::vector<std::string> grasps;  // names or decimal indices as written; empty = all
  std::vector<JobTask> tasks;
};

struct JobConfig {
  std::string source;  // the job file ("" when parsed from text without origin)
  std::string name;
  std::string robot;                // absolute path of the robot config
  std::vector<std::string> scenes;  // absolute paths
  std::vector<JobObject> objects;
  int trajectories_per_unit = 4;
  int ik_seeds = 512;
  int ik_clusters = 8;
  double max_position_drift = 1e-3;  // m, at the grasp and at the object root
  double max_rotation_drift = 0.01;  // rad
  uint64_t seed = 1;
  std::string output_dir;  // absolute
  std::string format = "hdf5";
};

/// Parses job YAML text; relative paths against `base_dir`. Checks syntax,
/// types and ranges only (no files are opened). InvalidArgument with
/// "<origin>:<line>: ..." messages.
absl::StatusOr<JobConfig> ParseJob(const std::string& yaml_text, const std::string& base_dir,
                                   const std::string& origin = "<string>");
/// Reads and parses a job file, through `files` when given (file_access.h;
/// null = every path allowed). NotFound when it cannot be read; the
/// resolver's PermissionDenied when it refuses the file.
absl::StatusOr<JobConfig> LoadJob(const std::string& path, const FileResolver* files = nullptr);

/// Grasp id of grasp-switching units (in unit ids, seeds, manifests).
inline constexpr char kSwitchGraspId[] = "switch";

/// One (scene, object, grasp, task) shard of a validated job.
struct JobUnit {
  int index = 0;      // position in EnumerateUnits order
  std::string id;     // "<scene>__<element>__<grasp>__<task>", also the file stem
  int scene = 0;      // index into ValidatedJob::scenes
  int object = 0;     // index into JobConfig::objects
  int grasp = 0;      // index into the element object's grasps (grasp switching: grasps[0])
  int task = 0;       // index into JobObject::tasks
  uint64_t seed = 0;  // UnitSeed(...)
  /// Indices into the element object's grasps: {grasp} for an ordinary unit;
  /// the per-grasp context list (≥ 2, distinct) for a grasp-switching unit.
  std::vector<int> grasps;
  bool grasp_switch = false;
  /// Pose tasks: X_WF* (the target, W) and X_WF0 (the element's placement of
  /// F, the start), resolved per scene.
  std::optional<Eigen::Isometry3d> goal_object_pose;
  std::optional<Eigen::Isometry3d> start_object_pose;
};

/// A job with every input loaded and checked.
struct ValidatedJob {
  JobConfig config;
  std::shared_ptr<const RobotDescription> robot;
  std::vector<std::shared_ptr<const SceneDescription>> scenes;
  std::vector<JobUnit> units;
  /// The output folder (config.output_dir) as ValidateJob checked and
  /// created it, held open so that RunJob writes into that very folder
  /// (output_dir.h) even if the path is swapped for a link later.
  std::shared_ptr<const OutputDir> output;
};

/// Loads the robot and every scene and checks, before any work starts:
/// the robot file loads (NotFound / its loader's error, prefixed with the job
/// file); every object element exists in every scene and is of type object
/// (NotFound "scene 'S' has no element 'E'"); every grasp exists
/// (NotFound); start/goal joints are task joints of the object
/// (InvalidArgument) and inside their limits (OutOfRange "goal door_joint =
/// 3.5 is outside [0, 1.92] of ..."); the goal differs from the start;
/// unit ids are unique; pose tasks as in the header comment ("Object-pose
/// tasks", messages "<file>:<line>: task 'T' in scene 'S': ...") with the
/// targets resolved into JobUnit::goal_object_pose; grasp_switch tasks list ≥ 2 distinct grasps on one
/// link (InvalidArgument) of an object fixed to the world at its root link
/// (Unimplemented otherwise; ordinary tasks accept any world-fixed link,
/// pipeline.h step 1); the output directory exists or can be created and is
/// writable (FailedPrecondition); format is hdf5. Creates the output
/// directory and keeps it open (ValidatedJob::output). Cost: loading the
/// robot and scenes.
///
/// With `files` (null = every path allowed) the robot config, the scenes and
/// every file they name are opened through the resolver, and the output
/// directory's nearest existing ancestor must pass it too (checked again on
/// the folder actually opened, so a parent swapped for a link in between is
/// refused); a refusal is the
/// resolver's status (PermissionDenied) prefixed with the job file.
absl::StatusOr<ValidatedJob> ValidateJob(const JobConfig& job, const FileResolver* files = nullptr);

/// Creates `dir` (and parents) when missing and checks that a file can be
/// written in it (OutputDir::Open, ProbeWritable). FailedPrecondition naming
/// the directory otherwise (also when it or a folder created for it is a
/// symbolic link).
absl::Status PrepareOutputDirectory(const std::string& dir);

/// Seed of a unit: the first 8 bytes of SHA-256("automoma-unit|<seed>|<scene
/// name>|<element>|<grasp name>|<task name>"), big-endian. Depends only on
/// names, so adding a scene does not change the other units' data.
uint64_t UnitSeed(uint64_t job_seed, const std::string& scene, const std::string& element,
                  const std::string& grasp, const std::string& task);

/// Seed of item i of a unit: SplitMix64 of unit_seed + (i + 1)·0x9E3779B97F4A7C15.
uint64_t ItemSeed(uint64_t unit_seed, int item);

/// SHA-256 of a canonical JSON form of everything that determines the data
/// (all fields but output_dir and source). Stored in the manifest; resume
/// refuses a manifest whose job hash differs.
std::string JobHash(const JobConfig& job);

}  // namespace automoma
