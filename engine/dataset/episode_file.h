#pragma once
// Dataset files: HDF5 in a robomimic-like layout that learning code reads
// without this project (h5py: f["data/demo_0/obs/joint_pos"][:]).
//
//   /data                         attrs: job, robot, software_version, num_demos, env_args (JSON)
//   /data/demo_<i>                attrs: scene, object, task, grasp_ids (int[]), grasp_names (str[]),
//                                        grasp_switch_index (-1 = none), transition_begin_index
//                                        (-1 = none), seed, max_position_drift (m),
//                                        max_rotation_drift (rad) (chain closure at the object's
//                                        root), max_grasp_position_drift (m),
//                                        max_grasp_rotation_drift (rad) (at the grasp: the TCP
//                                        against the object's grasp frame, ChainDrift in
//                                        vkc/chain_constraint.h), planning_time_s, num_samples,
//                                        joint_names (str[]), object_joint_names (str[]),
//                                        task_kind ("joints" | "pose_offset" | "pose", job.h)
//                          pose tasks also: goal_object_pose (float64[7]: X_WF* as x, y, z, qw, qx,
//                                        qy, qz), start_object_pose (float64[7]: X_WF0),
//                                        goal_position_error (m), goal_rotation_error (rad): the
//                                        last sample's obs/object_pose against goal_object_pose
//   /data/demo_<i>/obs/joint_pos          T × n   the robot's planned DoFs: virtual base + arm (rad, m),
//                                                 columns named by joint_names; joints the robot
//                                                 YAML locks (gripper fingers, wheels) hold their
//                                                 values throughout, given in env_args.locked_joints
//   /data/demo_<i>/obs/object_joint_pos   T × m   object joints, original object convention
//   /data/demo_<i>/obs/base_pose          T × 3   (x, y, yaw) of the base in W (m, m, rad)
//   /data/demo_<i>/obs/eef_pose           T × 7   TCP in W: x, y, z, qw, qx, qy, qz
//   /data/demo_<i>/obs/object_link_pose   T × 7   the grasped object link in W, same layout
//   /data/demo_<i>/obs/object_pose        T × 7   pose tasks only: F, the object's world-fixed
//                                                 link (the frame of goal_object_pose), in W
//   /data/demo_<i>/timestamps             T       s from the first sample
//   /data/demo_<i>/actions                T × n   next joint targets (the last repeats)
// All datasets are float64, row-major.
// Pose tasks (a pushed chair, a carried box) usually have no object joints
// (m = 0): obs/object_joint_pos is then a T × 0 dataset (present, with zero
// columns, so readers need no special case) and object_joint_names is empty.
// Files written before task_kind existed read back as "joints".
// Grasps: grasp_ids / grasp_names are the object's grasp indices / names in
// use, one for a single-grasp demo; for a grasp switch {A, B}: A holds the
// object on samples [0, transition_begin_index], the hand is released and
// the object held still on [transition_begin_index, grasp_switch_index], B
// holds it from grasp_switch_index on. Files written before grasp_names /
// transition_begin_index existed read back with empty names and -1.
//
// Files are built in memory (HDF5's core driver, no backing store: HDF5 never
// opens a path) and written atomically through the output folder's
// descriptor (output_dir.h): to a fresh O_EXCL "<name>.tmp-<pid>-<seq>-<rand>"
// first, fsync'ed, then renamed over <name>, so a crash leaves either the old
// file, the new file, or a stray temporary that resume deletes — never a torn
// file — and a link planted in the folder is never followed.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace automoma {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct EpisodeRecord {
  std::string scene;
  std::string object;
  std::string task;
  std::vector<int> grasp_ids;
  std::vector<std::string> grasp_names;  // same length as grasp_ids
  int grasp_switch_index = -1;           // waypoint where grasp B holds the object; -1 = none
  int transition_begin_index = -1;       // waypoint where grasp A releases it; -1 = none
  uint64_t seed = 0;
  double max_position_drift = 0;        // m, at the object's root
  double max_rotation_drift = 0;        // rad
  double max_grasp_position_drift = 0;  // m, at the grasp (TCP vs the object's grasp frame)
  double max_grasp_rotation_drift = 0;  // rad
  double planning_time_s = 0;
  std::vector<std::string> joint_names;         // columns of joint_pos / actions
  std::vector<std::string> object_joint_names;  // columns of object_joint_pos
  RowMatrix joint_pos;                          // T × n
  RowMatrix object_joint_pos;                   // T × m
  RowMatrix base_pose;                          // T × 3
  RowMatrix eef_pose;                           // T × 7
  RowMatrix object_link_pose;                   // T × 7
  std::string task_kind = "joints";
  RowMatrix object_pose;                  // T × 7 for pose tasks; empty (0 × 0) = not written
  std::vector<double> goal_object_pose;   // 7 for pose tasks, else empty
  std::vector<double> start_object_pose;  // 7 for pose tasks, else empty
  double goal_position_error = 0;         // m, pose tasks
  double goal_rotation_error = 0;         // rad, pose tasks
  Eigen::VectorXd timestamps;             // T
  RowMatrix actions;                      // T × n
};

struct DatasetFileInfo {
  std::string job;
  std::string robot;
  std::string software_version;
  std::string env_args_json = "{}";
};

/// Checks shapes (every T equal, column counts match the names, finite
/// values) and returns the bytes of the HDF5 file. InvalidArgument for bad
/// records, Internal for HDF5 failures.
absl::StatusOr<std::string> EncodeEpisodeFile(const DatasetFileInfo& info,
                                              const std::vector<EpisodeRecord>& episodes);

/// EncodeEpisodeFile, then written atomically into path's parent folder
/// (which must exist and not be a link; OutputDir::WriteAtomically).
/// Internal for filesystem failures (the temporary is removed).
absl::Status WriteEpisodeFile(const std::string& path, const DatasetFileInfo& info,
                              const std::vector<EpisodeRecord>& episodes);

/// Reads a file written by WriteEpisodeFile (for resume checks and tests).
absl::StatusOr<std::vector<EpisodeRecord>> ReadEpisodeFile(const std::string& path,
                                                           DatasetFileInfo* info = nullptr);

}  // namespace automoma
