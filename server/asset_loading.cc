// ServerCore's asset loading: robots, objects, scenes, VKCs and dataset job
// files, every file through the asset policy, content-hash cache ids.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "engine/validate/collision_world.h"
#include "server/content_hash.h"
#include "server/server_core.h"

namespace automoma::server {
namespace {

namespace fs = std::filesystem;

absl::StatusOr<std::string> ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read '", path.string(), "'"));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string PackageKey(const std::map<std::string, std::string>& roots) {
  std::string key;
  for (const auto& [name, dir] : roots) absl::StrAppend(&key, name, "=", dir, ";");
  return key;
}

std::string PoseKey(const Eigen::Isometry3d& X) {
  std::string key;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) absl::StrAppend(&key, X.matrix()(r, c), ",");
  }
  return key;
}

}  // namespace

absl::StatusOr<fs::path> ServerCore::ResolvePath(const std::string& path) const { return policy_.Resolve(path); }

absl::StatusOr<UrdfLoadOptions> ServerCore::ResolvePackages(const std::map<std::string, std::string>& roots) const {
  UrdfLoadOptions options;
  options.missing_mesh = MissingMeshPolicy::kError;
  for (const auto& [name, dir] : roots) {
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolvePath(dir));
    options.package_roots[name] = resolved.string();
  }
  return options;
}

absl::Status ServerCore::CheckTreeFiles(const KinematicTree& tree) const {
  for (const auto& link : tree.links) {
    for (const auto* list : {&link.visuals, &link.collisions}) {
      for (const auto& g : *list) {
        if (g.geometry.kind != Geometry::Kind::kMesh || g.geometry.mesh_path.empty()) continue;
        auto resolved = ResolvePath(g.geometry.mesh_path);
        if (!resolved.ok()) {
          return absl::Status(resolved.status().code(),
                              absl::StrCat("link '", link.name, "' mesh '", g.geometry.mesh_uri, "': ",
                                           resolved.status().message()));
        }
      }
    }
  }
  return absl::OkStatus();
}

absl::Status ServerCore::CheckYamlFileRefs(const std::string& text, const std::string& base_dir,
                                           const std::string& what, std::vector<std::string>& key_parts,
                                           int depth) const {
  if (depth > 4) return absl::InvalidArgumentError(absl::StrCat(what, ": files nest too deeply"));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return absl::OkStatus();  // malformed: the real parser reports it with its line
  }
  std::vector<YAML::Node> stack = {root};
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    if (node.IsSequence()) {
      for (const auto& child : node) stack.push_back(child);
      continue;
    }
    if (!node.IsMap()) continue;
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      if (!item.second.IsScalar() || (key != "urdf" && key != "config" && key != "file")) {
        stack.push_back(item.second);
        continue;
      }
      fs::path file(item.second.as<std::string>());
      if (file.is_relative()) {
        if (base_dir.empty()) {
          return absl::InvalidArgumentError(
              absl::StrCat("inline ", what, ": '", key, ": ", file.string(), "' must be an absolute server path"));
        }
        file = fs::path(base_dir) / file;
      }
      AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolvePath(file.string()));
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string file_text, ReadText(resolved));
      key_parts.push_back(file_text);
      if (key == "config") {  // a nested object config names its own URDF
        AUTOMOMA_RETURN_IF_ERROR(CheckYamlFileRefs(file_text, resolved.parent_path().string(), what, key_parts, depth + 1));
      }
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<Loaded<RobotDescription>> ServerCore::LoadRobot(const AssetRequest& request) {
  if (request.path.empty() == request.inline_text.empty()) {
    return absl::InvalidArgumentError("robot source needs exactly one of a path or inline text");
  }
  RobotConfig config;
  std::vector<std::string> key_parts = {PackageKey(request.package_roots)};
  if (!request.path.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path path, ResolvePath(request.path));
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadText(path));
    key_parts.push_back(path.string());
    key_parts.push_back(text);
    if (IsBareUrdf(path.string())) {
      config = BareUrdfRobotConfig(path.string());
    } else {
      AUTOMOMA_ASSIGN_OR_RETURN(config, ParseRobotConfig(text, path.parent_path().string(), path.string()));
    }
  } else {
    key_parts.push_back(request.inline_text);
    if (IsBareUrdf(request.inline_text)) {
      config = BareUrdfRobotConfig(request.inline_text);
    } else {
      AUTOMOMA_ASSIGN_OR_RETURN(config, ParseRobotConfig(request.inline_text, "", "<inline robot config>"));
    }
  }
  // Every file the config names must be inside the asset roots.
  for (std::string* file : {&config.urdf, &config.base_urdf, &config.arm_urdf, &config.curobo_yaml, &config.srdf}) {
    if (file->empty()) continue;
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolvePath(*file));
    *file = resolved.string();
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadText(resolved));
    key_parts.push_back(text);
  }
  AUTOMOMA_ASSIGN_OR_RETURN(UrdfLoadOptions packages, ResolvePackages(request.package_roots));
  for (auto& [name, dir] : config.urdf_options.package_roots) {
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolvePath(dir));
    dir = resolved.string();
  }
  config.urdf_options.package_roots.merge(packages.package_roots);

  const std::string id = ContentId("robot", key_parts);
  if (auto hit = robots_.Find(id)) return Loaded<RobotDescription>{id, hit, true};

  AUTOMOMA_ASSIGN_OR_RETURN(RobotDescription robot, AssembleRobot(config));
  AUTOMOMA_RETURN_IF_ERROR(CheckTreeFiles(robot.tree));
  AUTOMOMA_RETURN_IF_ERROR(validate::FindHomePoseContacts(robot));
  const uint64_t bytes = EstimateBytes(robot.tree) + EstimateBytes(robot.model);
  const std::string name = robot.name;
  AUTOMOMA_ASSIGN_OR_RETURN(auto entry,
                            robots_.Insert(id, name, std::make_shared<const RobotDescription>(std::move(robot)), bytes));
  return Loaded<RobotDescription>{id, entry, false};
}

absl::StatusOr<Loaded<ObjectDescription>> ServerCore::LoadObject(const AssetRequest& request) {
  if (request.path.empty() == request.inline_text.empty()) {
    return absl::InvalidArgumentError("object source needs exactly one of a path or inline text");
  }
  AUTOMOMA_ASSIGN_OR_RETURN(UrdfLoadOptions options, ResolvePackages(request.package_roots));
  std::vector<std::string> key_parts = {PackageKey(request.package_roots)};
  fs::path path;
  std::string text;
  std::string base_dir;
  if (!request.path.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(path, ResolvePath(request.path));
    AUTOMOMA_ASSIGN_OR_RETURN(text, ReadText(path));
    key_parts.push_back(path.string());
    base_dir = path.parent_path().string();
  } else {
    text = request.inline_text;
  }
  key_parts.push_back(text);
  const bool is_urdf = path.extension() == ".urdf" || (path.empty() && text.find('<') != std::string::npos &&
                                                       text.find_first_not_of(" \t\r\n") == text.find('<'));
  if (!is_urdf) {
    AUTOMOMA_RETURN_IF_ERROR(CheckYamlFileRefs(text, base_dir, "object config", key_parts));
  }
  const std::string id = ContentId("object", key_parts);
  if (auto hit = objects_.Find(id)) return Loaded<ObjectDescription>{id, hit, true};

  ObjectDescription object;
  if (is_urdf && !path.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(object, LoadObjectConfig(path.string(), options));
  } else if (is_urdf) {
    AUTOMOMA_ASSIGN_OR_RETURN(object.tree, LoadUrdfString(text, "", options));
    object.name = object.tree.name;
    object.fixed_link = object.handle_link = object.tree.root_link;
    for (const auto& j : object.tree.joints) {
      if (j.type != JointType::kFixed && !j.mimic) {
        object.task_joints.push_back(j.name);
        object.default_joint_values[j.name] = j.limits ? std::clamp(0.0, j.limits->lower, j.limits->upper) : 0.0;
      }
    }
  } else {
    AUTOMOMA_ASSIGN_OR_RETURN(object, ParseObjectConfig(text, base_dir, path.empty() ? "<inline object config>" : path.string(), options));
  }
  AUTOMOMA_RETURN_IF_ERROR(CheckTreeFiles(object.tree));
  const uint64_t bytes = EstimateBytes(object.tree);
  const std::string name = object.name;
  AUTOMOMA_ASSIGN_OR_RETURN(auto entry,
                            objects_.Insert(id, name, std::make_shared<const ObjectDescription>(std::move(object)), bytes));
  return Loaded<ObjectDescription>{id, entry, false};
}

absl::StatusOr<Loaded<LoadedVkc>> ServerCore::BuildVkc(const BuildVkcSpec& spec) {
  AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const RobotDescription> robot, robots_.Get(spec.robot_id));
  AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const ObjectDescription> object, objects_.Get(spec.object_id));

  Grasp grasp;
  if (spec.grasp) {
    grasp = *spec.grasp;
    if (grasp.link.empty()) grasp.link = object->handle_link;
  } else {
    const int index = spec.grasp_index.value_or(0);
    if (index < 0 || index >= static_cast<int>(object->grasps.size())) {
      return absl::InvalidArgumentError(absl::StrCat("grasp index ", index, " is out of range: object '", object->name,
                                                     "' has ", object->grasps.size(), " grasps"));
    }
    grasp = object->grasps[index];
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const VkcTask task,
                            MakeVkcTask(*robot, *object, grasp,
                                        {.X_W_root = spec.X_W_object, .joint_values = spec.object_state,
                                         .task_joints = spec.task_joints, .constraint = spec.constraint}));

  std::string state_key, task_key = absl::StrJoin(task.task_joints, ",");
  for (const auto& [name, value] : task.object_joint_values) absl::StrAppend(&state_key, name, "=", value, ";");
  const std::string id = ContentId(
      "vkc", {spec.robot_id, spec.object_id, grasp.link, PoseKey(grasp.X_LinkTcp), PoseKey(spec.X_W_object),
              state_key, task_key, absl::StrCat(static_cast<int>(task.constraint)), spec.scene_id});
  if (auto hit = vkcs_.Find(id)) return Loaded<LoadedVkc>{id, hit, true};

  AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc, automoma::BuildVkc(MakeVkcRobot(*robot), object->tree, task));
  if (!spec.scene_id.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::shared_ptr<const LoadedScene> scene, scenes_.Get(spec.scene_id));
    AUTOMOMA_RETURN_IF_ERROR(NarrowBaseToBounds(vkc, scene->scene.bounds));
  }
  LoadedVkc loaded{std::move(vkc), spec.robot_id, spec.object_id, robot};
  const uint64_t bytes = EstimateBytes(loaded.vkc.tree) + EstimateBytes(loaded.vkc.model);
  AUTOMOMA_ASSIGN_OR_RETURN(
      auto entry, vkcs_.Insert(id, absl::StrCat(robot->name, "+", object->name, "@", grasp.name.empty() ? grasp.link : grasp.name),
                               std::make_shared<const LoadedVkc>(std::move(loaded)), bytes));
  return Loaded<LoadedVkc>{id, entry, false};
}

absl::StatusOr<ValidatedJob> ServerCore::PrepareDatasetJob(const AssetRequest& request, const std::string& output_dir,
                                                           uint64_t seed) {
  if (request.path.empty() == request.inline_text.empty()) {
    return absl::InvalidArgumentError("job source needs exactly one of a path or inline text");
  }
  JobConfig config;
  if (!request.path.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path path, ResolvePath(request.path));
    AUTOMOMA_ASSIGN_OR_RETURN(config, LoadJob(path.string()));
  } else {
    AUTOMOMA_ASSIGN_OR_RETURN(config, ParseJob(request.inline_text, "", "<inline job>"));
  }
  std::vector<std::string> ignored;
  for (const std::string* file : {&config.robot}) {
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolvePath(*file));
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadText(resolved));
    AUTOMOMA_RETURN_IF_ERROR(CheckYamlFileRefs(text, resolved.parent_path().string(), "job robot", ignored));
  }
  for (const std::string& scene : config.scenes) {
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolvePath(scene));
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadText(resolved));
    AUTOMOMA_RETURN_IF_ERROR(CheckYamlFileRefs(text, resolved.parent_path().string(), "job scene", ignored));
  }
  if (!output_dir.empty()) config.output_dir = output_dir;
  if (config.output_dir.empty()) return absl::InvalidArgumentError("the job has no output folder; set output_dir");
  const fs::path out = fs::path(config.output_dir).lexically_normal();
  std::error_code ec;
  const fs::path existing = fs::exists(out, ec) ? out : out.parent_path();
  auto inside = ResolvePath(existing.string());
  if (!inside.ok()) {
    return absl::Status(inside.status().code(),
                        absl::StrCat("output folder '", out.string(), "': ", inside.status().message()));
  }
  config.output_dir = (*inside / (existing == out ? fs::path() : out.filename())).lexically_normal().string();
  if (seed != 0) config.seed = seed;
  return ValidateJob(config);
}

absl::StatusOr<Loaded<LoadedScene>> ServerCore::LoadScene(const AssetRequest& request, double resolution) {
  if (request.path.empty() == request.inline_text.empty()) {
    return absl::InvalidArgumentError("scene source needs exactly one of a path or inline text");
  }
  if (resolution == 0) resolution = 0.02;
  if (!(resolution >= 0.005 && resolution <= 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat("esdf_resolution ", resolution, " m is outside [0.005, 1]"));
  }
  AUTOMOMA_ASSIGN_OR_RETURN(UrdfLoadOptions options, ResolvePackages(request.package_roots));
  std::vector<std::string> key_parts = {PackageKey(request.package_roots), absl::StrCat(resolution)};
  std::string text, base_dir, origin = "<inline scene>";
  if (!request.path.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path path, ResolvePath(request.path));
    AUTOMOMA_ASSIGN_OR_RETURN(text, ReadText(path));
    key_parts.push_back(path.string());
    base_dir = path.parent_path().string();
    origin = path.string();
  } else {
    text = request.inline_text;
  }
  key_parts.push_back(text);
  AUTOMOMA_RETURN_IF_ERROR(CheckYamlFileRefs(text, base_dir, "scene", key_parts));
  const std::string id = ContentId("scene", key_parts);
  if (auto hit = scenes_.Find(id)) return Loaded<LoadedScene>{id, hit, true};

  LoadedScene loaded;
  AUTOMOMA_ASSIGN_OR_RETURN(loaded.scene, ParseScene(text, base_dir, origin, options));
  for (const auto& e : loaded.scene.elements) {
    if (e.object) AUTOMOMA_RETURN_IF_ERROR(CheckTreeFiles(e.object->tree));
  }
  loaded.resolution = resolution;
  sdf::EsdfOptions esdf_options;
  esdf_options.num_threads = worker_threads_;
  AUTOMOMA_ASSIGN_OR_RETURN(sdf::Esdf esdf, BuildSceneEsdf(loaded.scene, loaded.scene.bounds, resolution, {}, esdf_options));
  loaded.esdf = std::make_shared<const sdf::Esdf>(std::move(esdf));
  const uint64_t bytes = loaded.esdf->values().size() * sizeof(float) + 4096 * loaded.scene.elements.size();
  const std::string name = loaded.scene.name;
  AUTOMOMA_ASSIGN_OR_RETURN(auto entry,
                            scenes_.Insert(id, name, std::make_shared<const LoadedScene>(std::move(loaded)), bytes));
  return Loaded<LoadedScene>{id, entry, false};
}

}  // namespace automoma::server
