// ValidateJob and its checks: load what a parsed job names (through the
// job's FileResolver), check every (scene, object, grasp, task) and
// enumerate the units with their seeds.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/file_access.h"
#include "engine/common/sha256.h"
#include "engine/common/random.h"
#include "engine/common/status_macros.h"
#include "engine/dataset/job.h"
#include "engine/kinematics/model.h"
#include "engine/objects/object_config.h"
#include "engine/tasks/object_pose_goal.h"  // kPlanarGoal*Tolerance (header-only constants)
#include "engine/vkc/vkc_task.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

std::string FormatValue(double v) { return absl::StrCat(v); }

// Nearest existing ancestor of `dir` (dir itself when it exists).
fs::path ExistingAncestor(fs::path dir) {
  std::error_code ec;
  while (!dir.empty() && !fs::exists(dir, ec)) {
    const fs::path parent = dir.parent_path();
    if (parent == dir) break;
    dir = parent;
  }
  return dir;
}

// Index of a grasp given by name or decimal index.
absl::StatusOr<int> FindGrasp(const ObjectDescription& object, const std::string& grasp,
                              const std::string& where) {
  for (size_t i = 0; i < object.grasps.size(); ++i) {
    if (object.grasps[i].name == grasp) return static_cast<int>(i);
  }
  int index = -1;
  if (absl::SimpleAtoi(grasp, &index) && index >= 0 &&
      index < static_cast<int>(object.grasps.size()))
    return index;
  std::vector<std::string> names;
  for (const auto& g : object.grasps) names.push_back(g.name);
  return absl::NotFoundError(absl::StrCat(where, ": object '", object.name, "' has no grasp '",
                                          grasp, "' (grasps: ", absl::StrJoin(names, ", "), ")"));
}

absl::Status CheckJointValues(const ObjectDescription& object,
                              const std::map<std::string, double>& values, const std::string& what,
                              const std::string& where) {
  for (const auto& [joint_name, value] : values) {
    const bool is_task = std::find(object.task_joints.begin(), object.task_joints.end(),
                                   joint_name) != object.task_joints.end();
    if (!is_task) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": ", what, " joint '", joint_name, "' is not a task joint of object '",
          object.name, "' (task joints: ", absl::StrJoin(object.task_joints, ", "), ")"));
    }
    const JointDescription* joint = object.tree.FindJoint(joint_name);
    if (joint != nullptr && joint->type != JointType::kContinuous && joint->limits) {
      if (value < joint->limits->lower || value > joint->limits->upper) {
        return absl::OutOfRangeError(
            absl::StrCat(where, ": ", what, " ", joint_name, " = ", FormatValue(value),
                         " is outside [", FormatValue(joint->limits->lower), ", ",
                         FormatValue(joint->limits->upper), "] of object '", object.name, "'"));
      }
    }
  }
  return absl::OkStatus();
}

// A grasp-switching task's context list: ≥ 2 distinct grasps, all on one
// link (PlanWithGraspSwitch needs the same VKC state layout for every grasp).
absl::Status CheckSwitchGrasps(const ObjectDescription& object, const std::vector<int>& grasps,
                               const std::string& where) {
  std::vector<std::string> names;
  for (const int g : grasps) names.push_back(object.grasps[g].name);
  if (std::set<int>(grasps.begin(), grasps.end()).size() != grasps.size()) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": grasp_switch lists a grasp twice (",
                                                   absl::StrJoin(names, ", "), ")"));
  }
  if (grasps.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": grasp_switch needs at least two grasps to switch between; ",
                     object.grasps.size() > 1 ? "the job lists " : "the object has ", grasps.size(),
                     " for object '", object.name, "' (", absl::StrJoin(names, ", "), ")"));
  }
  for (const int g : grasps) {
    if (object.grasps[g].link != object.grasps[grasps[0]].link) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": grasp_switch needs grasps on one link; '",
                       object.grasps[grasps[0]].name, "' holds '", object.grasps[grasps[0]].link,
                       "', '", object.grasps[g].name, "' holds '", object.grasps[g].link, "'"));
    }
  }
  return absl::OkStatus();
}

const char* ConstraintName(ChainConstraint c) {
  switch (c) {
    case ChainConstraint::kFixed:
      return "fixed";
    case ChainConstraint::kPlanar:
      return "planar";
    case ChainConstraint::kFree:
      return "free";
  }
  return "?";
}

// A pose task's target X_WF* against the placement X_WF0 (header comment):
// the object must move (planar / free), a planar target stays on the plane
// (tasks::CheckObjectPoseGoal's measure and tolerances), and it must differ
// from the placement.
absl::Status CheckPoseTarget(const ObjectDescription& object, const std::string& element,
                             const Eigen::Isometry3d& X_WF0, const Eigen::Isometry3d& X_WF,
                             const std::string& where) {
  if (object.constraint == ChainConstraint::kFixed) {
    return absl::InvalidArgumentError(absl::StrCat(
        where,
        ": an object-pose goal needs an object that moves (constraint planar or free); object '",
        object.name, "' (element '", element,
        "') has constraint fixed: give joint values with 'goal'"));
  }
  if (!X_WF.matrix().allFinite())
    return absl::InvalidArgumentError(absl::StrCat(where, ": the target is not finite"));
  if (object.constraint == ChainConstraint::kPlanar) {
    const double dz = std::abs(X_WF.translation().z() - X_WF0.translation().z());
    const Eigen::Vector3d c = X_WF0.linear().transpose().col(2),
                          c_goal = X_WF.linear().transpose().col(2);
    const double tilt = std::acos(std::clamp(c.dot(c_goal), -1.0, 1.0));
    if (dz > tasks::kPlanarGoalPositionTolerance || tilt > tasks::kPlanarGoalRotationTolerance) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": the target leaves the plane of planar object '", object.name, "' (element '",
          element, "'): height off by ", FormatValue(dz), " m, tilt ", FormatValue(tilt),
          " rad (tolerances ", FormatValue(tasks::kPlanarGoalPositionTolerance), " m, ",
          FormatValue(tasks::kPlanarGoalRotationTolerance), " rad; only x, y and yaw may change)"));
    }
  }
  const double dp = (X_WF.translation() - X_WF0.translation()).norm();
  const double dr = Eigen::AngleAxisd(X_WF0.linear().transpose() * X_WF.linear()).angle();
  if (dp < 1e-9 && dr < 1e-9) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": the target equals the element's placement"));
  }
  return absl::OkStatus();
}

// The robot and every scene of the job, loaded through `files`; scene names unique.
absl::Status LoadJobInputs(const JobConfig& job, const FileResolver* files,
                           const std::string& where, ValidatedJob& out) {
  {
    const absl::StatusOr<fs::path> robot_path = ResolveFile(files, job.robot, "robot config");
    if (!robot_path.ok()) {
      return absl::Status(robot_path.status().code(),
                          absl::StrCat(where, ": ", robot_path.status().message()));
    }
    std::error_code ec;
    if (!fs::is_regular_file(*robot_path, ec)) {
      return absl::NotFoundError(
          absl::StrCat(where, ": robot file '", job.robot, "' does not exist"));
    }
    auto robot = LoadRobotConfig(robot_path->string(), files);
    if (!robot.ok()) {
      return absl::Status(robot.status().code(), absl::StrCat(where, ": robot '", job.robot,
                                                              "': ", robot.status().message()));
    }
    out.robot = std::make_shared<const RobotDescription>(*std::move(robot));
  }
  UrdfLoadOptions scene_options;
  scene_options.files = files;
  for (const std::string& path : job.scenes) {
    auto scene = LoadScene(path, scene_options);
    if (!scene.ok()) {
      return absl::Status(scene.status().code(),
                          absl::StrCat(where, ": scene '", path, "': ", scene.status().message()));
    }
    out.scenes.push_back(std::make_shared<const SceneDescription>(*std::move(scene)));
  }
  std::set<std::string> scene_names;
  for (const auto& scene : out.scenes) {
    if (!scene_names.insert(scene->name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": two scenes are named '", scene->name, "'"));
    }
  }
  return absl::OkStatus();
}

// The object element a job object names in one scene.
absl::StatusOr<const SceneElement*> FindObjectElement(const SceneDescription& scene,
                                                      const JobObject& object,
                                                      const std::string& where) {
  const SceneElement* element = scene.FindElement(object.element);
  if (element == nullptr) {
    return absl::NotFoundError(absl::StrCat(where, ": scene '", scene.name, "' (",
                                            scene.source_path, ") has no element '", object.element,
                                            "'"));
  }
  if (element->type != SceneElement::Type::kObject || !element->object) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": element '", object.element, "' of scene '", scene.name, "' is not an object"));
  }
  if (element->object->grasps.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(where, ": object '", element->object->name,
                                                      "' (element '", object.element,
                                                      "') has no grasps"));
  }
  return element;
}

// Indices of the grasps a job object lists (all of the object's when none).
absl::StatusOr<std::vector<int>> ListedGrasps(const ObjectDescription& description,
                                              const JobObject& object, const std::string& where) {
  std::vector<int> grasps;
  if (object.grasps.empty()) {
    for (int g = 0; g < static_cast<int>(description.grasps.size()); ++g) grasps.push_back(g);
    return grasps;
  }
  for (const std::string& g : object.grasps) {
    AUTOMOMA_ASSIGN_OR_RETURN(const int index, FindGrasp(description, g, where));
    grasps.push_back(index);
  }
  return grasps;
}

// The goal of one task in one scene: joint values in range and moving, or
// a pose target X_WF* (with the placement X_WF0) the object can reach.
struct TaskTarget {
  std::optional<Eigen::Isometry3d> goal_pose, start_pose;
};
absl::StatusOr<TaskTarget> CheckTaskGoal(const SceneDescription& scene, const SceneElement& element,
                                         const JobTask& task, const std::string& task_where) {
  const ObjectDescription& description = *element.object;
  AUTOMOMA_RETURN_IF_ERROR(CheckJointValues(description, task.start, "start", task_where));
  TaskTarget target;
  if (task.is_pose()) {
    if (task.grasp_switch) {
      return absl::UnimplementedError(absl::StrCat(
          task_where, ": grasp_switch is for joint-value goals, not object-pose goals"));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(target.start_pose, ObjectFixedLinkPose(*element.object, element.X_WE,
                                                                     element.joint_values));
    target.goal_pose = task.kind == JobTaskKind::kPoseOffset
                           ? *target.start_pose * task.goal_pose.ToIsometry()
                           : task.goal_pose.ToIsometry();
    AUTOMOMA_RETURN_IF_ERROR(
        CheckPoseTarget(description, element.name, *target.start_pose, *target.goal_pose,
                        absl::StrCat(task_where, " in scene '", scene.name, "'")));
    return target;
  }
  if (description.task_joints.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(task_where, ": object '", description.name, "' (constraint ",
                     ConstraintName(description.constraint),
                     ") has no task joints, so a joint-value 'goal' means nothing: use "
                     "'goal_offset' or 'goal_pose'"));
  }
  AUTOMOMA_RETURN_IF_ERROR(CheckJointValues(description, task.goal, "goal", task_where));
  bool moves = false;
  for (const auto& [joint, goal] : task.goal) {
    auto it = task.start.find(joint);
    const double start = it != task.start.end() ? it->second : element.joint_values.at(joint);
    if (std::abs(goal - start) > 1e-9) moves = true;
  }
  if (!moves)
    return absl::InvalidArgumentError(
        absl::StrCat(task_where, ": the goal equals the start state"));
  return target;
}

// Appends the units of one (scene, object) pair in grasp, task order.
class UnitEnumerator {
 public:
  UnitEnumerator(const JobConfig& job, const std::string& where, ValidatedJob& out)
      : job_(job), where_(where), out_(out) {}

  absl::Status AddObject(int s, int o) {
    const SceneDescription& scene = *out_.scenes[s];
    const JobObject& object = job_.objects[o];
    AUTOMOMA_ASSIGN_OR_RETURN(const SceneElement* element,
                              FindObjectElement(scene, object, where_));
    const ObjectDescription& description = *element->object;
    AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<int> grasps,
                              ListedGrasps(description, object, where_));
    const bool fixed_below_root =
        !description.is_rigid() && description.fixed_link != description.tree.root_link;
    for (int t = 0; t < static_cast<int>(object.tasks.size()); ++t) {
      const JobTask& task = object.tasks[t];
      const std::string task_where =
          task.line > 0 ? absl::StrCat(where_, ":", task.line, ": task '", task.name, "'")
                        : absl::StrCat(where_, ": task '", task.name, "'");
      AUTOMOMA_ASSIGN_OR_RETURN(const TaskTarget target,
                                CheckTaskGoal(scene, *element, task, task_where));
      if (task.grasp_switch) {
        if (fixed_below_root) {
          // The transition's static object is placed by its root frame
          // (GraspSwitchWorld), which moves with the task joints when they
          // lie between the root and the world-fixed link.
          return absl::UnimplementedError(absl::StrCat(
              task_where, ": grasp_switch needs the object fixed to the world at its root link; '",
              description.name, "' is fixed at '", description.fixed_link, "' (root '",
              description.tree.root_link, "')"));
        }
        AUTOMOMA_RETURN_IF_ERROR(CheckSwitchGrasps(description, grasps, task_where));
        AUTOMOMA_RETURN_IF_ERROR(AddUnit(s, o, t, grasps, kSwitchGraspId, target));
        continue;
      }
      for (const int g : grasps)
        AUTOMOMA_RETURN_IF_ERROR(AddUnit(s, o, t, {g}, description.grasps[g].name, target));
    }
    return absl::OkStatus();
  }

 private:
  absl::Status AddUnit(int s, int o, int t, std::vector<int> unit_grasps,
                       const std::string& grasp_name, const TaskTarget& target) {
    const std::string& scene = out_.scenes[s]->name;
    const JobObject& object = job_.objects[o];
    const JobTask& task = object.tasks[t];
    JobUnit unit;
    unit.index = static_cast<int>(out_.units.size());
    unit.scene = s;
    unit.object = o;
    unit.grasp = unit_grasps[0];
    unit.grasps = std::move(unit_grasps);
    unit.grasp_switch = task.grasp_switch;
    unit.task = t;
    unit.id = absl::StrCat(scene, "__", object.element, "__", grasp_name, "__", task.name);
    unit.seed = UnitSeed(job_.seed, scene, object.element, grasp_name, task.name);
    unit.goal_object_pose = target.goal_pose;
    unit.start_object_pose = target.start_pose;
    if (!ids_.insert(unit.id).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(where_, ": unit '", unit.id, "' is listed twice"));
    }
    out_.units.push_back(std::move(unit));
    return absl::OkStatus();
  }

  const JobConfig& job_;
  const std::string& where_;
  ValidatedJob& out_;
  std::set<std::string> ids_;
};

// The output folder's nearest existing ancestor must pass the resolver: the
// folders below it are created, so they cannot be links that escape it.
absl::Status CheckOutputDirectory(const std::string& dir, const FileResolver* files,
                                  const std::string& where) {
  if (files == nullptr) return absl::OkStatus();
  const absl::StatusOr<fs::path> resolved =
      files->Resolve(ExistingAncestor(fs::absolute(dir)), "output directory");
  if (!resolved.ok()) {
    return absl::Status(resolved.status().code(), absl::StrCat(where, ": output directory '", dir,
                                                               "': ", resolved.status().message()));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<ValidatedJob> ValidateJob(const JobConfig& job, const FileResolver* files) {
  ValidatedJob out;
  out.config = job;
  const std::string where = job.source.empty() ? std::string("job") : job.source;
  if (job.format != "hdf5") {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": unsupported output format '", job.format, "'"));
  }
  AUTOMOMA_RETURN_IF_ERROR(LoadJobInputs(job, files, where, out));
  UnitEnumerator units(job, where, out);
  for (int s = 0; s < static_cast<int>(out.scenes.size()); ++s) {
    for (int o = 0; o < static_cast<int>(job.objects.size()); ++o)
      AUTOMOMA_RETURN_IF_ERROR(units.AddObject(s, o));
  }
  AUTOMOMA_RETURN_IF_ERROR(CheckOutputDirectory(job.output_dir, files, where));
  auto output = OutputDir::Open(job.output_dir, /*create=*/true, files);
  if (!output.ok()) {
    return absl::Status(output.status().code(),
                        absl::StrCat(where, ": ", output.status().message()));
  }
  AUTOMOMA_RETURN_IF_ERROR(output->ProbeWritable());
  out.output = std::make_shared<const OutputDir>(*std::move(output));
  return out;
}

absl::Status PrepareOutputDirectory(const std::string& dir) {
  AUTOMOMA_ASSIGN_OR_RETURN(const OutputDir opened, OutputDir::Open(dir, /*create=*/true));
  return opened.ProbeWritable();
}

uint64_t UnitSeed(uint64_t job_seed, const std::string& scene, const std::string& element,
                  const std::string& grasp, const std::string& task) {
  const std::string hex = Sha256Hex(
      absl::StrCat("automoma-unit|", job_seed, "|", scene, "|", element, "|", grasp, "|", task));
  uint64_t seed = 0;
  for (int i = 0; i < 16; ++i) {
    const char c = hex[i];
    seed = (seed << 4) | static_cast<uint64_t>(c <= '9' ? c - '0' : c - 'a' + 10);
  }
  return seed;
}

uint64_t ItemSeed(uint64_t unit_seed, int item) {
  return MixSeed(unit_seed, static_cast<uint64_t>(item));
}

}  // namespace automoma
