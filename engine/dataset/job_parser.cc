// Job YAML → JobConfig (ParseJob, LoadJob), and the job's canonical hash.
// Checks syntax, types and ranges only; job_validation.cc loads what the job names.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "absl/strings/str_cat.h"
#include "engine/common/file_access.h"
#include "engine/common/limits.h"
#include "engine/common/sha256.h"
#include "engine/common/status_macros.h"
#include "engine/common/yaml_reader.h"
#include "engine/dataset/job.h"
#include "engine/objects/object_config.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

// Keys are the value's own name in its map ("seeds", "goal_offset"): the
// line tells which object or task it belongs to.
class JobParser {
 public:
  JobParser(const std::string& origin, std::string base_dir)
      : yaml_(origin), base_dir_(std::move(base_dir)) {}

  absl::StatusOr<JobConfig> Job(const YAML::Node& root) const {
    AUTOMOMA_RETURN_IF_ERROR(
        yaml_.CheckKeys(root, "",
                        {"name", "robot", "scenes", "objects", "trajectories_per_unit", "ik",
                         "validation", "seed", "output"}));
    JobConfig job;
    if (root["name"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(job.name, yaml_.String(root["name"], "name"));
    } else {
      job.name = fs::path(yaml_.source()).stem().string();
    }
    if (!root["robot"]) return yaml_.Error(root, "", "job needs a 'robot' (robot config file)");
    AUTOMOMA_ASSIGN_OR_RETURN(job.robot, Path(root["robot"], "robot"));
    const YAML::Node scenes = root["scenes"];
    if (!scenes || !scenes.IsSequence() || scenes.size() == 0) {
      return yaml_.Error(root, "", "job needs a non-empty 'scenes' list");
    }
    for (const auto& s : scenes) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::string path, Path(s, "scenes[]"));
      job.scenes.push_back(std::move(path));
    }
    const YAML::Node objects = root["objects"];
    if (!objects || !objects.IsSequence() || objects.size() == 0) {
      return yaml_.Error(root, "", "job needs a non-empty 'objects' list");
    }
    for (const auto& o : objects) {
      AUTOMOMA_ASSIGN_OR_RETURN(JobObject object, Object(o));
      job.objects.push_back(std::move(object));
    }
    AUTOMOMA_RETURN_IF_ERROR(Settings(root, job));
    AUTOMOMA_RETURN_IF_ERROR(Output(root, job));
    return job;
  }

 private:
  absl::StatusOr<std::string> Path(const YAML::Node& node, const std::string& key) const {
    AUTOMOMA_ASSIGN_OR_RETURN(std::string text, yaml_.String(node, key));
    if (text.empty()) return yaml_.Error(node, key, "is empty");
    fs::path p(text);
    if (p.is_relative()) p = fs::path(base_dir_) / p;
    return p.lexically_normal().string();
  }

  absl::StatusOr<std::map<std::string, double>> JointMap(const YAML::Node& node,
                                                         const std::string& key) const {
    if (!node.IsMap()) return yaml_.Error(node, key, "expected a map joint: value");
    return yaml_.DoubleMap(node, key);
  }

  // {xyz: [x, y, z], rpy: [r, p, y]} or {xyz, yaw}; every key optional.
  absl::StatusOr<JobPose> Pose(const YAML::Node& node, const std::string& key) const {
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(node, key, {"xyz", "rpy", "yaw"}));
    JobPose pose;
    auto triple = [&](const char* name, Eigen::Vector3d& out) -> absl::Status {
      const YAML::Node v = node[name];
      const std::string where = YamlReader::Join(key, name);
      if (!v.IsSequence() || v.size() != 3) {
        return yaml_.Error(v, key, absl::StrCat("'", where, "' must be a list of 3 numbers"));
      }
      for (int i = 0; i < 3; ++i) {
        AUTOMOMA_ASSIGN_OR_RETURN(out[i], yaml_.Double(v[i], absl::StrCat(where, "[", i, "]")));
      }
      return absl::OkStatus();
    };
    if (node["xyz"]) AUTOMOMA_RETURN_IF_ERROR(triple("xyz", pose.xyz));
    if (node["rpy"] && node["yaw"]) {
      return yaml_.Error(node["yaw"], key,
                         absl::StrCat("'", key, "' has both 'rpy' and 'yaw': give one"));
    }
    if (node["rpy"]) AUTOMOMA_RETURN_IF_ERROR(triple("rpy", pose.rpy));
    if (node["yaw"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(pose.rpy[2],
                                yaml_.Double(node["yaw"], YamlReader::Join(key, "yaw")));
    }
    return pose;
  }

  absl::StatusOr<JobTask> Task(const YAML::Node& node) const {
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(
        node, "task", {"name", "start", "goal", "goal_offset", "goal_pose", "grasp_switch"}));
    JobTask task;
    task.line = YamlReader::Line(node);
    if (!node["name"]) return yaml_.Error(node, "task", "task needs a 'name'");
    AUTOMOMA_ASSIGN_OR_RETURN(task.name, yaml_.String(node["name"], "name"));
    if (node["start"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(task.start, JointMap(node["start"], "start"));
    }
    // Exactly one goal key; the second one found is the error's line.
    std::vector<std::string> goal_keys;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (key == "goal" || key == "goal_offset" || key == "goal_pose") {
        goal_keys.push_back(key);
        if (goal_keys.size() > 1) {
          return yaml_.Error(
              kv.first, key,
              absl::StrCat("task '", task.name, "' has both '", goal_keys[0], "' and '", key,
                           "': give exactly one of goal / goal_offset / goal_pose"));
        }
      }
    }
    if (goal_keys.empty()) {
      return yaml_.Error(
          node, "task",
          absl::StrCat("task '", task.name,
                       "' needs one of 'goal' (joint values), 'goal_offset' or 'goal_pose'"));
    }
    if (node["goal"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(task.goal, JointMap(node["goal"], "goal"));
      if (task.goal.empty()) {
        return yaml_.Error(node["goal"], "goal",
                           absl::StrCat("task '", task.name, "' has an empty goal"));
      }
    } else if (node["goal_offset"]) {
      task.kind = JobTaskKind::kPoseOffset;
      AUTOMOMA_ASSIGN_OR_RETURN(task.goal_pose, Pose(node["goal_offset"], "goal_offset"));
    } else {
      task.kind = JobTaskKind::kPose;
      AUTOMOMA_ASSIGN_OR_RETURN(task.goal_pose, Pose(node["goal_pose"], "goal_pose"));
    }
    if (node["grasp_switch"]) {
      // Only the literals true / false (YAML's yes/on/1 are not booleans here).
      AUTOMOMA_ASSIGN_OR_RETURN(task.grasp_switch,
                                yaml_.Bool(node["grasp_switch"], "grasp_switch"));
    }
    return task;
  }

  absl::StatusOr<JobObject> Object(const YAML::Node& node) const {
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(node, "object", {"element", "grasps", "tasks"}));
    JobObject object;
    if (!node["element"])
      return yaml_.Error(node, "object", "object needs an 'element' (scene element name)");
    AUTOMOMA_ASSIGN_OR_RETURN(object.element, yaml_.String(node["element"], "element"));
    if (const YAML::Node grasps = node["grasps"]) {
      if (!grasps.IsSequence())
        return yaml_.Error(grasps, "grasps", "expected a list of grasp names or indices");
      for (const auto& g : grasps) {
        AUTOMOMA_ASSIGN_OR_RETURN(std::string name, yaml_.String(g, "grasps[]"));
        object.grasps.push_back(std::move(name));
      }
    }
    const YAML::Node tasks = node["tasks"];
    if (!tasks || !tasks.IsSequence() || tasks.size() == 0) {
      return yaml_.Error(
          node, "object",
          absl::StrCat("object '", object.element, "' needs a non-empty 'tasks' list"));
    }
    std::set<std::string> names;
    for (const auto& t : tasks) {
      AUTOMOMA_ASSIGN_OR_RETURN(JobTask task, Task(t));
      if (!names.insert(task.name).second) {
        return yaml_.Error(t, "task", absl::StrCat("duplicate task name '", task.name, "'"));
      }
      object.tasks.push_back(std::move(task));
    }
    return object;
  }

  // trajectories_per_unit, ik, validation, seed.
  absl::Status Settings(const YAML::Node& root, JobConfig& job) const {
    if (root["trajectories_per_unit"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(
          job.trajectories_per_unit,
          yaml_.PositiveInt(root["trajectories_per_unit"], "trajectories_per_unit"));
      // Sizes the unit's seed list before any planning: bounded here.
      if (job.trajectories_per_unit > limits::kMaxTrajectoriesPerUnit) {
        return yaml_.Error(
            root["trajectories_per_unit"], "trajectories_per_unit",
            absl::StrCat(job.trajectories_per_unit, " exceeds the limit of ",
                         limits::kMaxTrajectoriesPerUnit, " (kMaxTrajectoriesPerUnit)"));
      }
    }
    if (const YAML::Node ik = root["ik"]) {
      AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(ik, "ik", {"seeds", "clusters"}));
      if (ik["seeds"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(job.ik_seeds, yaml_.PositiveInt(ik["seeds"], "ik.seeds"));
        if (job.ik_seeds > limits::kMaxPlanIkSeeds) {
          return yaml_.Error(ik["seeds"], "ik.seeds",
                             absl::StrCat(job.ik_seeds, " exceeds the limit of ",
                                          limits::kMaxPlanIkSeeds, " (kMaxPlanIkSeeds)"));
        }
      }
      if (ik["clusters"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(job.ik_clusters,
                                  yaml_.PositiveInt(ik["clusters"], "ik.clusters"));
      }
    }
    if (const YAML::Node v = root["validation"]) {
      AUTOMOMA_RETURN_IF_ERROR(
          yaml_.CheckKeys(v, "validation", {"max_position_drift", "max_rotation_drift"}));
      if (v["max_position_drift"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(
            job.max_position_drift,
            yaml_.Positive(v["max_position_drift"], "validation.max_position_drift"));
      }
      if (v["max_rotation_drift"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(
            job.max_rotation_drift,
            yaml_.Positive(v["max_rotation_drift"], "validation.max_rotation_drift"));
      }
    }
    if (const YAML::Node seed = root["seed"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(job.seed, yaml_.Uint64(seed, "seed"));
    }
    return absl::OkStatus();
  }

  absl::Status Output(const YAML::Node& root, JobConfig& job) const {
    const YAML::Node output = root["output"];
    if (!output) return yaml_.Error(root, "", "job needs 'output: {dir: ...}'");
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(output, "output", {"dir", "format"}));
    AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node dir, yaml_.Required(output, "output", "dir"));
    AUTOMOMA_ASSIGN_OR_RETURN(job.output_dir, Path(dir, "output.dir"));
    if (output["format"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(job.format, yaml_.String(output["format"], "output.format"));
      if (job.format != "hdf5") {
        return yaml_.Error(
            output["format"], "output.format",
            absl::StrCat("unsupported output format '", job.format, "' (only hdf5)"));
      }
    }
    return absl::OkStatus();
  }

  YamlReader yaml_;
  std::string base_dir_;
};

void AppendFileDigest(nlohmann::json& j, const std::string& key, const std::string& path) {
  auto digest = Sha256File(path);
  j[key] = {{"path", fs::path(path).filename().string()},
            {"sha256", digest.ok() ? *digest : "unreadable"}};
}

}  // namespace

Eigen::Isometry3d JobPose::ToIsometry() const { return PoseFromXyzRpy(xyz, rpy); }

const char* JobTaskKindName(JobTaskKind kind) {
  switch (kind) {
    case JobTaskKind::kJoints:
      return "joints";
    case JobTaskKind::kPoseOffset:
      return "pose_offset";
    case JobTaskKind::kPose:
      return "pose";
  }
  return "?";
}

absl::StatusOr<JobConfig> ParseJob(const std::string& yaml_text, const std::string& base_dir,
                                   const std::string& origin) {
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYamlText(yaml_text, origin));
  JobParser parser(origin, base_dir);
  try {
    AUTOMOMA_ASSIGN_OR_RETURN(JobConfig job, parser.Job(root));
    job.source = origin;
    return job;
  } catch (const YAML::Exception& e) {  // defensive: the reader's getters do not throw
    return absl::InvalidArgumentError(absl::StrCat(origin, ":", e.mark.line + 1, ": ", e.msg));
  }
}

absl::StatusOr<JobConfig> LoadJob(const std::string& path, const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolveFile(files, path, "job file"));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(resolved, "job file"));
  const std::string base_dir = fs::absolute(resolved).parent_path().string();
  return ParseJob(text, base_dir, path);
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
    nlohmann::json oj = {
        {"element", o.element}, {"grasps", o.grasps}, {"tasks", nlohmann::json::array()}};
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
  j["validation"] = {{"max_position_drift", job.max_position_drift},
                     {"max_rotation_drift", job.max_rotation_drift}};
  j["seed"] = job.seed;
  j["format"] = job.format;
  return Sha256Hex(j.dump());
}

}  // namespace automoma
