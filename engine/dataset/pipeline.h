#pragma once
// The dataset-generation pipeline: RunJob plans every unit of a validated job
// (job.h) with a UnitPlanner, re-checks each trajectory, writes the valid ones
// to one HDF5 file per unit (episode_file.h) and keeps the manifest
// (manifest.h) current after every unit, so a killed job resumes where it
// stopped.
//
// Per unit (scene s, object element e, grasp g, task k):
//   1. VKC = BuildVkc(MakeVkcRobot(robot), e's object tree, {fixed link F and
//      X_WO = its pose where the scene puts it (X_WE of e when F is the root,
//      else X_WE · the object's own FK to F at e's joint values), object
//      state = e's joint values overridden by k.start, grasp g, the object's
//      task joints, the chain constraint the object declares (fixed / planar /
//      free, objects/object_config.h)}); shared by the units with the same
//      (s, e, g, start).
//   2. seeds_i = ItemSeed(unit.seed, i), i < trajectories_per_unit; the
//      planner returns one PlannedTrajectory per seed. Same job + seed → same
//      seeds → same trajectories (the planner must be deterministic in them;
//      the thread count does not matter: units are independent).
//   3. Re-check (independent of the planner's own validation) by FK of the
//      VKC at every waypoint x_t: drift of the world-fixed object link F,
//        d_t = ‖p_WF(x_t) − p_WF*‖,  θ_t = ∠(R_WF*ᵀ R_WF(x_t))  (angle of the
//      relative rotation), max_t d_t ≤ max_position_drift, max_t θ_t ≤
//      max_rotation_drift; x_t inside the VKC's joint limits (1e-6 slack);
//      the last waypoint's task joints within 1e-3 of the goal. The drift
//      follows the VKC's constraint (validate/validator.h): kFixed as above;
//      kPlanar d_t = |p_WF,z(x_t) − p*_z|, θ_t = ∠(R_WFᵀ e_z, R*ᵀ e_z)
//      (height and tilt); kFree none (d = θ = 0). Pose tasks (job.h, m = 0
//      usually): the first waypoint's X_WF within the thresholds of the
//      placement X_WF0 and the last one's of the target X_WF* (‖Δp‖, angle of
//      R*ᵀ R). Only trajectories the planner calls valid AND that pass are
//      written.
//   4. Episode: joint_pos = [q_B, q_M] (VKC DoF order, robot joint names),
//      object_joint_pos = task joints in the original convention, base_pose =
//      q_B, eef_pose = X_WE(x_t), object_link_pose = X_WH(x_t) (grasped link
//      in its original frame), pose tasks also object_pose = X_WF(x_t) and
//      the goal attributes (episode_file.h), timestamps t·dt, actions = next joint_pos row
//      (the last repeats). Efforts for the summary: base travel Σ_t ‖Δ(x, y)‖
//      (m) and arm rotation Σ_t Σ_{revolute arm DoF} |Δq| (rad).
//   5. Write <unit id>.hdf5 atomically, then the manifest atomically.
// Grasp-switching units (job.h): one VKC per listed grasp (PlanningUnit::
// vkcs, same state layout, checked); a trajectory that switches names
// grasps A, B (positions in PlanningUnit::grasps) and the columns
// transition_begin < switch_index. The step-3 re-check then uses A's VKC on
// [0, transition_begin], B's on [switch_index, T), and on the transition
// (released hand) requires the object DoFs held at their transition_begin
// values; object_link_pose there is the held pose at transition_begin.
// Episodes record grasp_ids/grasp_names {A, B} and both indices
// (episode_file.h); a single-grasp result records that grasp and −1.
// Cost: dominated by the planner; FK re-check O(T · links) per trajectory.

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/stop.h"
#include "engine/dataset/job.h"
#include "engine/dataset/manifest.h"
#include "engine/vkc/vkc.h"

namespace automoma {

/// What a planner gets for one unit; everything stays valid during the call.
struct PlanningUnit {
  const ValidatedJob* job = nullptr;
  const JobUnit* unit = nullptr;
  const SceneDescription* scene = nullptr;
  const SceneElement* element = nullptr;  // the task object in the scene
  const Grasp* grasp = nullptr;           // == grasps[0]
  const JobTask* task = nullptr;
  std::shared_ptr<const Vkc> vkc;  // built at the start state; == vkcs[0]
  /// One per JobUnit::grasps (a single one for ordinary units), same order.
  std::vector<const Grasp*> grasps;
  std::vector<std::shared_ptr<const Vkc>> vkcs;
  /// Task joints (original convention) at the start and the goal, complete.
  std::map<std::string, double> start_values;
  std::map<std::string, double> goal_values;
};

/// One planned item. waypoints: VKC states, one column per waypoint
/// (num_dofs × T, Vkc::model.dof_names order), time step dt (s).
struct PlannedTrajectory {
  bool valid = false;   // the planner's own verdict
  std::string failure;  // why not, when !valid
  Eigen::MatrixXd waypoints;
  double dt = 0;
  double planning_time_s = 0;
  /// Grasps used (positions in PlanningUnit::grasps): grasp_a before
  /// switch_index, grasp_b from it on; columns [transition_begin,
  /// switch_index] are the release – move – regrasp with the object held.
  /// switch_index = transition_begin = −1: one grasp (grasp_a) throughout.
  int grasp_a = 0, grasp_b = 0;
  int transition_begin = -1, switch_index = -1;
};

/// The planner seam: plans `seeds.size()` items of a unit, one result per
/// seed in seed order; a status only for errors that doom the unit (bad
/// inputs, cancellation). Must be deterministic in the seeds and safe to call
/// from several threads at once (different units); `stop` is the job's.
using UnitPlanner = std::function<absl::StatusOr<std::vector<PlannedTrajectory>>(
    const PlanningUnit& unit, const std::vector<uint64_t>& seeds, const StopCondition& stop)>;

/// A deterministic stand-in planner for tests and pipeline benchmarks: NOT
/// physically valid data (the chain is not closed; files say planner
/// "synthetic" in env_args). Per seed: smooth (smoothstep) motion between two
/// seed-drawn states inside the limits (±1 for unbounded DoFs), object joints
/// from start to goal, T = 32, dt = 0.15; every 4th seed (SplitMix64(seed) %
/// 4 == 0) is reported invalid. `delay_ms` sleeps per item (to make a job
/// long enough to interrupt in tests).
UnitPlanner MakeSyntheticPlanner(int delay_ms = 0);

struct RunOptions {
  bool resume = false;
  int num_threads = 1;  // units planned concurrently
  /// Overrides the job's output.dir when non-empty: then that folder is
  /// opened (and created) by path here, without the resolver ValidateJob had.
  std::string output_dir;
  StopCondition stop;   // cancel: stops before the next unit and inside the planner (not an error)
  UnitPlanner planner;  // required
  std::string planner_name = "unnamed";  // recorded in the manifest; resume requires the same
};

/// Live progress, reported after every unit (serialized; from a worker thread).
struct JobProgress {
  int units_total = 0;
  int units_done = 0;     // finished in this run + skipped by resume
  int units_skipped = 0;  // taken from the manifest
  int64_t attempted = 0;  // items, skipped units included
  int64_t valid = 0;
  int64_t valid_this_run = 0;
  double elapsed_s = 0;    // this run
  double valid_per_s = 0;  // valid_this_run / elapsed_s
  double eta_s = 0;        // remaining units × elapsed / units run so far
  std::string unit;        // the unit just finished
  /// Items without an episode so far, by status (ManifestEntry::failures),
  /// and the most frequent message of the unit just finished.
  std::map<std::string, int64_t> failures;
  std::string unit_top_failure;
};
using ProgressCallback = std::function<void(const JobProgress&)>;

struct EffortStats {
  int count = 0;
  double mean = 0;
  double stddev = 0;  // population standard deviation
};

struct SceneSummary {
  std::string scene;
  int units = 0;
  int64_t attempted = 0;
  int64_t valid = 0;
  int64_t planner_valid = 0;  // the planner's verdict before the re-check
  double compute_s = 0;       // Σ unit wall times (one worker thread each)
  double valid_per_s = 0;     // valid / compute_s (per worker thread)
  double success_rate = 0;    // valid / attempted
  EffortStats base_travel_m;
  EffortStats arm_rotation_rad;
  /// Items without an episode by status, and the top_failure of the unit
  /// with the most failed items ("" when none failed).
  std::map<std::string, int64_t> failures;
  std::string top_failure;
};

/// Adds a unit's failure counts to a summary's (and takes its top_failure
/// when the unit failed more items than any before). For scene and job rows.
void AddFailures(const ManifestEntry& entry, SceneSummary& summary, int& most_failed);

struct JobSummary {
  std::vector<SceneSummary> scenes;  // job order
  SceneSummary total;                // scene = "all"
  int units_run = 0;
  int units_skipped = 0;
  int64_t valid_this_run = 0;
  double elapsed_s = 0;
  double valid_per_s = 0;  // valid_this_run / elapsed_s (wall, all threads)
  double valid_per_h = 0;
  bool cancelled = false;
  std::string output_dir;
  std::string manifest_path;
};

/// Runs the job (see the header comment). The output folder is the one
/// ValidateJob opened (job.output) unless options.output_dir names another;
/// it is locked for the whole run and written only through its descriptor
/// (output_dir.h). Resume (options.resume): a unit is skipped when the
/// manifest lists it complete and its file's SHA-256 matches; every other
/// unit is planned again and its file replaced; stray "*.tmp-*" regular
/// files are removed. Errors: FailedPrecondition when another job holds the
/// folder ("in use by another job"), when it already holds a manifest and
/// resume is off, when the manifest's job hash or planner differ, or when
/// manifest.json or a unit file to check is a symbolic link or not a regular
/// file; InvalidArgument without a planner or for a manifest that is not
/// valid JSON (its bytes are never quoted); the first unit error otherwise
/// (the manifest keeps the units finished so far). Cancellation is not an
/// error: summary.cancelled = true.
absl::StatusOr<JobSummary> RunJob(const ValidatedJob& job, const RunOptions& options,
                                  const ProgressCallback& progress = {});

/// Summary of a manifest (what RunJob reports at the end), per scene in
/// first-seen order.
std::vector<SceneSummary> SummarizeManifest(const Manifest& manifest);

/// Mean and population standard deviation.
EffortStats ComputeStats(const std::vector<double>& values);

}  // namespace automoma
