#include "server/server_core.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "engine/validate/collision_world.h"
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

ServerCore::ServerCore(const ServerConfig& config, CoreObservers observers)
    : config_(config),
      worker_threads_(config.worker_threads > 0 ? config.worker_threads
                                                : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
      policy_(config.asset_roots),
      robots_("robot", config.cache_budget_bytes),
      objects_("object", config.cache_budget_bytes),
      vkcs_("vkc", config.cache_budget_bytes),
      scenes_("scene", config.cache_budget_bytes) {
  BatcherOptions batching;
  batching.enabled = config.batching;
  batching.max_batch_size = config.solver_batch_size;
  batching.max_wait = std::chrono::microseconds(config.batch_wait_us);
  batching.max_queued_items = config.max_queued_items;
  batching.num_workers = worker_threads_;
  ik_batcher_ = std::make_unique<DynamicBatcher<IkWorkItem, IkResult>>(
      batching,
      [this](const std::string&, std::span<const BatchItem<IkWorkItem>> items, std::span<IkResult> results) {
        SolveIkBatch(items, results);
      },
      std::move(observers.ik));
  plan_batcher_ = std::make_unique<DynamicBatcher<PlanWorkItem, tasks::PlanResult>>(
      batching,
      [this](const std::string&, std::span<const BatchItem<PlanWorkItem>> items, std::span<tasks::PlanResult> results) {
        PlanBatch(items, results);
      },
      std::move(observers.plan));
}

ServerCore::~ServerCore() {
  ik_batcher_.reset();
  plan_batcher_.reset();
}

// ---------------------------------------------------------------- IK

// Latches the stop of a batched call: once its deadline passes or its client
// goes away it stays stopped, and says which of the two it was.
struct CallStopLatch {
  bool Stopped(const StopCondition& stop) {
    if (stopped.load(std::memory_order_relaxed)) return true;
    if (stop.Cancelled()) {
      client_cancelled = true;
      stopped = true;
    } else if (stop.Expired()) {
      stopped = true;
    }
    return stopped.load(std::memory_order_relaxed);
  }
  absl::Status Status(const char* rpc, size_t num_items, const char* what) const {
    if (client_cancelled) return absl::CancelledError(absl::StrCat(rpc, " was cancelled by the client"));
    return absl::DeadlineExceededError(absl::StrCat(rpc, " deadline passed before its ", num_items, " ", what));
  }

  std::atomic<bool> stopped{false};  // also the batcher's cancel flag for the call's items
  std::atomic<bool> client_cancelled{false};
};

// The stop of one engine call serving several client calls: it stops once
// every call has stopped (each by its own deadline or cancel), and at the
// latest of their deadlines when all have one.
template <typename CallState>
StopCondition BatchStop(const std::vector<CallState*>& calls) {
  StopCondition stop;
  bool all_have_deadlines = true;
  for (const CallState* c : calls) {
    if (!c->call.stop.deadline) {
      all_have_deadlines = false;
    } else if (!stop.deadline || *stop.deadline < *c->call.stop.deadline) {
      stop.deadline = c->call.stop.deadline;
    }
  }
  if (!all_have_deadlines) stop.deadline.reset();
  stop.callback = [calls] {
    for (CallState* c : calls) {
      if (!c->Stopped()) return false;
    }
    return true;
  };
  return stop;
}

struct ServerCore::IkCallState {
  IkCall call;
  IkDone done;
  CallStopLatch stop;

  bool Stopped() { return stop.Stopped(call.stop); }
  absl::Status StopStatus() const { return stop.Status("SolveIk", call.goals.size(), "goals were solved"); }
};

std::string IkContextKey(const std::string& model_id, const IkOptions& o) {
  // Only the options the wire can set (IkOptionsFromWire); the rest are defaults.
  return absl::StrCat(model_id, "|tol=", o.tolerance.position, ",", o.tolerance.rotation, "|seeds=", o.num_seeds,
                      "|enough=", o.enough_solutions, "|iters=", o.max_iterations, "|rs=", o.random_seed,
                      "|clusters=", o.max_clusters, "|budget=", o.time_budget_s, "|w=", o.joint_weights.size(),
                      "|costs=", o.costs.size());
}

absl::Status ServerCore::SubmitIk(IkCall call, IkDone done) {
  if (call.model.model == nullptr) return absl::InvalidArgumentError("SolveIk: no model");
  AUTOMOMA_RETURN_IF_ERROR(ValidateIkOptions(*call.model.model, call.options));
  if (call.check_collision) {
    if (!call.scene_id.empty()) {
      AUTOMOMA_ASSIGN_OR_RETURN(call.scene, scenes_.Get(call.scene_id));
    }
    if (!call.object_element.empty() && call.scene_id.empty()) {
      return absl::InvalidArgumentError("SolveIk: options.object_element needs options.scene_id");
    }
    AUTOMOMA_ASSIGN_OR_RETURN(call.collision, GetIkCollisionModel(call.model_id, call.model, call.scene_id, call.scene,
                                                                  call.object_element));
  } else if (!call.scene_id.empty() || !call.object_element.empty()) {
    return absl::InvalidArgumentError(
        "SolveIk: options.scene_id and options.object_element are only used with options.check_collision");
  }
  auto state = std::make_shared<IkCallState>();
  state->call = std::move(call);
  state->done = std::move(done);
  std::vector<IkWorkItem> items;
  items.reserve(state->call.goals.size());
  for (size_t g = 0; g < state->call.goals.size(); ++g) items.push_back({state, static_cast<int>(g)});
  std::string model_key = state->call.model_id;
  if (state->call.check_collision) model_key += "|collision=" + state->call.scene_id + "|" + state->call.object_element;
  const std::string key = IkContextKey(model_key, state->call.options);
  return ik_batcher_->Submit(key, std::move(items), &state->stop.stopped, [state](std::vector<IkResult> results) {
    IkDone done = std::move(state->done);
    if (state->Stopped()) {
      done(state->StopStatus());
    } else {
      done(std::move(results));
    }
  });
}

void ServerCore::SolveIkBatch(std::span<const BatchItem<IkWorkItem>> items, std::span<IkResult> results) {
  std::vector<IkGoal> goals;
  std::vector<size_t> slots;
  std::vector<IkCallState*> calls;  // distinct, in first-item order
  for (size_t i = 0; i < items.size(); ++i) {
    IkCallState* state = items[i].item->state.get();
    if (state->Stopped()) {
      results[i].outcome = state->stop.client_cancelled ? IkOutcome::kCancelled : IkOutcome::kTimedOut;
      continue;
    }
    if (std::find(calls.begin(), calls.end(), state) == calls.end()) calls.push_back(state);
    goals.push_back(std::move(state->call.goals[items[i].item->goal]));  // each goal is solved once
    goals.back().stream_index = items[i].item->goal;
    slots.push_back(i);
  }
  if (goals.empty()) return;
  const IkCall& first = calls.front()->call;  // every call of a context has the same options
  IkOptions options = first.options;
  options.num_threads = 1;  // parallelism comes from the batch workers
  if (std::isfinite(options.time_budget_s)) options.time_budget_s *= static_cast<double>(goals.size());
  const StopCondition stop = BatchStop(calls);
  absl::StatusOr<std::vector<IkResult>> solved =
      first.collision != nullptr
          ? tasks::SolveCollisionFreeIk(*first.model.model, first.model.vkc, *first.collision, goals, options, stop)
      : first.model.vkc != nullptr ? SolveVkcIk(*first.model.vkc, goals, options, stop)
                                   : SolveIk(*first.model.model, goals, options, stop);
  for (size_t k = 0; k < slots.size(); ++k) {
    if (solved.ok()) {
      results[slots[k]] = std::move((*solved)[k]);
    } else {
      results[slots[k]].outcome = IkOutcome::kInvalid;
      results[slots[k]].message = std::string(solved.status().message());
    }
  }
}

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

// ---------------------------------------------------------------- validation and planning

absl::StatusOr<std::shared_ptr<const LoadedVkc>> ServerCore::FindVkc(const std::string& id) { return vkcs_.Get(id); }

namespace {

// Drops entries whose VKC or scene is gone (evicted, or never to be reused).
void PruneDerived(auto& map) {
  for (auto it = map.begin(); it != map.end();) {
    it = it->second.vkc.expired() ? map.erase(it) : std::next(it);
  }
}

}  // namespace

absl::StatusOr<ValidationHandle> ServerCore::GetValidationContext(const std::string& vkc_id,
                                                                   const std::string& scene_id,
                                                                   const std::string& object_element) {
  ValidationHandle handle;
  AUTOMOMA_ASSIGN_OR_RETURN(handle.vkc, vkcs_.Get(vkc_id));
  if (!scene_id.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(handle.scene, scenes_.Get(scene_id));
  } else if (!object_element.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("object_element '", object_element, "' needs a scene_id"));
  }
  const std::string key = absl::StrCat(vkc_id, "|", scene_id, "|", object_element);
  {
    std::lock_guard lock(derived_mu_);
    auto it = validation_contexts_.find(key);
    if (it != validation_contexts_.end() && it->second.vkc.lock() == handle.vkc &&
        it->second.scene.lock() == handle.scene) {
      handle.context = it->second.validation;
      return handle;
    }
  }
  std::optional<validate::SceneCollisionWorld> world;
  validate::ValidationContextOptions options;
  if (handle.scene) {
    std::set<std::string> exclude;
    if (!object_element.empty()) exclude.insert(object_element);
    AUTOMOMA_ASSIGN_OR_RETURN(world, validate::BuildCollisionWorld(handle.scene->scene, exclude));
    // As the planner's validator: the floor checked against every link but
    // those resting on it (base, wheels; a pushed object's body).
    options.floor_elements = world->ElementsTagged(handle.scene->scene, "floor");
  }
  AUTOMOMA_ASSIGN_OR_RETURN(validate::ValidationContext context,
                            validate::MakeValidationContext(handle.vkc->vkc, handle.vkc->robot.get(),
                                                            world ? &world->world : nullptr, options));
  handle.context = std::make_shared<const validate::ValidationContext>(std::move(context));
  std::lock_guard lock(derived_mu_);
  PruneDerived(validation_contexts_);
  validation_contexts_[key] = {handle.vkc, handle.scene, handle.context, nullptr};
  return handle;
}

absl::StatusOr<std::shared_ptr<const tasks::IkCollisionModel>> ServerCore::GetIkCollisionModel(
    const std::string& model_id, const ModelHandle& model, const std::string& scene_id,
    const std::shared_ptr<const LoadedScene>& scene, const std::string& object_element) {
  if (model.model == nullptr || model.owner == nullptr) return absl::InvalidArgumentError("SolveIk: no model");
  if (!object_element.empty() && model.vkc == nullptr) {
    return absl::InvalidArgumentError("SolveIk: options.object_element needs a VKC model (a robot holds no object)");
  }
  const std::string key = absl::StrCat(model_id, "|", scene_id, "|", object_element);
  {
    std::lock_guard lock(derived_mu_);
    auto it = ik_collision_models_.find(key);
    if (it != ik_collision_models_.end() && it->second.model.lock() == model.owner &&
        it->second.scene.lock() == scene) {
      return it->second.collision;
    }
  }
  std::shared_ptr<const tasks::IkCollisionModel> built;
  if (model.vkc != nullptr) {
    if (model.robot == nullptr) return absl::InvalidArgumentError("SolveIk: the VKC has no robot description");
    // Non-owning: used only while a call holds the VKC entry (ModelHandle::owner).
    std::shared_ptr<const Vkc> vkc(std::shared_ptr<const Vkc>(), model.vkc);
    tasks::PlanningContextOptions options;
    if (scene) options.esdf_resolution = scene->resolution;
    AUTOMOMA_ASSIGN_OR_RETURN(
        const std::shared_ptr<const tasks::PlanningContext> context,
        tasks::BuildPlanningContext(vkc, *model.robot, scene ? &scene->scene : nullptr, object_element, options));
    built = std::make_shared<const tasks::IkCollisionModel>(tasks::IkCollisionModelFromPlanning(*context));
  } else {
    if (model.robot == nullptr) return absl::InvalidArgumentError("SolveIk: the robot has no description");
    std::optional<validate::SceneCollisionWorld> world;
    std::shared_ptr<const sdf::Esdf> esdf;
    if (scene) {
      // The floor is left out as in the planner (wheels rest on it).
      std::set<std::string> floor;
      for (const SceneElement& e : scene->scene.elements) {
        if (std::find(e.tags.begin(), e.tags.end(), "floor") != e.tags.end()) floor.insert(e.name);
      }
      AUTOMOMA_ASSIGN_OR_RETURN(world, validate::BuildCollisionWorld(scene->scene, floor));
      AUTOMOMA_ASSIGN_OR_RETURN(sdf::Esdf field,
                                BuildSceneEsdf(scene->scene, scene->scene.bounds, scene->resolution, floor));
      esdf = std::make_shared<const sdf::Esdf>(std::move(field));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(tasks::IkCollisionModel m,
                              tasks::BuildIkCollisionModel(model.robot->tree, *model.model, nullptr,
                                                           world ? &world->world : nullptr, esdf));
    built = std::make_shared<const tasks::IkCollisionModel>(std::move(m));
  }
  std::lock_guard lock(derived_mu_);
  for (auto it = ik_collision_models_.begin(); it != ik_collision_models_.end();) {
    it = it->second.model.expired() ? ik_collision_models_.erase(it) : std::next(it);
  }
  ik_collision_models_[key] = {model.owner, scene, built};
  return built;
}

struct ServerCore::PlanCallState {
  PlanCall call;
  PlanDone done;
  std::shared_ptr<const LoadedVkc> vkc;
  std::shared_ptr<const LoadedScene> scene;
  std::shared_ptr<const tasks::PlanningContext> context;
  CallStopLatch stop;

  bool Stopped() { return stop.Stopped(call.stop); }
  absl::Status StopStatus() const { return stop.Status("Plan", call.items.size(), "items were planned"); }
};

namespace {

std::string PlanOptionsKey(const tasks::PlanOptions& o) {
  const auto& v = o.validation;
  return absl::StrCat("T=", o.num_waypoints, "|dt=", o.dt, "|ik=", o.ik_seeds, ",", o.ik_clusters, ",", o.ik_iterations,
                      "|to=", o.trajopt_seeds, ",", o.trajopt_iterations, "|idt=", o.interpolation_dt,
                      "|fixed=", o.fixed_base, "|rs=", o.random_seed, "|budget=", o.time_budget_s,
                      "|val=", o.validate, ",", v.max_position_drift, ",", v.max_rotation_drift, ",", v.check_limits,
                      ",", v.check_collision);
}

}  // namespace

absl::Status ServerCore::SubmitPlan(PlanCall call, PlanDone done) {
  auto state = std::make_shared<PlanCallState>();
  AUTOMOMA_ASSIGN_OR_RETURN(state->vkc, vkcs_.Get(call.vkc_id));
  if (!call.scene_id.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(state->scene, scenes_.Get(call.scene_id));
  } else if (!call.object_element.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("object_element '", call.object_element, "' needs a scene_id"));
  }
  const std::string key = absl::StrCat(call.vkc_id, "|", call.scene_id, "|", call.object_element);
  {
    std::lock_guard lock(derived_mu_);
    auto it = planning_contexts_.find(key);
    if (it != planning_contexts_.end() && it->second.vkc.lock() == state->vkc &&
        it->second.scene.lock() == state->scene) {
      state->context = it->second.planning;
    }
  }
  if (!state->context) {
    // Non-owning: the context is used only while a call holds the VKC entry.
    std::shared_ptr<const Vkc> vkc(std::shared_ptr<const Vkc>(), &state->vkc->vkc);
    tasks::PlanningContextOptions options;
    if (state->scene) options.esdf_resolution = state->scene->resolution;
    AUTOMOMA_ASSIGN_OR_RETURN(
        state->context, tasks::BuildPlanningContext(vkc, *state->vkc->robot, state->scene ? &state->scene->scene : nullptr,
                                                    call.object_element, options));
    std::lock_guard lock(derived_mu_);
    PruneDerived(planning_contexts_);
    planning_contexts_[key] = {state->vkc, state->scene, nullptr, state->context};
  }
  if (call.items.empty()) return absl::InvalidArgumentError("Plan needs at least one item");
  state->call = std::move(call);
  state->done = std::move(done);
  std::vector<PlanWorkItem> items;
  for (size_t i = 0; i < state->call.items.size(); ++i) items.push_back({state, static_cast<int>(i)});
  const std::string context_key = absl::StrCat(key, "|", PlanOptionsKey(state->call.options));
  return plan_batcher_->Submit(context_key, std::move(items), &state->stop.stopped,
                               [state](std::vector<tasks::PlanResult> results) {
                                 PlanDone done = std::move(state->done);
                                 if (state->Stopped()) {
                                   done(state->StopStatus());
                                 } else {
                                   done(std::move(results));
                                 }
                               });
}

void ServerCore::PlanBatch(std::span<const BatchItem<PlanWorkItem>> items, std::span<tasks::PlanResult> results) {
  std::vector<tasks::PlanItem> batch;
  std::vector<size_t> slots;
  std::vector<PlanCallState*> calls;
  for (size_t i = 0; i < items.size(); ++i) {
    PlanCallState* state = items[i].item->state.get();
    if (state->Stopped()) {
      results[i].status = state->stop.client_cancelled ? tasks::PlanStatus::kCancelled : tasks::PlanStatus::kTimedOut;
      continue;
    }
    if (std::find(calls.begin(), calls.end(), state) == calls.end()) calls.push_back(state);
    batch.push_back(std::move(state->call.items[items[i].item->item]));
    // Randomness keyed by the item's place in ITS call, not in this batch:
    // the answer does not depend on which calls shared the batch.
    batch.back().stream_index = items[i].item->item;
    slots.push_back(i);
  }
  if (batch.empty()) return;
  PlanCallState& first = *calls.front();
  tasks::PlanOptions options = first.call.options;
  options.num_threads = 1;
  absl::StatusOr<std::vector<tasks::PlanResult>> planned =
      tasks::PlanTasks(*first.context, batch, options, BatchStop(calls));
  for (size_t k = 0; k < slots.size(); ++k) {
    if (planned.ok()) {
      results[slots[k]] = std::move((*planned)[k]);
    } else {
      results[slots[k]].status = tasks::PlanStatus::kInvalidInput;
      results[slots[k]].message = std::string(planned.status().message());
    }
  }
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

absl::StatusOr<std::shared_ptr<const LoadedScene>> ServerCore::FindScene(const std::string& id) {
  return scenes_.Get(id);
}

absl::StatusOr<ModelHandle> ServerCore::FindModel(const std::string& id) {
  if (id.rfind("vkc-", 0) == 0) {
    AUTOMOMA_ASSIGN_OR_RETURN(auto vkc, vkcs_.Get(id));
    return ModelHandle{vkc, &vkc->vkc.model, "vkc", &vkc->vkc, vkc->robot};
  }
  if (id.rfind("robot-", 0) == 0) {
    AUTOMOMA_ASSIGN_OR_RETURN(auto robot, robots_.Get(id));
    return ModelHandle{robot, &robot->model, "robot", nullptr, robot};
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
