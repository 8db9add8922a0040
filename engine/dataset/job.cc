#include "engine/dataset/job.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/sha256.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/model.h"
#include "engine/objects/object_config.h"
#include "engine/tasks/object_pose_goal.h"  // kPlanarGoal*Tolerance (header-only constants)

namespace automoma {
namespace {

namespace fs = std::filesystem;

class JobParser {
 public:
  JobParser(std::string origin, std::string base_dir) : origin_(std::move(origin)), base_dir_(std::move(base_dir)) {}

  absl::Status Error(const YAML::Node& node, const std::string& what) const {
    return absl::InvalidArgumentError(absl::StrCat(origin_, ":", node.Mark().line + 1, ": ", what));
  }

  absl::Status CheckKeys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& where) const {
    if (!map.IsMap()) return Error(map, absl::StrCat(where, " must be a map"));
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        return Error(kv.first, absl::StrCat("unknown key '", key, "' in ", where, " (allowed: ",
                                            absl::StrJoin(allowed, ", "), ")"));
      }
    }
    return absl::OkStatus();
  }

  absl::StatusOr<std::string> String(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) return Error(node, absl::StrCat("'", key, "' must be a string"));
    return node.as<std::string>();
  }

  absl::StatusOr<std::string> Path(const YAML::Node& node, const std::string& key) const {
    AUTOMOMA_ASSIGN_OR_RETURN(std::string text, String(node, key));
    if (text.empty()) return Error(node, absl::StrCat("'", key, "' is empty"));
    fs::path p(text);
    if (p.is_relative()) p = fs::path(base_dir_) / p;
    return p.lexically_normal().string();
  }

  absl::StatusOr<double> Number(const YAML::Node& node, const std::string& key) const {
    double value = 0;
    if (!node.IsScalar() || !absl::SimpleAtod(node.Scalar(), &value) || !std::isfinite(value)) {
      return Error(node, absl::StrCat("'", key, "' must be a finite number"));
    }
    return value;
  }

  absl::StatusOr<double> Positive(const YAML::Node& node, const std::string& key) const {
    AUTOMOMA_ASSIGN_OR_RETURN(const double value, Number(node, key));
    if (value <= 0) return Error(node, absl::StrCat("'", key, "' must be > 0, got ", node.Scalar()));
    return value;
  }

  absl::StatusOr<int> PositiveInt(const YAML::Node& node, const std::string& key) const {
    int value = 0;
    if (!node.IsScalar() || !absl::SimpleAtoi(node.Scalar(), &value) || value < 1) {
      return Error(node, absl::StrCat("'", key, "' must be an integer ≥ 1"));
    }
    return value;
  }

  // Only the literals true / false (YAML's yes/on/1 are not booleans here).
  absl::StatusOr<bool> Bool(const YAML::Node& node, const std::string& key) const {
    if (node.IsScalar() && (node.Scalar() == "true" || node.Scalar() == "false")) return node.Scalar() == "true";
    return Error(node, absl::StrCat("'", key, "' must be true or false"));
  }

  absl::StatusOr<std::map<std::string, double>> JointMap(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) return Error(node, absl::StrCat("'", key, "' must be a map joint: value"));
    std::map<std::string, double> out;
    for (const auto& kv : node) {
      const std::string joint = kv.first.as<std::string>();
      AUTOMOMA_ASSIGN_OR_RETURN(out[joint], Number(kv.second, absl::StrCat(key, ".", joint)));
    }
    return out;
  }

  // {xyz: [x, y, z], rpy: [r, p, y]} or {xyz, yaw}; every key optional.
  absl::StatusOr<JobPose> Pose(const YAML::Node& node, const std::string& key) const {
    AUTOMOMA_RETURN_IF_ERROR(CheckKeys(node, {"xyz", "rpy", "yaw"}, key));
    JobPose pose;
    auto triple = [&](const char* name, Eigen::Vector3d& out) -> absl::Status {
      const YAML::Node v = node[name];
      if (!v.IsSequence() || v.size() != 3) {
        return Error(v, absl::StrCat("'", key, ".", name, "' must be a list of 3 numbers"));
      }
      for (int i = 0; i < 3; ++i) {
        AUTOMOMA_ASSIGN_OR_RETURN(out[i], Number(v[i], absl::StrCat(key, ".", name, "[", i, "]")));
      }
      return absl::OkStatus();
    };
    if (node["xyz"]) AUTOMOMA_RETURN_IF_ERROR(triple("xyz", pose.xyz));
    if (node["rpy"] && node["yaw"]) {
      return Error(node["yaw"], absl::StrCat("'", key, "' has both 'rpy' and 'yaw': give one"));
    }
    if (node["rpy"]) AUTOMOMA_RETURN_IF_ERROR(triple("rpy", pose.rpy));
    if (node["yaw"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(pose.rpy[2], Number(node["yaw"], absl::StrCat(key, ".yaw")));
    }
    return pose;
  }

  absl::StatusOr<JobTask> Task(const YAML::Node& node) const {
    AUTOMOMA_RETURN_IF_ERROR(
        CheckKeys(node, {"name", "start", "goal", "goal_offset", "goal_pose", "grasp_switch"}, "task"));
    JobTask task;
    task.line = node.Mark().line + 1;
    if (!node["name"]) return Error(node, "task needs a 'name'");
    AUTOMOMA_ASSIGN_OR_RETURN(task.name, String(node["name"], "name"));
    if (node["start"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(task.start, JointMap(node["start"], "start"));
    }
    // Exactly one goal key; the second one found is the error's line.
    std::vector<std::string> goal_keys;
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (key == "goal" || key == "goal_offset" || key == "goal_pose") {
        goal_keys.push_back(key);
        if (goal_keys.size() > 1) {
          return Error(kv.first, absl::StrCat("task '", task.name, "' has both '", goal_keys[0], "' and '", key,
                                              "': give exactly one of goal / goal_offset / goal_pose"));
        }
      }
    }
    if (goal_keys.empty()) {
      return Error(node, absl::StrCat("task '", task.name,
                                      "' needs one of 'goal' (joint values), 'goal_offset' or 'goal_pose'"));
    }
    if (node["goal"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(task.goal, JointMap(node["goal"], "goal"));
      if (task.goal.empty()) return Error(node["goal"], absl::StrCat("task '", task.name, "' has an empty goal"));
    } else if (node["goal_offset"]) {
      task.kind = JobTaskKind::kPoseOffset;
      AUTOMOMA_ASSIGN_OR_RETURN(task.goal_pose, Pose(node["goal_offset"], "goal_offset"));
    } else {
      task.kind = JobTaskKind::kPose;
      AUTOMOMA_ASSIGN_OR_RETURN(task.goal_pose, Pose(node["goal_pose"], "goal_pose"));
    }
    if (node["grasp_switch"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(task.grasp_switch, Bool(node["grasp_switch"], "grasp_switch"));
    }
    return task;
  }

  absl::StatusOr<JobObject> Object(const YAML::Node& node) const {
    AUTOMOMA_RETURN_IF_ERROR(CheckKeys(node, {"element", "grasps", "tasks"}, "object"));
    JobObject object;
    if (!node["element"]) return Error(node, "object needs an 'element' (scene element name)");
    AUTOMOMA_ASSIGN_OR_RETURN(object.element, String(node["element"], "element"));
    if (const YAML::Node grasps = node["grasps"]) {
      if (!grasps.IsSequence()) return Error(grasps, "'grasps' must be a list of grasp names or indices");
      for (const auto& g : grasps) {
        AUTOMOMA_ASSIGN_OR_RETURN(std::string name, String(g, "grasps[]"));
        object.grasps.push_back(std::move(name));
      }
    }
    const YAML::Node tasks = node["tasks"];
    if (!tasks || !tasks.IsSequence() || tasks.size() == 0) {
      return Error(node, absl::StrCat("object '", object.element, "' needs a non-empty 'tasks' list"));
    }
    std::set<std::string> names;
    for (const auto& t : tasks) {
      AUTOMOMA_ASSIGN_OR_RETURN(JobTask task, Task(t));
      if (!names.insert(task.name).second) return Error(t, absl::StrCat("duplicate task name '", task.name, "'"));
      object.tasks.push_back(std::move(task));
    }
    return object;
  }

  absl::StatusOr<JobConfig> Job(const YAML::Node& root) const {
    AUTOMOMA_RETURN_IF_ERROR(CheckKeys(root,
                                       {"name", "robot", "scenes", "objects", "trajectories_per_unit", "ik",
                                        "validation", "seed", "output"},
                                       "job"));
    JobConfig job;
    if (root["name"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(job.name, String(root["name"], "name"));
    } else {
      job.name = fs::path(origin_).stem().string();
    }
    if (!root["robot"]) return Error(root, "job needs a 'robot' (robot config file)");
    AUTOMOMA_ASSIGN_OR_RETURN(job.robot, Path(root["robot"], "robot"));
    const YAML::Node scenes = root["scenes"];
    if (!scenes || !scenes.IsSequence() || scenes.size() == 0) return Error(root, "job needs a non-empty 'scenes' list");
    for (const auto& s : scenes) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::string path, Path(s, "scenes[]"));
      job.scenes.push_back(std::move(path));
    }
    const YAML::Node objects = root["objects"];
    if (!objects || !objects.IsSequence() || objects.size() == 0) {
      return Error(root, "job needs a non-empty 'objects' list");
    }
    for (const auto& o : objects) {
      AUTOMOMA_ASSIGN_OR_RETURN(JobObject object, Object(o));
      job.objects.push_back(std::move(object));
    }
    if (root["trajectories_per_unit"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(job.trajectories_per_unit,
                                PositiveInt(root["trajectories_per_unit"], "trajectories_per_unit"));
    }
    if (const YAML::Node ik = root["ik"]) {
      AUTOMOMA_RETURN_IF_ERROR(CheckKeys(ik, {"seeds", "clusters"}, "ik"));
      if (ik["seeds"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(job.ik_seeds, PositiveInt(ik["seeds"], "ik.seeds"));
      }
      if (ik["clusters"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(job.ik_clusters, PositiveInt(ik["clusters"], "ik.clusters"));
      }
    }
    if (const YAML::Node v = root["validation"]) {
      AUTOMOMA_RETURN_IF_ERROR(CheckKeys(v, {"max_position_drift", "max_rotation_drift"}, "validation"));
      if (v["max_position_drift"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(job.max_position_drift,
                                  Positive(v["max_position_drift"], "validation.max_position_drift"));
      }
      if (v["max_rotation_drift"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(job.max_rotation_drift,
                                  Positive(v["max_rotation_drift"], "validation.max_rotation_drift"));
      }
    }
    if (const YAML::Node seed = root["seed"]) {
      uint64_t value = 0;
      if (!seed.IsScalar() || !absl::SimpleAtoi(seed.Scalar(), &value)) {
        return Error(seed, "'seed' must be an unsigned 64-bit integer");
      }
      job.seed = value;
    }
    const YAML::Node output = root["output"];
    if (!output) return Error(root, "job needs 'output: {dir: ...}'");
    AUTOMOMA_RETURN_IF_ERROR(CheckKeys(output, {"dir", "format"}, "output"));
    if (!output["dir"]) return Error(output, "'output' needs a 'dir'");
    AUTOMOMA_ASSIGN_OR_RETURN(job.output_dir, Path(output["dir"], "output.dir"));
    if (output["format"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(job.format, String(output["format"], "output.format"));
      if (job.format != "hdf5") {
        return Error(output["format"], absl::StrCat("unsupported output format '", job.format, "' (only hdf5)"));
      }
    }
    return job;
  }

 private:
  std::string origin_;
  std::string base_dir_;
};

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

}  // namespace

Eigen::Isometry3d JobPose::ToIsometry() const { return PoseFromXyzRpy(xyz, rpy); }

const char* JobTaskKindName(JobTaskKind kind) {
  switch (kind) {
    case JobTaskKind::kJoints: return "joints";
    case JobTaskKind::kPoseOffset: return "pose_offset";
    case JobTaskKind::kPose: return "pose";
  }
  return "?";
}

absl::StatusOr<Eigen::Isometry3d> ObjectFixedLinkPose(const SceneElement& element) {
  const ObjectDescription& object = *element.object;
  if (object.is_rigid() || object.fixed_link == object.tree.root_link) return element.X_WE;
  AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(object.tree));
  Eigen::VectorXd q = NeutralConfiguration(model);
  for (const auto& [joint, value] : element.joint_values) {
    const int i = model.DofIndex(joint);
    if (i >= 0) q[i] = value;
  }
  Data data(model);
  ForwardKinematics(model, data, q, element.X_WE);
  const int fixed = model.LinkIndex(object.fixed_link);
  if (fixed < 0) {
    return absl::InternalError(absl::StrCat("object '", object.name, "' has no link '", object.fixed_link, "'"));
  }
  return data.X_WL[fixed];
}

absl::Status PrepareOutputDirectory(const std::string& dir) {
  std::error_code ec;
  const fs::path existing = ExistingAncestor(dir);
  if (!fs::is_directory(existing, ec)) {
    return absl::FailedPreconditionError(absl::StrCat("output directory '", dir, "' cannot be created: '",
                                                      existing.string(), "' is not a directory"));
  }
  fs::create_directories(dir, ec);
  if (ec) {
    return absl::FailedPreconditionError(
        absl::StrCat("output directory '", dir, "' cannot be created: ", ec.message()));
  }
  // access() says yes to root for everything; a probe file tells the truth.
  const fs::path probe = fs::path(dir) / absl::StrCat(".write-probe-", ::getpid());
  {
    std::ofstream out(probe);
    if (!out || !(out << "probe") || !out.flush()) {
      return absl::FailedPreconditionError(absl::StrCat("output directory '", dir, "' is not writable"));
    }
  }
  fs::remove(probe, ec);
  return absl::OkStatus();
}

namespace {

// Index of a grasp given by name or decimal index.
absl::StatusOr<int> FindGrasp(const ObjectDescription& object, const std::string& grasp, const std::string& where) {
  for (size_t i = 0; i < object.grasps.size(); ++i) {
    if (object.grasps[i].name == grasp) return static_cast<int>(i);
  }
  int index = -1;
  if (absl::SimpleAtoi(grasp, &index) && index >= 0 && index < static_cast<int>(object.grasps.size())) return index;
  std::vector<std::string> names;
  for (const auto& g : object.grasps) names.push_back(g.name);
  return absl::NotFoundError(absl::StrCat(where, ": object '", object.name, "' has no grasp '", grasp,
                                          "' (grasps: ", absl::StrJoin(names, ", "), ")"));
}

absl::Status CheckJointValues(const ObjectDescription& object, const std::map<std::string, double>& values,
                              const std::string& what, const std::string& where) {
  for (const auto& [joint_name, value] : values) {
    const bool is_task = std::find(object.task_joints.begin(), object.task_joints.end(), joint_name) !=
                         object.task_joints.end();
    if (!is_task) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": ", what, " joint '", joint_name,
                                                     "' is not a task joint of object '", object.name, "' (task joints: ",
                                                     absl::StrJoin(object.task_joints, ", "), ")"));
    }
    const JointDescription* joint = object.tree.FindJoint(joint_name);
    if (joint != nullptr && joint->type != JointType::kContinuous && joint->limits) {
      if (value < joint->limits->lower || value > joint->limits->upper) {
        return absl::OutOfRangeError(absl::StrCat(where, ": ", what, " ", joint_name, " = ", FormatValue(value),
                                                  " is outside [", FormatValue(joint->limits->lower), ", ",
                                                  FormatValue(joint->limits->upper), "] of object '", object.name,
                                                  "'"));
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
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": grasp_switch needs at least two grasps to switch between; ",
        object.grasps.size() > 1 ? "the job lists " : "the object has ", grasps.size(), " for object '", object.name,
        "' (", absl::StrJoin(names, ", "), ")"));
  }
  for (const int g : grasps) {
    if (object.grasps[g].link != object.grasps[grasps[0]].link) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": grasp_switch needs grasps on one link; '",
                                                     object.grasps[grasps[0]].name, "' holds '",
                                                     object.grasps[grasps[0]].link, "', '", object.grasps[g].name,
                                                     "' holds '", object.grasps[g].link, "'"));
    }
  }
  return absl::OkStatus();
}

const char* ConstraintName(ObjectConstraint c) {
  switch (c) {
    case ObjectConstraint::kFixed: return "fixed";
    case ObjectConstraint::kPlanar: return "planar";
    case ObjectConstraint::kFree: return "free";
  }
  return "?";
}

// A pose task's target X_WF* against the placement X_WF0 (header comment):
// the object must move (planar / free), a planar target stays on the plane
// (tasks::CheckObjectPoseGoal's measure and tolerances), and it must differ
// from the placement.
absl::Status CheckPoseTarget(const ObjectDescription& object, const std::string& element,
                             const Eigen::Isometry3d& X_WF0, const Eigen::Isometry3d& X_WF, const std::string& where) {
  if (object.constraint == ObjectConstraint::kFixed) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": an object-pose goal needs an object that moves (constraint planar or free); object '", object.name,
        "' (element '", element, "') has constraint fixed: give joint values with 'goal'"));
  }
  if (!X_WF.matrix().allFinite()) return absl::InvalidArgumentError(absl::StrCat(where, ": the target is not finite"));
  if (object.constraint == ObjectConstraint::kPlanar) {
    const double dz = std::abs(X_WF.translation().z() - X_WF0.translation().z());
    const Eigen::Vector3d c = X_WF0.linear().transpose().col(2), c_goal = X_WF.linear().transpose().col(2);
    const double tilt = std::acos(std::clamp(c.dot(c_goal), -1.0, 1.0));
    if (dz > tasks::kPlanarGoalPositionTolerance || tilt > tasks::kPlanarGoalRotationTolerance) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": the target leaves the plane of planar object '", object.name, "' (element '", element,
          "'): height off by ", FormatValue(dz), " m, tilt ", FormatValue(tilt), " rad (tolerances ",
          FormatValue(tasks::kPlanarGoalPositionTolerance), " m, ", FormatValue(tasks::kPlanarGoalRotationTolerance),
          " rad; only x, y and yaw may change)"));
    }
  }
  const double dp = (X_WF.translation() - X_WF0.translation()).norm();
  const double dr = Eigen::AngleAxisd(X_WF0.linear().transpose() * X_WF.linear()).angle();
  if (dp < 1e-9 && dr < 1e-9) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": the target equals the element's placement"));
  }
  return absl::OkStatus();
}

void AppendFileDigest(nlohmann::json& j, const std::string& key, const std::string& path) {
  auto digest = Sha256File(path);
  j[key] = {{"path", fs::path(path).filename().string()}, {"sha256", digest.ok() ? *digest : "unreadable"}};
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

absl::StatusOr<JobConfig> ParseJob(const std::string& yaml_text, const std::string& base_dir,
                                   const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(origin, ":", e.mark.line + 1, ": ", e.msg));
  }
  JobParser parser(origin, base_dir);
  try {
    AUTOMOMA_ASSIGN_OR_RETURN(JobConfig job, parser.Job(root));
    job.source = origin;
    return job;
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(origin, ":", e.mark.line + 1, ": ", e.msg));
  }
}

absl::StatusOr<JobConfig> LoadJob(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read job file '", path, "'"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string base_dir = fs::absolute(path).parent_path().string();
  return ParseJob(text.str(), base_dir, path);
}

absl::StatusOr<ValidatedJob> ValidateJob(const JobConfig& job) {
  ValidatedJob out;
  out.config = job;
  const std::string where = job.source.empty() ? std::string("job") : job.source;
  if (job.format != "hdf5") {
    return absl::InvalidArgumentError(absl::StrCat(where, ": unsupported output format '", job.format, "'"));
  }
  {
    std::error_code ec;
    if (!fs::is_regular_file(job.robot, ec)) {
      return absl::NotFoundError(absl::StrCat(where, ": robot file '", job.robot, "' does not exist"));
    }
    auto robot = LoadRobotConfig(job.robot);
    if (!robot.ok()) {
      return absl::Status(robot.status().code(),
                          absl::StrCat(where, ": robot '", job.robot, "': ", robot.status().message()));
    }
    out.robot = std::make_shared<const RobotDescription>(*std::move(robot));
  }
  for (const std::string& path : job.scenes) {
    auto scene = LoadScene(path);
    if (!scene.ok()) {
      return absl::Status(scene.status().code(),
                          absl::StrCat(where, ": scene '", path, "': ", scene.status().message()));
    }
    out.scenes.push_back(std::make_shared<const SceneDescription>(*std::move(scene)));
  }
  std::set<std::string> scene_names;
  for (const auto& scene : out.scenes) {
    if (!scene_names.insert(scene->name).second) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": two scenes are named '", scene->name, "'"));
    }
  }
  std::set<std::string> ids;
  for (int s = 0; s < static_cast<int>(out.scenes.size()); ++s) {
    const SceneDescription& scene = *out.scenes[s];
    for (int o = 0; o < static_cast<int>(job.objects.size()); ++o) {
      const JobObject& object = job.objects[o];
      const SceneElement* element = scene.FindElement(object.element);
      if (element == nullptr) {
        return absl::NotFoundError(absl::StrCat(where, ": scene '", scene.name, "' (", scene.source_path,
                                                ") has no element '", object.element, "'"));
      }
      if (element->type != SceneElement::Type::kObject || !element->object) {
        return absl::InvalidArgumentError(absl::StrCat(where, ": element '", object.element, "' of scene '",
                                                       scene.name, "' is not an object"));
      }
      const ObjectDescription& description = *element->object;
      const bool fixed_below_root = !description.is_rigid() && description.fixed_link != description.tree.root_link;
      if (description.grasps.empty()) {
        return absl::FailedPreconditionError(
            absl::StrCat(where, ": object '", description.name, "' (element '", object.element, "') has no grasps"));
      }
      std::vector<int> grasps;
      if (object.grasps.empty()) {
        for (int g = 0; g < static_cast<int>(description.grasps.size()); ++g) grasps.push_back(g);
      } else {
        for (const std::string& g : object.grasps) {
          AUTOMOMA_ASSIGN_OR_RETURN(const int index, FindGrasp(description, g, where));
          grasps.push_back(index);
        }
      }
      for (int t = 0; t < static_cast<int>(object.tasks.size()); ++t) {
        const JobTask& task = object.tasks[t];
        const std::string task_where =
            task.line > 0 ? absl::StrCat(where, ":", task.line, ": task '", task.name, "'")
                          : absl::StrCat(where, ": task '", task.name, "'");
        AUTOMOMA_RETURN_IF_ERROR(CheckJointValues(description, task.start, "start", task_where));
        std::optional<Eigen::Isometry3d> goal_pose, start_pose;
        if (task.is_pose()) {
          if (task.grasp_switch) {
            return absl::UnimplementedError(
                absl::StrCat(task_where, ": grasp_switch is for joint-value goals, not object-pose goals"));
          }
          AUTOMOMA_ASSIGN_OR_RETURN(start_pose, ObjectFixedLinkPose(*element));
          goal_pose = task.kind == JobTaskKind::kPoseOffset ? *start_pose * task.goal_pose.ToIsometry()
                                                            : task.goal_pose.ToIsometry();
          AUTOMOMA_RETURN_IF_ERROR(
              CheckPoseTarget(description, object.element, *start_pose, *goal_pose,
                              absl::StrCat(task_where, " in scene '", scene.name, "'")));
        } else {
          if (description.task_joints.empty()) {
            return absl::InvalidArgumentError(absl::StrCat(
                task_where, ": object '", description.name, "' (constraint ", ConstraintName(description.constraint),
                ") has no task joints, so a joint-value 'goal' means nothing: use 'goal_offset' or 'goal_pose'"));
          }
          AUTOMOMA_RETURN_IF_ERROR(CheckJointValues(description, task.goal, "goal", task_where));
          bool moves = false;
          for (const auto& [joint, goal] : task.goal) {
            auto it = task.start.find(joint);
            const double start = it != task.start.end() ? it->second : element->joint_values.at(joint);
            if (std::abs(goal - start) > 1e-9) moves = true;
          }
          if (!moves) {
            return absl::InvalidArgumentError(absl::StrCat(task_where, ": the goal equals the start state"));
          }
        }
        auto add_unit = [&](std::vector<int> unit_grasps, const std::string& grasp_name) -> absl::Status {
          JobUnit unit;
          unit.index = static_cast<int>(out.units.size());
          unit.scene = s;
          unit.object = o;
          unit.grasp = unit_grasps[0];
          unit.grasps = std::move(unit_grasps);
          unit.grasp_switch = task.grasp_switch;
          unit.task = t;
          unit.id = absl::StrCat(scene.name, "__", object.element, "__", grasp_name, "__", task.name);
          unit.seed = UnitSeed(job.seed, scene.name, object.element, grasp_name, task.name);
          unit.goal_object_pose = goal_pose;
          unit.start_object_pose = start_pose;
          if (!ids.insert(unit.id).second) {
            return absl::InvalidArgumentError(absl::StrCat(where, ": unit '", unit.id, "' is listed twice"));
          }
          out.units.push_back(std::move(unit));
          return absl::OkStatus();
        };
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
          AUTOMOMA_RETURN_IF_ERROR(add_unit(grasps, kSwitchGraspId));
          continue;
        }
        for (const int g : grasps) AUTOMOMA_RETURN_IF_ERROR(add_unit({g}, description.grasps[g].name));
      }
    }
  }
  AUTOMOMA_RETURN_IF_ERROR(PrepareOutputDirectory(job.output_dir));
  return out;
}

uint64_t UnitSeed(uint64_t job_seed, const std::string& scene, const std::string& element, const std::string& grasp,
                  const std::string& task) {
  const std::string hex = Sha256Hex(absl::StrCat("automoma-unit|", job_seed, "|", scene, "|", element, "|", grasp,
                                                 "|", task));
  uint64_t seed = 0;
  for (int i = 0; i < 16; ++i) {
    const char c = hex[i];
    seed = (seed << 4) | static_cast<uint64_t>(c <= '9' ? c - '0' : c - 'a' + 10);
  }
  return seed;
}

uint64_t ItemSeed(uint64_t unit_seed, int item) {
  return SplitMix64(unit_seed + static_cast<uint64_t>(item + 1) * 0x9E3779B97F4A7C15ull);
}

std::string JobHash(const JobConfig& job) {
  nlohmann::json j;
  j["name"] = job.name;
  AppendFileDigest(j, "robot", job.robot);
  j["scenes"] = nlohmann::json::array();
  for (const auto& s : job.scenes) {
    nlohmann::json e;
    AppendFileDigest(e, "scene", s);
    j["scenes"].push_back(e);
  }
  j["objects"] = nlohmann::json::array();
  for (const auto& o : job.objects) {
    nlohmann::json oj = {{"element", o.element}, {"grasps", o.grasps}, {"tasks", nlohmann::json::array()}};
    for (const auto& t : o.tasks) {
      nlohmann::json tj = {{"name", t.name}, {"start", t.start}, {"goal", t.goal}};
      if (t.grasp_switch) tj["grasp_switch"] = true;  // absent when false: older hashes stay valid
      if (t.is_pose()) {  // absent on joint tasks: older hashes stay valid
        tj["goal"] = nullptr;
        tj[t.kind == JobTaskKind::kPoseOffset ? "goal_offset" : "goal_pose"] = {
            {"xyz", {t.goal_pose.xyz.x(), t.goal_pose.xyz.y(), t.goal_pose.xyz.z()}},
            {"rpy", {t.goal_pose.rpy.x(), t.goal_pose.rpy.y(), t.goal_pose.rpy.z()}}};
      }
      oj["tasks"].push_back(tj);
    }
    j["objects"].push_back(oj);
  }
  j["trajectories_per_unit"] = job.trajectories_per_unit;
  j["ik"] = {{"seeds", job.ik_seeds}, {"clusters", job.ik_clusters}};
  j["validation"] = {{"max_position_drift", job.max_position_drift}, {"max_rotation_drift", job.max_rotation_drift}};
  j["seed"] = job.seed;
  j["format"] = job.format;
  return Sha256Hex(j.dump());
}

}  // namespace automoma
