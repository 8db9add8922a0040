#include "engine/dataset/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "engine/common/random.h"
#include "engine/common/sha256.h"
#include "engine/common/status_macros.h"
#include "engine/common/version.h"
#include "engine/dataset/episode_file.h"
#include "engine/kinematics/model.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc_task.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

void PoseRow(const Eigen::Isometry3d& X, RowMatrix& m, Eigen::Index row) {
  const Eigen::Quaterniond q(X.linear());
  m.row(row) << X.translation().x(), X.translation().y(), X.translation().z(), q.w(), q.x(), q.y(),
      q.z();
}

std::vector<double> PoseVector(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {
      X.translation().x(), X.translation().y(), X.translation().z(), q.w(), q.x(), q.y(), q.z()};
}

// Angle of the relative rotation R_aᵀ R_b (rad).
double RotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

// One valid episode and its efforts.
struct Episode {
  EpisodeRecord record;
  double base_travel = 0;
  double arm_rotation = 0;
};

// Converts a planned trajectory into an episode after the independent
// re-check; nullopt when the re-check fails. A grasp-switching trajectory is
// checked piecewise: grasp A's VKC on [0, transition_begin], grasp B's on
// [switch_index, T), and on the transition in between (the hand released)
// the object DoFs must stay at their transition_begin values.
namespace {

// The planner's result must fit the unit (an error otherwise: a planner bug).
absl::Status CheckPlanShape(const PlanningUnit& unit, const PlannedTrajectory& plan) {
  const int num_grasps = static_cast<int>(unit.vkcs.size());
  const bool switches = plan.switch_index >= 0;
  if (plan.grasp_a < 0 || plan.grasp_a >= num_grasps ||
      (switches &&
       (plan.grasp_b < 0 || plan.grasp_b >= num_grasps || plan.grasp_b == plan.grasp_a))) {
    return absl::InternalError(absl::StrCat("planner returned grasps ", plan.grasp_a, ", ",
                                            plan.grasp_b, " for ", num_grasps, " grasps of unit ",
                                            unit.unit->id));
  }
  const int n = unit.vkcs[plan.grasp_a]->num_dofs();
  const Eigen::Index T = plan.waypoints.cols();
  if (plan.waypoints.rows() != n || T < 2 || !(plan.dt > 0)) {
    return absl::InternalError(absl::StrCat("planner returned ", plan.waypoints.rows(), "×", T,
                                            " waypoints with dt ", plan.dt, " for a VKC with ", n,
                                            " DoF"));
  }
  if (switches && !(0 <= plan.transition_begin && plan.transition_begin < plan.switch_index &&
                    plan.switch_index < T)) {
    return absl::InternalError(absl::StrCat("planner returned transition [", plan.transition_begin,
                                            ", ", plan.switch_index, "] for ", T, " waypoints"));
  }
  return absl::OkStatus();
}

// The record's identity and the arrays sized for T samples.
void StartRecord(const PlanningUnit& unit, const PlannedTrajectory& plan, uint64_t seed,
                 EpisodeRecord& e) {
  const Vkc& vkc_a = *unit.vkcs[plan.grasp_a];
  const int n = vkc_a.num_dofs(), nr = vkc_a.num_base_dofs + vkc_a.num_arm_dofs;
  const Eigen::Index T = plan.waypoints.cols();
  e.scene = unit.scene->name;
  e.object = unit.element->name;
  e.task = unit.task->name;
  const std::vector<int> unit_grasps =
      unit.unit->grasps.empty() ? std::vector<int>{unit.unit->grasp} : unit.unit->grasps;
  e.grasp_ids = {unit_grasps[plan.grasp_a]};
  e.grasp_names = {unit.grasps[plan.grasp_a]->name};
  if (plan.switch_index >= 0) {
    e.grasp_ids.push_back(unit_grasps[plan.grasp_b]);
    e.grasp_names.push_back(unit.grasps[plan.grasp_b]->name);
    e.grasp_switch_index = plan.switch_index;
    e.transition_begin_index = plan.transition_begin;
  }
  e.seed = seed;
  e.planning_time_s = plan.planning_time_s;
  for (int i = 0; i < nr; ++i) e.joint_names.push_back(vkc_a.dofs[i].joint);
  for (int i = nr; i < n; ++i) e.object_joint_names.push_back(vkc_a.dofs[i].joint);
  e.joint_pos.resize(T, nr);
  e.object_joint_pos.resize(T, n - nr);
  e.base_pose = RowMatrix::Zero(T, 3);
  e.eef_pose.resize(T, 7);
  e.object_link_pose.resize(T, 7);
  e.timestamps = Eigen::VectorXd::LinSpaced(T, 0.0, plan.dt * static_cast<double>(T - 1));
  e.task_kind = JobTaskKindName(unit.task->kind);
  if (unit.unit->goal_object_pose.has_value()) e.object_pose.resize(T, 7);
}

// Every sample by an FK of its own VKC (B's after the switch): joint and
// object values, end-effector, held-link and object poses, the chain drift
// (ChainDrift: kFixed the whole pose of F, kPlanar its height and tilt,
// kFree none), base travel and arm rotation. False when a sample leaves the
// joint limits or the released object moves during a transition.
absl::StatusOr<bool> FillSamples(const PlanningUnit& unit, const PlannedTrajectory& plan,
                                 Episode& episode) {
  const bool switches = plan.switch_index >= 0;
  const Vkc& vkc_a = *unit.vkcs[plan.grasp_a];
  const Vkc& vkc_b = *unit.vkcs[switches ? plan.grasp_b : plan.grasp_a];
  const Model& model = vkc_a.model;
  const int n = vkc_a.num_dofs(), nb = vkc_a.num_base_dofs, nr = nb + vkc_a.num_arm_dofs;
  const bool pose_task = unit.unit->goal_object_pose.has_value();
  EpisodeRecord& e = episode.record;
  const Grasp& grasp_a = *unit.grasps[plan.grasp_a];
  const Grasp& grasp_b = *unit.grasps[switches ? plan.grasp_b : plan.grasp_a];
  const int handle_a = vkc_a.ObjectLinkIndex(grasp_a.link),
            handle_b = vkc_b.ObjectLinkIndex(grasp_b.link);
  if (handle_a < 0 || handle_b < 0) {
    return absl::InternalError(absl::StrCat(
        "grasp link '", handle_a < 0 ? grasp_a.link : grasp_b.link, "' is not in the VKC"));
  }
  Data data_a(model), data_b(vkc_b.model);
  constexpr double kLimitSlack = 1e-6;
  for (Eigen::Index t = 0; t < plan.waypoints.cols(); ++t) {
    const Eigen::VectorXd x = plan.waypoints.col(t);
    for (int i = 0; i < n; ++i) {
      if (x[i] < model.lower[i] - kLimitSlack || x[i] > model.upper[i] + kLimitSlack) return false;
    }
    const bool in_b = switches && t >= plan.switch_index;
    const bool in_transition = switches && t > plan.transition_begin && !in_b;
    const Vkc& vkc = in_b ? vkc_b : vkc_a;
    Data& data = in_b ? data_b : data_a;
    ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
    e.joint_pos.row(t) = x.head(nr).transpose();
    if (nb == 3) e.base_pose.row(t) = x.head(3).transpose();
    for (int i = nr; i < n; ++i) e.object_joint_pos(t, i - nr) = vkc.dofs[i].sign * x[i];
    PoseRow(data.X_WL[vkc.end_effector_link], e.eef_pose, t);
    if (in_transition) {
      // Released: the object is held still where segment A left it.
      const Eigen::VectorXd held = plan.waypoints.col(plan.transition_begin).tail(n - nr);
      if ((x.tail(n - nr) - held).cwiseAbs().maxCoeff() > 1e-9) return false;
      e.object_link_pose.row(t) = e.object_link_pose.row(plan.transition_begin);
    } else {
      PoseRow(ObjectLinkPose(vkc, data, in_b ? handle_b : handle_a), e.object_link_pose, t);
      if (pose_task) PoseRow(data.X_WL[vkc.fixed_link] * vkc.X_LF, e.object_pose, t);
      const ChainDrift d = ChainDriftAfterFk(vkc, data);
      e.max_position_drift = std::max(e.max_position_drift, d.position);
      e.max_rotation_drift = std::max(e.max_rotation_drift, d.rotation);
      e.max_grasp_position_drift = std::max(e.max_grasp_position_drift, d.grasp_position);
      e.max_grasp_rotation_drift = std::max(e.max_grasp_rotation_drift, d.grasp_rotation);
    }
    if (t > 0) {
      if (nb == 3)
        episode.base_travel += (e.joint_pos.row(t).head(2) - e.joint_pos.row(t - 1).head(2)).norm();
      for (int i = nb; i < nr; ++i) {
        if (model.dof_type[i] == JointType::kRevolute ||
            model.dof_type[i] == JointType::kContinuous) {
          episode.arm_rotation += std::abs(e.joint_pos(t, i) - e.joint_pos(t - 1, i));
        }
      }
    }
  }
  return true;
}

// Pose tasks: the object starts at its placement and ends at the target,
// both within the job's thresholds; the errors and poses are recorded.
bool CheckPoseTask(const JobUnit& unit, const JobConfig& job, EpisodeRecord& e) {
  const Eigen::Isometry3d& X_goal = *unit.goal_object_pose;
  const Eigen::Isometry3d& X_start = *unit.start_object_pose;
  auto pose_at = [&](Eigen::Index t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = e.object_pose.row(t).head(3).transpose();
    X.linear() = Eigen::Quaterniond(e.object_pose(t, 3), e.object_pose(t, 4), e.object_pose(t, 5),
                                    e.object_pose(t, 6))
                     .toRotationMatrix();
    return X;
  };
  const Eigen::Isometry3d X_first = pose_at(0), X_last = pose_at(e.object_pose.rows() - 1);
  e.goal_position_error = (X_last.translation() - X_goal.translation()).norm();
  e.goal_rotation_error = RotationAngle(X_goal.linear(), X_last.linear());
  if (e.goal_position_error > job.max_position_drift ||
      e.goal_rotation_error > job.max_rotation_drift ||
      (X_first.translation() - X_start.translation()).norm() > job.max_position_drift ||
      RotationAngle(X_start.linear(), X_first.linear()) > job.max_rotation_drift) {
    return false;
  }
  e.goal_object_pose = PoseVector(X_goal);
  e.start_object_pose = PoseVector(X_start);
  return true;
}

}  // namespace

absl::StatusOr<std::optional<Episode>> MakeEpisode(const PlanningUnit& unit,
                                                   const PlannedTrajectory& plan, uint64_t seed) {
  AUTOMOMA_RETURN_IF_ERROR(CheckPlanShape(unit, plan));
  if (!plan.waypoints.allFinite()) return std::optional<Episode>();
  const JobConfig& job = unit.job->config;
  const Vkc& vkc_a = *unit.vkcs[plan.grasp_a];
  const int n = vkc_a.num_dofs(), nr = vkc_a.num_base_dofs + vkc_a.num_arm_dofs;
  const Eigen::Index T = plan.waypoints.cols();
  Episode episode;
  EpisodeRecord& e = episode.record;
  StartRecord(unit, plan, seed, e);
  AUTOMOMA_ASSIGN_OR_RETURN(const bool inside, FillSamples(unit, plan, episode));
  if (!inside) return std::optional<Episode>();
  if (std::max(e.max_position_drift, e.max_grasp_position_drift) > job.max_position_drift ||
      std::max(e.max_rotation_drift, e.max_grasp_rotation_drift) > job.max_rotation_drift) {
    return std::optional<Episode>();
  }
  for (int i = nr; i < n; ++i) {
    const double goal = unit.goal_values.at(vkc_a.dofs[i].joint);
    if (std::abs(e.object_joint_pos(T - 1, i - nr) - goal) > 1e-3) return std::optional<Episode>();
  }
  if (unit.unit->goal_object_pose.has_value() && !CheckPoseTask(*unit.unit, job, e))
    return std::optional<Episode>();
  e.actions = e.joint_pos;
  e.actions.topRows(T - 1) = e.joint_pos.bottomRows(T - 1);
  return std::optional<Episode>(std::move(episode));
}

// The per-grasp VKCs of a grasp-switching unit must share the state layout
// (DoF names and object-DoF signs).
absl::Status CheckSameLayout(const std::vector<std::shared_ptr<const Vkc>>& vkcs,
                             const std::string& unit) {
  for (const auto& v : vkcs) {
    bool same = v->num_dofs() == vkcs[0]->num_dofs() &&
                v->num_base_dofs == vkcs[0]->num_base_dofs &&
                v->num_arm_dofs == vkcs[0]->num_arm_dofs;
    for (int i = 0; same && i < v->num_dofs(); ++i) {
      same = v->dofs[i].joint == vkcs[0]->dofs[i].joint && v->dofs[i].sign == vkcs[0]->dofs[i].sign;
    }
    if (!same) {
      return absl::InvalidArgumentError(absl::StrCat(
          "unit ", unit,
          ": the per-grasp VKCs differ in their state layout (grasp switching needs one)"));
    }
  }
  return absl::OkStatus();
}

std::string UnitFileName(const JobUnit& unit) { return unit.id + ".hdf5"; }

}  // namespace

EffortStats ComputeStats(const std::vector<double>& values) {
  EffortStats s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / s.count;
  double sq = 0;
  for (double v : values) sq += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(sq / s.count);
  return s;
}

void AddFailures(const ManifestEntry& entry, SceneSummary& summary, int& most_failed) {
  int failed = 0;
  for (const auto& [status, count] : entry.failures) {
    summary.failures[status] += count;
    failed += count;
  }
  if (failed > most_failed && !entry.top_failure.empty()) {
    most_failed = failed;
    summary.top_failure = entry.top_failure;
  }
}

std::vector<SceneSummary> SummarizeManifest(const Manifest& manifest) {
  std::vector<SceneSummary> scenes;
  std::map<std::string, int> most_failed;
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> efforts;
  for (const auto& e : manifest.files) {
    if (!e.complete) continue;
    auto it = std::find_if(scenes.begin(), scenes.end(),
                           [&](const SceneSummary& s) { return s.scene == e.scene; });
    if (it == scenes.end()) {
      scenes.emplace_back();
      scenes.back().scene = e.scene;
      it = scenes.end() - 1;
    }
    it->units += 1;
    it->attempted += e.attempted;
    it->valid += e.valid;
    it->planner_valid += e.planner_valid;
    it->compute_s += e.compute_s;
    AddFailures(e, *it, most_failed[e.scene]);
    auto& [base, arm] = efforts[e.scene];
    base.insert(base.end(), e.base_travel_m.begin(), e.base_travel_m.end());
    arm.insert(arm.end(), e.arm_rotation_rad.begin(), e.arm_rotation_rad.end());
  }
  for (auto& s : scenes) {
    s.valid_per_s = s.compute_s > 0 ? s.valid / s.compute_s : 0;
    s.success_rate = s.attempted > 0 ? static_cast<double>(s.valid) / s.attempted : 0;
    s.base_travel_m = ComputeStats(efforts[s.scene].first);
    s.arm_rotation_rad = ComputeStats(efforts[s.scene].second);
  }
  return scenes;
}

UnitPlanner MakeSyntheticPlanner(int delay_ms) {
  return [delay_ms](const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
                    const StopCondition& stop) -> absl::StatusOr<std::vector<PlannedTrajectory>> {
    const Vkc& vkc = *unit.vkc;
    const Model& model = vkc.model;
    const int n = vkc.num_dofs(), nr = vkc.num_base_dofs + vkc.num_arm_dofs;
    AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::VectorXd q_O0,
                              ObjectValuesToVkc(vkc, unit.start_values));
    AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::VectorXd q_O1, ObjectValuesToVkc(vkc, unit.goal_values));
    constexpr int kT = 32;
    std::vector<PlannedTrajectory> out;
    for (const uint64_t seed : seeds) {
      if (stop.Cancelled()) return absl::CancelledError("cancelled");
      if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      uint64_t state = seed;
      PlannedTrajectory plan;
      plan.dt = 0.15;
      plan.valid = SplitMix64Next(state) % 4 != 0;
      if (!plan.valid) plan.failure = "synthetic failure";
      Eigen::VectorXd a(n), b(n);
      for (int i = 0; i < nr; ++i) {
        const double lo = std::isfinite(model.lower[i]) ? model.lower[i] : -1.0;
        const double hi = std::isfinite(model.upper[i]) ? model.upper[i] : 1.0;
        a[i] = lo + (hi - lo) * UnitDouble(SplitMix64Next(state));
        b[i] = lo + (hi - lo) * UnitDouble(SplitMix64Next(state));
      }
      a.tail(n - nr) = q_O0;
      b.tail(n - nr) = q_O1;
      plan.waypoints.resize(n, kT);
      for (int t = 0; t < kT; ++t) {
        const double s = static_cast<double>(t) / (kT - 1);
        const double w = s * s * (3 - 2 * s);
        plan.waypoints.col(t) = (1 - w) * a + w * b;
      }
      plan.planning_time_s = delay_ms * 1e-3;
      out.push_back(std::move(plan));
    }
    return out;
  };
}

namespace {

// Runs one job (RunJob): opens or resumes the output folder, plans the units
// that are not done yet on options.num_threads threads, writes each unit's
// episode file and the manifest after it, and sums up. One instance per call.
class JobRunner {
 public:
  JobRunner(const ValidatedJob& job, const RunOptions& options, const ProgressCallback& progress)
      : job_(job),
        config_(job.config),
        options_(options),
        progress_(progress),
        out_dir_(options.output_dir.empty() ? job.config.output_dir : options.output_dir),
        manifest_path_((fs::path(out_dir_) / kManifestName).string()),
        num_units_(static_cast<int>(job.units.size())),
        vkc_robot_(MakeVkcRobot(*job.robot)),
        entries_(num_units_) {}

  absl::StatusOr<JobSummary> Run() {
    AUTOMOMA_RETURN_IF_ERROR(OpenOutput());
    AUTOMOMA_RETURN_IF_ERROR(OpenManifest());
    AUTOMOMA_RETURN_IF_ERROR(RunUnits());
    return Summarize();
  }

 private:
  // The output folder, opened once (the one ValidateJob checked, unless
  // options.output_dir names another) and locked for the job's life; every
  // file of the job is written relative to it (output_dir.h).
  absl::Status OpenOutput() {
    if (options_.output_dir.empty() && job_.output != nullptr) {
      AUTOMOMA_ASSIGN_OR_RETURN(OutputDir dir, job_.output->Reopen());
      dir_.emplace(std::move(dir));
    } else {
      AUTOMOMA_ASSIGN_OR_RETURN(OutputDir dir, OutputDir::Open(out_dir_, /*create=*/true));
      dir_.emplace(std::move(dir));
    }
    AUTOMOMA_RETURN_IF_ERROR(dir_->LockExclusive());
    return dir_->ProbeWritable();
  }

  // The manifest of this run; a resumed run keeps the units whose files
  // still match their hashes and drops stray temporaries (under the lock,
  // so they are a dead run's).
  absl::Status OpenManifest() {
    manifest_.job = config_.name;
    manifest_.job_hash = JobHash(config_);
    manifest_.planner = options_.planner_name;
    manifest_.seed = config_.seed;
    manifest_.software_version = std::string(kVersion);
    manifest_.units_total = num_units_;
    AUTOMOMA_ASSIGN_OR_RETURN(const bool has_manifest, dir_->HasRegularFile(kManifestName));
    if (has_manifest) {
      if (!options_.resume) {
        return absl::FailedPreconditionError(
            absl::StrCat("'", out_dir_,
                         "' already holds a dataset (manifest.json): pass --resume "
                         "to continue it, or choose another output directory"));
      }
      AUTOMOMA_ASSIGN_OR_RETURN(const Manifest old, ReadManifest(*dir_));
      if (old.job_hash != manifest_.job_hash || old.planner != manifest_.planner) {
        return absl::FailedPreconditionError(
            absl::StrCat("cannot resume '", out_dir_,
                         "': it was generated by a different job, seed or planner (manifest job '",
                         old.job, "', planner '", old.planner, "')"));
      }
      for (const JobUnit& unit : job_.units) {
        const ManifestEntry* entry = old.Find(unit.id);
        // The file name is the unit's own, whatever the manifest says.
        if (entry == nullptr || !entry->complete || entry->file != UnitFileName(unit)) continue;
        auto digest = dir_->HashFile(entry->file);
        // A link or non-file where a unit file belongs is refused, not replaced.
        if (absl::IsFailedPrecondition(digest.status())) return digest.status();
        if (digest.ok() && *digest == entry->sha256) entries_[unit.index] = *entry;
      }
    }
    dir_->RemoveStrayTemporaries();
    state_.units_total = num_units_;
    for (const JobUnit& unit : job_.units) {
      if (const auto& kept = entries_[unit.index]) {
        ++state_.units_skipped;
        state_.attempted += kept->attempted;
        state_.valid += kept->valid;
        for (const auto& [status, count] : kept->failures) state_.failures[status] += count;
      } else {
        todo_.push_back(unit.index);
      }
    }
    state_.units_done = state_.units_skipped;
    // A resumed manifest drops entries whose files did not check out.
    std::lock_guard<std::mutex> lock(mutex_);
    return WriteManifestLocked();
  }

  absl::Status WriteManifestLocked() {
    manifest_.files.clear();
    for (const auto& e : entries_) {
      if (e) manifest_.files.push_back(*e);
    }
    return WriteManifest(*dir_, manifest_);
  }

  absl::StatusOr<std::shared_ptr<const Vkc>> GetVkc(
      const PlanningUnit& pu, const Grasp& grasp, const std::map<std::string, double>& state_values,
      const std::string& key) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = vkc_cache_.find(key);
      if (it != vkc_cache_.end()) return it->second;
    }
    const ObjectDescription& object = *pu.element->object;
    VkcTaskSpec spec;
    spec.X_W_root = pu.element->X_WE;
    spec.joint_values = state_values;
    AUTOMOMA_ASSIGN_OR_RETURN(const VkcTask task, MakeVkcTask(*job_.robot, object, grasp, spec));
    auto vkc = BuildVkc(vkc_robot_, object.tree, task);
    if (!vkc.ok()) {
      return absl::Status(vkc.status().code(),
                          absl::StrCat("VKC of ", key, ": ", vkc.status().message()));
    }
    auto shared = std::make_shared<const Vkc>(*std::move(vkc));
    std::lock_guard<std::mutex> lock(mutex_);
    return vkc_cache_.emplace(key, std::move(shared)).first->second;
  }

  // The unit's scene, element, grasps, task, start/goal values and VKCs.
  absl::StatusOr<PlanningUnit> MakePlanningUnit(const JobUnit& unit) {
    PlanningUnit pu;
    pu.job = &job_;
    pu.unit = &unit;
    pu.scene = job_.scenes[unit.scene].get();
    const JobObject& job_object = config_.objects[unit.object];
    pu.element = pu.scene->FindElement(job_object.element);
    const std::vector<int> unit_grasps =
        unit.grasps.empty() ? std::vector<int>{unit.grasp} : unit.grasps;
    for (const int g : unit_grasps) pu.grasps.push_back(&pu.element->object->grasps[g]);
    pu.grasp = pu.grasps[0];
    pu.task = &job_object.tasks[unit.task];
    std::map<std::string, double> state_values = pu.element->joint_values;
    for (const auto& [joint, value] : pu.task->start) state_values[joint] = value;
    for (const std::string& joint : pu.element->object->task_joints) {
      pu.start_values[joint] = state_values.at(joint);
      auto goal = pu.task->goal.find(joint);
      pu.goal_values[joint] = goal != pu.task->goal.end() ? goal->second : state_values.at(joint);
    }
    for (size_t i = 0; i < unit_grasps.size(); ++i) {
      std::string key = absl::StrCat(pu.scene->name, "|", pu.element->name, "|", unit_grasps[i]);
      for (const auto& [joint, value] : state_values) absl::StrAppend(&key, "|", joint, "=", value);
      AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const Vkc> vkc,
                                GetVkc(pu, *pu.grasps[i], state_values, key));
      pu.vkcs.push_back(std::move(vkc));
    }
    AUTOMOMA_RETURN_IF_ERROR(CheckSameLayout(pu.vkcs, unit.id));
    pu.vkc = pu.vkcs[0];
    return pu;
  }

  // The unit's manifest entry from its plans; the re-checked episodes go to
  // `records`. A failure's status is the text before its first colon.
  absl::StatusOr<ManifestEntry> CollectEpisodes(const PlanningUnit& pu,
                                                const std::vector<PlannedTrajectory>& plans,
                                                const std::vector<uint64_t>& seeds,
                                                std::vector<EpisodeRecord>& records) {
    const JobUnit& unit = *pu.unit;
    ManifestEntry entry;
    entry.unit = unit.id;
    entry.file = UnitFileName(unit);
    entry.scene = pu.scene->name;
    entry.object = pu.element->name;
    entry.grasp = unit.grasp_switch ? std::string(kSwitchGraspId) : pu.grasp->name;
    entry.task = pu.task->name;
    entry.unit_seed = unit.seed;
    entry.attempted = static_cast<int>(plans.size());
    std::map<std::string, int> messages;  // failure message → items
    auto fail = [&](const std::string& status, const std::string& message) {
      ++entry.failures[status];
      ++messages[message];
    };
    for (size_t i = 0; i < plans.size(); ++i) {
      entry.planning_s += plans[i].planning_time_s;
      if (!plans[i].valid) {
        const std::string& f = plans[i].failure;
        const size_t colon = f.find(':');
        fail(colon == std::string::npos ? (f.empty() ? "unknown" : f) : f.substr(0, colon), f);
        continue;
      }
      ++entry.planner_valid;
      AUTOMOMA_ASSIGN_OR_RETURN(std::optional<Episode> episode,
                                MakeEpisode(pu, plans[i], seeds[i]));
      if (!episode) {
        fail("recheck",
             "recheck: the planner's trajectory failed the dataset re-check (limits, drift or "
             "goal)");
        continue;
      }
      entry.base_travel_m.push_back(episode->base_travel);
      entry.arm_rotation_rad.push_back(episode->arm_rotation);
      records.push_back(std::move(episode->record));
    }
    entry.valid = static_cast<int>(records.size());
    for (const auto& [message, count] : messages) {
      if (entry.top_failure.empty() || count > messages[entry.top_failure])
        entry.top_failure = message;
    }
    return entry;
  }

  // The file's env_args: where and how the unit was made.
  std::string EnvArgs(const PlanningUnit& pu, const ManifestEntry& entry) const {
    const JobUnit& unit = *pu.unit;
    nlohmann::json env = {{"scene", pu.scene->name},
                          {"scene_file", fs::path(pu.scene->source_path).filename().string()},
                          {"element", pu.element->name},
                          {"object", pu.element->object->name},
                          {"grasp", entry.grasp},
                          {"task", pu.task->name},
                          {"start", pu.start_values},
                          {"goal", pu.goal_values},
                          {"unit_seed", absl::StrCat(unit.seed)},
                          {"job_hash", manifest_.job_hash},
                          {"planner", options_.planner_name},
                          {"locked_joints", job_.robot->locked_joints}};
    if (unit.goal_object_pose) {
      env["task_kind"] = JobTaskKindName(pu.task->kind);
      env["goal_object_pose"] = PoseVector(*unit.goal_object_pose);
      env["start_object_pose"] = PoseVector(*unit.start_object_pose);
    }
    if (unit.grasp_switch) {
      std::vector<std::string> grasp_names;
      for (const Grasp* g : pu.grasps) grasp_names.push_back(g->name);
      env["grasp_switch"] = true;
      env["grasps"] = grasp_names;  // the per-grasp context list, in order
    }
    return env.dump();
  }

  absl::Status RunUnit(const JobUnit& unit) {
    const Clock::time_point unit_start = Clock::now();
    AUTOMOMA_ASSIGN_OR_RETURN(const PlanningUnit pu, MakePlanningUnit(unit));
    std::vector<uint64_t> seeds(config_.trajectories_per_unit);
    for (int i = 0; i < config_.trajectories_per_unit; ++i) seeds[i] = ItemSeed(unit.seed, i);
    AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<PlannedTrajectory> plans,
                              options_.planner(pu, seeds, options_.stop));
    if (plans.size() != seeds.size()) {
      return absl::InternalError(absl::StrCat("planner returned ", plans.size(), " results for ",
                                              seeds.size(), " seeds in unit ", unit.id));
    }
    std::vector<EpisodeRecord> records;
    AUTOMOMA_ASSIGN_OR_RETURN(ManifestEntry entry, CollectEpisodes(pu, plans, seeds, records));
    DatasetFileInfo info;
    info.job = config_.name;
    info.robot = job_.robot->name;
    info.software_version = std::string(kVersion);
    info.env_args_json = EnvArgs(pu, entry);
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string bytes, EncodeEpisodeFile(info, records));
    AUTOMOMA_RETURN_IF_ERROR(dir_->WriteAtomically(entry.file, bytes));
    entry.sha256 = Sha256Hex(bytes);
    entry.bytes = bytes.size();
    entry.complete = true;
    entry.compute_s = Seconds(unit_start);
    return RecordUnit(unit, std::move(entry));
  }

  // The unit's entry into the manifest (written at once) and the progress.
  absl::Status RecordUnit(const JobUnit& unit, ManifestEntry entry) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_[unit.index] = entry;
    AUTOMOMA_RETURN_IF_ERROR(WriteManifestLocked());
    ++units_run_;
    ++state_.units_done;
    state_.attempted += entry.attempted;
    state_.valid += entry.valid;
    state_.valid_this_run += entry.valid;
    state_.elapsed_s = Seconds(start_);
    state_.valid_per_s = state_.elapsed_s > 0 ? state_.valid_this_run / state_.elapsed_s : 0;
    state_.eta_s = (num_units_ - state_.units_done) * state_.elapsed_s / units_run_;
    state_.unit = unit.id;
    for (const auto& [status, count] : entry.failures) state_.failures[status] += count;
    state_.unit_top_failure = entry.top_failure;
    if (progress_) progress_(state_);
    return absl::OkStatus();
  }

  // Workers take the remaining units in order; the first error stops them
  // (a cancel is not an error).
  absl::Status RunUnits() {
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    absl::Status first_error;
    auto worker = [&]() {
      while (!failed.load() && !options_.stop.Cancelled()) {
        const size_t i = next.fetch_add(1);
        if (i >= todo_.size()) return;
        absl::Status status = RunUnit(job_.units[todo_[i]]);
        if (!status.ok()) {
          if (options_.stop.Cancelled() && absl::IsCancelled(status)) return;
          std::lock_guard<std::mutex> lock(mutex_);
          if (first_error.ok()) first_error = status;
          failed = true;
          return;
        }
      }
    };
    const int num_threads =
        std::max(1, std::min<int>(options_.num_threads, static_cast<int>(todo_.size())));
    if (num_threads == 1) {
      worker();
    } else {
      std::vector<std::thread> threads;
      for (int t = 0; t < num_threads; ++t) threads.emplace_back(worker);
      for (auto& t : threads) t.join();
    }
    return first_error;
  }

  JobSummary Summarize() const {
    JobSummary summary;
    summary.scenes = SummarizeManifest(manifest_);
    summary.total.scene = "all";
    std::vector<double> base, arm;
    int most_failed = 0;
    for (const auto& e : manifest_.files) {
      AddFailures(e, summary.total, most_failed);
      summary.total.units += 1;
      summary.total.attempted += e.attempted;
      summary.total.valid += e.valid;
      summary.total.planner_valid += e.planner_valid;
      summary.total.compute_s += e.compute_s;
      base.insert(base.end(), e.base_travel_m.begin(), e.base_travel_m.end());
      arm.insert(arm.end(), e.arm_rotation_rad.begin(), e.arm_rotation_rad.end());
    }
    summary.total.valid_per_s =
        summary.total.compute_s > 0 ? summary.total.valid / summary.total.compute_s : 0;
    summary.total.success_rate =
        summary.total.attempted > 0
            ? static_cast<double>(summary.total.valid) / summary.total.attempted
            : 0;
    summary.total.base_travel_m = ComputeStats(base);
    summary.total.arm_rotation_rad = ComputeStats(arm);
    summary.units_run = units_run_;
    summary.units_skipped = state_.units_skipped;
    summary.valid_this_run = state_.valid_this_run;
    summary.elapsed_s = Seconds(start_);
    summary.valid_per_s = summary.elapsed_s > 0 ? summary.valid_this_run / summary.elapsed_s : 0;
    summary.valid_per_h = 3600.0 * summary.valid_per_s;
    summary.cancelled =
        options_.stop.Cancelled() && static_cast<int>(manifest_.files.size()) < num_units_;
    summary.output_dir = out_dir_;
    summary.manifest_path = manifest_path_;
    return summary;
  }

  const ValidatedJob& job_;
  const JobConfig& config_;
  const RunOptions& options_;
  const ProgressCallback& progress_;
  const Clock::time_point start_ = Clock::now();
  const std::string out_dir_;
  const std::string manifest_path_;
  const int num_units_;
  const VkcRobot vkc_robot_;
  std::optional<OutputDir> dir_;  // set (and locked) by OpenOutput

  std::mutex mutex_;  // guards everything below
  Manifest manifest_;
  std::vector<std::optional<ManifestEntry>> entries_;  // units kept or written, by unit index
  std::vector<int> todo_;
  JobProgress state_;
  int units_run_ = 0;
  std::map<std::string, std::shared_ptr<const Vkc>> vkc_cache_;
};

}  // namespace

absl::StatusOr<JobSummary> RunJob(const ValidatedJob& job, const RunOptions& options,
                                  const ProgressCallback& progress) {
  if (!options.planner) return absl::InvalidArgumentError("RunJob needs a planner");
  return JobRunner(job, options, progress).Run();
}

}  // namespace automoma
