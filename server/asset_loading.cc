// ServerCore's asset loading: robots, objects, scenes, VKCs and dataset job
// files. Every file a request makes the engine open goes through the asset
// policy (a FileResolver handed to the loaders), and the cache id of what is
// loaded hashes the request and every file that was opened for it.
#include <algorithm>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/file_access.h"
#include "engine/collision/sphere_model.h"
#include "engine/common/status_macros.h"
#include "engine/common/yaml_reader.h"
#include "engine/tasks/planner.h"
#include "engine/validate/collision_world.h"
#include "server/content_hash.h"
#include "server/context_bytes.h"
#include "server/server_core.h"

namespace automoma::server {
namespace {

namespace fs = std::filesystem;

// The resolver of one load request: the asset policy, relative paths refused
// for inline text (there is no folder they could be relative to), and a
// record of every file it allowed, whose contents make the cache id.
class RequestFiles final : public FileResolver {
 public:
  RequestFiles(const AssetPolicy& policy, std::string request)
      : policy_(policy), request_(std::move(request)) {}

  absl::StatusOr<fs::path> Resolve(const fs::path& path, std::string_view what) const override {
    if (path.is_relative()) {
      return absl::InvalidArgumentError(absl::StrCat("inline ", request_, ": ", std::string(what),
                                                     " '", path.string(),
                                                     "' must be an absolute server path"));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(fs::path resolved, policy_.Resolve(path, what));
    std::lock_guard lock(mu_);
    opened_.push_back(resolved);
    return resolved;
  }

  /// Each opened file's path and contents, in path order (directories, such
  /// as package roots, by path only).
  absl::StatusOr<std::vector<std::string>> KeyParts() const {
    std::vector<fs::path> files;
    {
      std::lock_guard lock(mu_);
      files = opened_;
    }
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    std::vector<std::string> parts;
    for (const fs::path& f : files) {
      parts.push_back(f.string());
      std::error_code ec;
      if (fs::is_directory(f, ec)) continue;
      AUTOMOMA_ASSIGN_OR_RETURN(std::string text, ReadFile(f, "asset"));
      parts.push_back(std::move(text));
    }
    return parts;
  }

 private:
  const AssetPolicy& policy_;
  const std::string request_;
  mutable std::mutex mu_;
  mutable std::vector<fs::path> opened_;
};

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

// The request's own text: the file it names (through `files`) or the inline text.
struct RequestText {
  std::string text;
  std::string base_dir;  // "" for inline text
  std::string origin;    // for messages
  fs::path path;         // the resolved file, or empty
};

absl::StatusOr<RequestText> ReadRequest(const AssetRequest& request, const RequestFiles& files,
                                        const char* what) {
  if (request.path.empty() == request.inline_text.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " source needs exactly one of a path or inline text"));
  }
  RequestText out;
  if (request.path.empty()) {
    out.text = request.inline_text;
    out.origin = absl::StrCat("<inline ", what, ">");
    return out;
  }
  AUTOMOMA_ASSIGN_OR_RETURN(out.path, files.Resolve(fs::path(request.path), what));
  AUTOMOMA_ASSIGN_OR_RETURN(out.text, ReadFile(out.path, what));
  out.base_dir = out.path.parent_path().string();
  out.origin = out.path.string();
  return out;
}

// The cache id: the kind, the request's package roots and text, and every
// file that loading it opened.
absl::StatusOr<std::string> RequestId(const char* kind, const AssetRequest& request,
                                      const RequestText& text, const RequestFiles& files,
                                      std::vector<std::string> extra = {}) {
  std::vector<std::string> parts = {PackageKey(request.package_roots), text.path.string(),
                                    text.text};
  for (std::string& e : extra) parts.push_back(std::move(e));
  AUTOMOMA_ASSIGN_OR_RETURN(std::vector<std::string> opened, files.KeyParts());
  for (std::string& o : opened) parts.push_back(std::move(o));
  return ContentId(kind, parts);
}

}  // namespace

absl::StatusOr<UrdfLoadOptions> ServerCore::ResolvePackages(
    const std::map<std::string, std::string>& roots, const FileResolver& files) const {
  UrdfLoadOptions options;
  options.missing_mesh = MissingMeshPolicy::kError;
  options.files = &files;
  for (const auto& [name, dir] : roots) {
    AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved,
                              files.Resolve(dir, absl::StrCat("package root '", name, "'")));
    options.package_roots[name] = resolved.string();
  }
  return options;
}

namespace {

// Whether a sphere file's text is a bare map link → spheres rather than a
// cuRobo robot YAML (robot_cfg / kinematics / collision_spheres at the root).
// A text that does not parse is not bare: the cuRobo parser reports it.
bool IsBareSphereMap(const std::string& text, const std::string& source) {
  const absl::StatusOr<YAML::Node> root = ParseYamlText(text, source);
  if (!root.ok() || !root->IsMap()) return false;
  for (const char* key : {"robot_cfg", "kinematics", "collision_spheres", "collision_link_names"}) {
    if ((*root)[key]) return false;
  }
  return true;
}

// Spheres on links the robot does not have: an error for a request (a typo
// would silently leave a link unprotected), dropped with a warning for the
// config's cuRobo YAML (its placeholder links, e.g. attached_object).
absl::Status CheckSphereLinks(collision::SphereConfig& config, RobotDescription& robot, bool strict,
                              const std::string& field) {
  for (auto it = config.spheres.begin(); it != config.spheres.end();) {
    if (it->second.empty() || robot.model.LinkIndex(it->first) >= 0) {
      ++it;
      continue;
    }
    if (strict) {
      return absl::InvalidArgumentError(absl::StrCat(field, " (", config.source, "): link '",
                                                     it->first, "' is not a link of robot '",
                                                     robot.name, "'"));
    }
    robot.warnings.push_back(absl::StrCat(config.source, ": ", it->second.size(),
                                          " spheres of link '", it->first,
                                          "' ignored (not a link of the robot)"));
    it = config.spheres.erase(it);
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Loaded<LoadedRobot>> ServerCore::LoadRobot(
    const AssetRequest& request, const std::optional<AssetRequest>& collision_spheres) {
  RequestFiles files(policy_, "robot config");
  AUTOMOMA_ASSIGN_OR_RETURN(const RequestText text, ReadRequest(request, files, "robot config"));
  RobotConfig config;
  if (IsBareUrdf(text.path.empty() ? text.text : text.path.string())) {
    config = BareUrdfRobotConfig(text.path.empty() ? text.text : text.path.string());
  } else {
    AUTOMOMA_ASSIGN_OR_RETURN(config, ParseRobotConfig(text.text, text.base_dir, text.origin));
  }
  AUTOMOMA_ASSIGN_OR_RETURN(UrdfLoadOptions packages,
                            ResolvePackages(request.package_roots, files));
  config.urdf_options.files = &files;
  config.urdf_options.package_roots.merge(packages.package_roots);
  // Assembling opens every file the config names (URDFs, SRDF, cuRobo YAML,
  // meshes) through `files`: the id covers them all.
  AUTOMOMA_ASSIGN_OR_RETURN(RobotDescription robot, AssembleRobot(config));

  // The declared sphere model: the request's, else the cuRobo YAML's
  // collision_spheres, else none (fitted). Its files go through the same
  // policy, and its source and text are part of the id.
  LoadedRobot loaded;
  std::vector<std::string> sphere_key;
  if (collision_spheres) {
    RequestFiles sphere_files(policy_, "collision_spheres");
    AUTOMOMA_ASSIGN_OR_RETURN(const RequestText sphere_text,
                              ReadRequest(*collision_spheres, sphere_files, "collision_spheres"));
    absl::StatusOr<collision::SphereConfig> parsed =
        IsBareSphereMap(sphere_text.text, sphere_text.origin)
            ? collision::ParseSphereFileText(sphere_text.text, sphere_text.origin)
            : collision::ParseCuroboSphereConfig(sphere_text.text, sphere_text.base_dir,
                                                 sphere_text.origin, &sphere_files);
    if (!parsed.ok()) {
      return absl::Status(parsed.status().code(),
                          absl::StrCat("collision_spheres: ", parsed.status().message()));
    }
    AUTOMOMA_RETURN_IF_ERROR(
        CheckSphereLinks(*parsed, robot, /*strict=*/true, "collision_spheres"));
    if (parsed->num_spheres() == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("collision_spheres (", sphere_text.origin, ") declares no spheres"));
    }
    loaded.spheres = std::make_shared<const collision::SphereConfig>(*std::move(parsed));
    loaded.sphere_source = "request";
    sphere_key = {"spheres=request", PackageKey(collision_spheres->package_roots),
                  sphere_text.path.string(), sphere_text.text};
    AUTOMOMA_ASSIGN_OR_RETURN(std::vector<std::string> opened, sphere_files.KeyParts());
    for (std::string& o : opened) sphere_key.push_back(std::move(o));
  } else if (!config.curobo_yaml.empty()) {
    // TODO(issue 15): tasks::RobotSphereConfig (branch i15_spheres) once merged.
    AUTOMOMA_ASSIGN_OR_RETURN(collision::SphereConfig declared,
                              collision::ReadCuroboSphereConfig(config.curobo_yaml, &files));
    AUTOMOMA_RETURN_IF_ERROR(CheckSphereLinks(declared, robot, /*strict=*/false, "curobo.file"));
    if (declared.num_spheres() > 0) {
      loaded.spheres = std::make_shared<const collision::SphereConfig>(std::move(declared));
      loaded.sphere_source = absl::StrCat("curobo:", config.curobo_yaml);
    }
    sphere_key = {absl::StrCat("spheres=", loaded.sphere_source)};
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string id,
                            RequestId("robot", request, text, files, std::move(sphere_key)));
  if (auto hit = robots_.Find(id)) return Loaded<LoadedRobot>{id, hit, true};
  AUTOMOMA_RETURN_IF_ERROR(validate::FindHomePoseContacts(robot));
  // The spheres the planner's contexts will bind (declared + fitted for the
  // links left out), counted once here; fitting errors surface at load.
  const collision::SphereModelOptions sphere_options = tasks::PlanningContextOptions().spheres;
  AUTOMOMA_ASSIGN_OR_RETURN(
      const collision::SphereModel model,
      collision::BuildSphereModel(robot.model, &robot.tree, loaded.spheres.get(), sphere_options));
  loaded.num_spheres = model.num_spheres;
  const uint64_t bytes = EstimateBytes(robot.tree) + EstimateBytes(robot.model) +
                         (loaded.spheres ? 64ull * loaded.spheres->num_spheres() : 0);
  const std::string name = robot.name;
  loaded.robot = std::move(robot);
  AUTOMOMA_ASSIGN_OR_RETURN(
      auto entry,
      robots_.Insert(id, name, std::make_shared<const LoadedRobot>(std::move(loaded)), bytes));
  return Loaded<LoadedRobot>{id, entry, false};
}

absl::StatusOr<Loaded<ObjectDescription>> ServerCore::LoadObject(const AssetRequest& request) {
  RequestFiles files(policy_, "object config");
  AUTOMOMA_ASSIGN_OR_RETURN(const RequestText text, ReadRequest(request, files, "object config"));
  AUTOMOMA_ASSIGN_OR_RETURN(UrdfLoadOptions options, ResolvePackages(request.package_roots, files));
  const bool is_urdf = text.path.extension() == ".urdf" ||
                       (text.path.empty() && text.text.find('<') != std::string::npos &&
                        text.text.find_first_not_of(" \t\r\n") == text.text.find('<'));
  ObjectDescription object;
  if (is_urdf && !text.path.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(object, LoadObjectConfig(text.path.string(), options));
  } else if (is_urdf) {
    AUTOMOMA_ASSIGN_OR_RETURN(object.tree, LoadUrdfString(text.text, "", options));
    object.name = object.tree.name;
    object.fixed_link = object.handle_link = object.tree.root_link;
    for (const auto& j : object.tree.joints) {
      if (j.type != JointType::kFixed && !j.mimic) {
        object.task_joints.push_back(j.name);
        object.default_joint_values[j.name] =
            j.limits ? std::clamp(0.0, j.limits->lower, j.limits->upper) : 0.0;
      }
    }
  } else {
    AUTOMOMA_ASSIGN_OR_RETURN(object,
                              ParseObjectConfig(text.text, text.base_dir, text.origin, options));
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string id, RequestId("object", request, text, files));
  if (auto hit = objects_.Find(id)) return Loaded<ObjectDescription>{id, hit, true};
  const uint64_t bytes = EstimateBytes(object.tree);
  const std::string name = object.name;
  AUTOMOMA_ASSIGN_OR_RETURN(
      auto entry,
      objects_.Insert(id, name, std::make_shared<const ObjectDescription>(std::move(object)),
                      bytes));
  return Loaded<ObjectDescription>{id, entry, false};
}

absl::StatusOr<Loaded<LoadedVkc>> ServerCore::BuildVkc(const BuildVkcSpec& spec) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::shared_ptr<const LoadedRobot> loaded_robot,
                            robots_.Get(spec.robot_id));
  // Aliases the entry: holding the VKC holds its robot.
  const std::shared_ptr<const RobotDescription> robot(loaded_robot, &loaded_robot->robot);
  AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const ObjectDescription> object,
                            objects_.Get(spec.object_id));

  Grasp grasp;
  if (spec.grasp) {
    grasp = *spec.grasp;
    if (grasp.link.empty()) grasp.link = object->handle_link;
  } else {
    const int index = spec.grasp_index.value_or(0);
    if (index < 0 || index >= static_cast<int>(object->grasps.size())) {
      return absl::InvalidArgumentError(absl::StrCat("grasp index ", index,
                                                     " is out of range: object '", object->name,
                                                     "' has ", object->grasps.size(), " grasps"));
    }
    grasp = object->grasps[index];
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const VkcTask task, MakeVkcTask(*robot, *object, grasp,
                                                            {.X_W_root = spec.X_WO,
                                                             .joint_values = spec.object_state,
                                                             .task_joints = spec.task_joints,
                                                             .constraint = spec.constraint}));

  std::string state_key, task_key = absl::StrJoin(task.task_joints, ",");
  for (const auto& [name, value] : task.object_joint_values)
    absl::StrAppend(&state_key, name, "=", value, ";");
  const std::string id = ContentId(
      "vkc", {spec.robot_id, spec.object_id, grasp.link, PoseKey(grasp.X_HG), PoseKey(spec.X_WO),
              state_key, task_key, absl::StrCat(static_cast<int>(task.constraint)), spec.scene_id});
  if (auto hit = vkcs_.Find(id)) return Loaded<LoadedVkc>{id, hit, true};

  AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc, automoma::BuildVkc(MakeVkcRobot(*robot), object->tree, task));
  if (!spec.scene_id.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::shared_ptr<const LoadedScene> scene,
                              scenes_.Get(spec.scene_id));
    AUTOMOMA_RETURN_IF_ERROR(NarrowBaseToBounds(vkc, scene->scene.bounds));
  }
  LoadedVkc loaded{std::move(vkc), spec.robot_id, spec.object_id, robot, loaded_robot->spheres};
  const uint64_t bytes = EstimateBytes(loaded.vkc.tree) + EstimateBytes(loaded.vkc.model);
  AUTOMOMA_ASSIGN_OR_RETURN(
      auto entry, vkcs_.Insert(id,
                               absl::StrCat(robot->name, "+", object->name, "@",
                                            grasp.name.empty() ? grasp.link : grasp.name),
                               std::make_shared<const LoadedVkc>(std::move(loaded)), bytes));
  return Loaded<LoadedVkc>{id, entry, false};
}

absl::StatusOr<ValidatedJob> ServerCore::PrepareDatasetJob(const AssetRequest& request,
                                                           const std::string& output_dir,
                                                           uint64_t seed) {
  // The job's robot, scenes, objects, meshes and output folder are all
  // opened through the policy by LoadJob / ValidateJob.
  RequestFiles files(policy_, "job");
  AUTOMOMA_ASSIGN_OR_RETURN(const RequestText text, ReadRequest(request, files, "job"));
  AUTOMOMA_ASSIGN_OR_RETURN(JobConfig config, ParseJob(text.text, text.base_dir, text.origin));
  if (!output_dir.empty()) config.output_dir = output_dir;
  if (config.output_dir.empty())
    return absl::InvalidArgumentError("the job has no output folder; set output_dir");
  const fs::path out = fs::path(config.output_dir).lexically_normal();
  std::error_code ec;
  const fs::path existing = fs::exists(out, ec) ? out : out.parent_path();
  auto inside = files.Resolve(existing, "output folder");
  if (!inside.ok()) {
    return absl::Status(inside.status().code(), absl::StrCat("output folder '", out.string(),
                                                             "': ", inside.status().message()));
  }
  config.output_dir =
      (*inside / (existing == out ? fs::path() : out.filename())).lexically_normal().string();
  if (seed != 0) config.seed = seed;
  return ValidateJob(config, &files);
}

absl::StatusOr<Loaded<LoadedScene>> ServerCore::LoadScene(const AssetRequest& request,
                                                          double resolution,
                                                          const StopCondition& stop) {
  if (resolution == 0) resolution = 0.02;
  if (!(resolution >= 0.005 && resolution <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("esdf_resolution ", resolution, " m is outside [0.005, 1]"));
  }
  RequestFiles files(policy_, "scene");
  AUTOMOMA_ASSIGN_OR_RETURN(const RequestText text, ReadRequest(request, files, "scene"));
  AUTOMOMA_ASSIGN_OR_RETURN(UrdfLoadOptions options, ResolvePackages(request.package_roots, files));
  LoadedScene loaded;
  AUTOMOMA_ASSIGN_OR_RETURN(loaded.scene,
                            ParseScene(text.text, text.base_dir, text.origin, options));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string id,
                            RequestId("scene", request, text, files, {absl::StrCat(resolution)}));
  if (auto hit = scenes_.Find(id)) return Loaded<LoadedScene>{id, hit, true};
  loaded.resolution = resolution;
  // Refused before allocating when the estimate alone exceeds the budget;
  // else the least recently used entries make room for it first, so the
  // process peaks near the budget rather than at budget + this scene.
  AUTOMOMA_ASSIGN_OR_RETURN(const EsdfEstimate estimate,
                            EstimateEsdf(loaded.scene.bounds, resolution));
  const uint64_t estimated = estimate.bytes + SceneDescriptionBytes(loaded.scene);
  // Above the ESDF voxel limit (automoma::limits::kMaxEsdfVoxels): refused
  // before MakeRoom evicts anything for it. A scene larger than the whole
  // budget is left to MakeRoom, which refuses it without evicting.
  if (estimated <= budget_.budget_bytes()) {
    AUTOMOMA_ASSIGN_OR_RETURN(
        const sdf::GridSpec grid,
        sdf::MakeGridSpec(loaded.scene.bounds.min(), loaded.scene.bounds.max(), resolution));
    AUTOMOMA_RETURN_IF_ERROR(sdf::CheckEsdfSize(grid));
  }
  AUTOMOMA_RETURN_IF_ERROR(
      budget_.MakeRoom(estimated, absl::StrCat("scene '", loaded.scene.name, "' needs ~",
                                               MiB(estimated), " (", estimate.Describe(), ")")));
  ++esdf_builds_started_;
  sdf::EsdfOptions esdf_options;
  esdf_options.num_threads = worker_threads_;
  AUTOMOMA_ASSIGN_OR_RETURN(sdf::Esdf esdf, BuildSceneEsdf(loaded.scene, loaded.scene.bounds,
                                                           resolution, {}, esdf_options, stop));
  loaded.esdf = std::make_shared<const sdf::Esdf>(std::move(esdf));
  const uint64_t bytes = ApproxBytes(*loaded.esdf) + SceneDescriptionBytes(loaded.scene);
  const std::string name = loaded.scene.name;
  AUTOMOMA_ASSIGN_OR_RETURN(
      auto entry,
      scenes_.Insert(id, name, std::make_shared<const LoadedScene>(std::move(loaded)), bytes));
  return Loaded<LoadedScene>{id, entry, false};
}

}  // namespace automoma::server
