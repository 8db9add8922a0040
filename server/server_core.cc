#include "server/server_core.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "server/content_hash.h"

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

uint64_t EstimateBytes(const KinematicTree& tree) {
  uint64_t bytes = sizeof(KinematicTree);
  for (const auto& link : tree.links) {
    bytes += sizeof(LinkDescription) + link.name.size() +
             (link.visuals.size() + link.collisions.size()) * (sizeof(GeometryInstance) + 64);
  }
  bytes += tree.joints.size() * (sizeof(JointDescription) + 64);
  return bytes;
}

uint64_t EstimateBytes(const Model& model) {
  return sizeof(Model) + model.num_links * (sizeof(Eigen::Isometry3d) + sizeof(Eigen::Vector3d) + 96) +
         model.num_dofs * 64;
}

ServerCore::ServerCore(const ServerConfig& config)
    : config_(config),
      worker_threads_(config.worker_threads > 0 ? config.worker_threads
                                                : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
      policy_(config.asset_roots),
      robots_("robot", config.cache_budget_bytes),
      objects_("object", config.cache_budget_bytes),
      vkcs_("vkc", config.cache_budget_bytes),
      scenes_("scene", config.cache_budget_bytes) {}

double ServerCore::uptime_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
}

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
    AUTOMOMA_ASSIGN_OR_RETURN(config, ParseRobotConfig(text, path.parent_path().string(), path.string()));
  } else {
    key_parts.push_back(request.inline_text);
    AUTOMOMA_ASSIGN_OR_RETURN(config, ParseRobotConfig(request.inline_text, "", "<inline robot config>"));
  }
  // Every file the config names must be inside the asset roots.
  for (std::string* file : {&config.urdf, &config.base_urdf, &config.arm_urdf, &config.curobo_yaml}) {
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
  VkcTask task;
  task.X_W_object = spec.X_W_object;
  task.object_joint_values = object->default_joint_values;
  for (const auto& [name, value] : spec.object_state) {
    if (!object->default_joint_values.contains(name)) {
      return absl::InvalidArgumentError(absl::StrCat("'", name, "' is not an actuated joint of object '", object->name, "'"));
    }
    task.object_joint_values[name] = value;
  }
  task.grasp_link = grasp.link;
  task.X_HE = grasp.X_LinkTcp;
  task.task_joints = spec.task_joints.empty() ? object->task_joints : spec.task_joints;
  task.constraint = object->is_rigid() ? ChainConstraint::kFree : spec.constraint;

  std::string state_key, task_key = absl::StrJoin(task.task_joints, ",");
  for (const auto& [name, value] : task.object_joint_values) absl::StrAppend(&state_key, name, "=", value, ";");
  const std::string id = ContentId(
      "vkc", {spec.robot_id, spec.object_id, grasp.link, PoseKey(grasp.X_LinkTcp), PoseKey(spec.X_W_object),
              state_key, task_key, absl::StrCat(static_cast<int>(task.constraint))});
  if (auto hit = vkcs_.Find(id)) return Loaded<LoadedVkc>{id, hit, true};

  AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc, automoma::BuildVkc(MakeVkcRobot(*robot), object->tree, task));
  LoadedVkc loaded{std::move(vkc), spec.robot_id, spec.object_id, robot};
  const uint64_t bytes = EstimateBytes(loaded.vkc.tree) + EstimateBytes(loaded.vkc.model);
  AUTOMOMA_ASSIGN_OR_RETURN(
      auto entry, vkcs_.Insert(id, absl::StrCat(robot->name, "+", object->name, "@", grasp.name.empty() ? grasp.link : grasp.name),
                               std::make_shared<const LoadedVkc>(std::move(loaded)), bytes));
  return Loaded<LoadedVkc>{id, entry, false};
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

absl::StatusOr<std::shared_ptr<const LoadedScene>> ServerCore::FindScene(const std::string& id) {
  return scenes_.Get(id);
}

absl::StatusOr<ModelHandle> ServerCore::FindModel(const std::string& id) {
  if (id.rfind("vkc-", 0) == 0) {
    AUTOMOMA_ASSIGN_OR_RETURN(auto vkc, vkcs_.Get(id));
    return ModelHandle{vkc, &vkc->vkc.model, "vkc"};
  }
  if (id.rfind("robot-", 0) == 0) {
    AUTOMOMA_ASSIGN_OR_RETURN(auto robot, robots_.Get(id));
    return ModelHandle{robot, &robot->model, "robot"};
  }
  return absl::NotFoundError(absl::StrCat("unknown model id '", id, "' (expected a robot- or vkc- id)"));
}

std::vector<ServerCore::CacheView> ServerCore::ListCache(const std::string& kind) {
  std::vector<CacheView> views;
  auto add = [&](auto& cache) {
    if (!kind.empty() && kind != cache.kind()) return;
    views.push_back({cache.kind(), cache.Stats(), cache.Entries()});
  };
  add(robots_);
  add(objects_);
  add(vkcs_);
  add(scenes_);
  return views;
}

absl::StatusOr<std::pair<std::vector<std::string>, std::vector<std::string>>> ServerCore::Evict(
    const std::vector<std::string>& ids, bool all) {
  std::vector<std::string> targets = ids;
  if (all) {
    for (auto& id : robots_.Ids()) targets.push_back(id);
    for (auto& id : objects_.Ids()) targets.push_back(id);
    for (auto& id : vkcs_.Ids()) targets.push_back(id);
    for (auto& id : scenes_.Ids()) targets.push_back(id);
  }
  std::vector<std::string> evicted, in_use;
  // VKCs first: they hold their robot.
  std::stable_sort(targets.begin(), targets.end(), [](const std::string& a, const std::string& b) {
    return (a.rfind("vkc-", 0) == 0) > (b.rfind("vkc-", 0) == 0);
  });
  for (const auto& id : targets) {
    bool known = false, done = false;
    if (robots_.Contains(id)) {
      known = true;
      done = robots_.Evict(id);
    } else if (objects_.Contains(id)) {
      known = true;
      done = objects_.Evict(id);
    } else if (vkcs_.Contains(id)) {
      known = true;
      done = vkcs_.Evict(id);
    } else if (scenes_.Contains(id)) {
      known = true;
      done = scenes_.Evict(id);
    }
    if (!known) return absl::NotFoundError(absl::StrCat("unknown cache id '", id, "'"));
    (done ? evicted : in_use).push_back(id);
  }
  return std::make_pair(evicted, in_use);
}

}  // namespace automoma::server
