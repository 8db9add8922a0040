// ServerCore: construction, the caches, and the unbatched operations (FK,
// validation, dataset jobs). Loading is in asset_loading.cc, SolveIk and
// Plan dispatch in ik_dispatch.cc and plan_dispatch.cc.
#include "server/server_core.h"

#include <algorithm>
#include <set>
#include <thread>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/dataset/task_planner.h"
#include "engine/validate/collision_world.h"
#include "server/context_bytes.h"

namespace automoma::server {
namespace {

// DEADLINE_EXCEEDED / CANCELLED for a stop after `done` of `total` `what`.
absl::Status StoppedAfter(const StopCondition& stop, const char* rpc, size_t done, size_t total,
                          const char* what) {
  if (stop.Cancelled())
    return absl::CancelledError(absl::StrCat(rpc, " was cancelled by the client"));
  return absl::DeadlineExceededError(
      absl::StrCat(rpc, " deadline passed after ", done, " of ", total, " ", what));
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
  return sizeof(Model) +
         model.num_links * (sizeof(Eigen::Isometry3d) + sizeof(Eigen::Vector3d) + 96) +
         model.num_dofs * 64;
}

ServerCore::ServerCore(const ServerConfig& config, CoreObservers observers)
    : config_(config),
      worker_threads_(config.worker_threads > 0
                          ? config.worker_threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
      policy_(config.asset_roots),
      budget_(config.cache_budget_bytes),
      robots_("robot", &budget_),
      objects_("object", &budget_),
      vkcs_("vkc", &budget_),
      scenes_("scene", &budget_),
      validation_contexts_("validation_context", &budget_),
      planning_contexts_("planning_context", &budget_),
      ik_collision_models_("ik_collision_model", &budget_),
      motion_contexts_("motion_context", &budget_),
      free_hand_contexts_("free_hand_context", &budget_) {
  BatcherOptions batching;
  batching.enabled = config.batching;
  batching.max_batch_size = config.solver_batch_size;
  batching.max_wait = std::chrono::microseconds(config.batch_wait_us);
  batching.max_queued_items = config.max_queued_items;
  batching.num_workers = worker_threads_;
  ik_batcher_ = std::make_unique<DynamicBatcher<IkWorkItem, IkResult>>(
      batching,
      [this](const std::string&, std::span<const BatchItem<IkWorkItem>> items,
             std::span<IkResult> results) { SolveIkBatch(items, results); },
      std::move(observers.ik));
  plan_batcher_ = std::make_unique<DynamicBatcher<PlanWorkItem, tasks::PlanResult>>(
      batching,
      [this](const std::string&, std::span<const BatchItem<PlanWorkItem>> items,
             std::span<tasks::PlanResult> results) { PlanBatch(items, results); },
      std::move(observers.plan));
  motion_batcher_ = std::make_unique<DynamicBatcher<MotionWorkItem, tasks::PlanResult>>(
      batching,
      [this](const std::string&, std::span<const BatchItem<MotionWorkItem>> items,
             std::span<tasks::PlanResult> results) { PlanMotionBatch(items, results); },
      std::move(observers.motion));
}

ServerCore::~ServerCore() {
  ik_batcher_.reset();
  plan_batcher_.reset();
  motion_batcher_.reset();
}

double ServerCore::uptime_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
}

// ---------------------------------------------------------------- validation and planning

absl::StatusOr<std::shared_ptr<const LoadedVkc>> ServerCore::FindVkc(const std::string& id) {
  return vkcs_.Get(id);
}

absl::StatusOr<ValidationHandle> ServerCore::GetValidationContext(
    const std::string& vkc_id, const std::string& scene_id, const std::string& object_element) {
  ValidationHandle handle;
  AUTOMOMA_ASSIGN_OR_RETURN(handle.vkc, vkcs_.Get(vkc_id));
  if (!scene_id.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(handle.scene, scenes_.Get(scene_id));
  } else if (!object_element.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("object_element '", object_element, "' needs a scene_id"));
  }
  const std::string key = absl::StrCat(vkc_id, "|", scene_id, "|", object_element);
  handle.context = validation_contexts_.Find(key, handle.vkc, handle.scene);
  if (handle.context) return handle;
  AUTOMOMA_RETURN_IF_ERROR(
      MakeRoomForContext("validation context", key, handle.scene, /*with_esdf=*/false));
  std::optional<validate::SceneCollisionWorld> world;
  validate::ValidationContextOptions options;
  if (handle.scene) {
    std::set<std::string> exclude;
    if (!object_element.empty()) exclude.insert(object_element);
    AUTOMOMA_ASSIGN_OR_RETURN(world, validate::BuildCollisionWorld(handle.scene->scene, exclude));
    // As the planner's validator: the floor checked against every link but
    // those resting on it (base, wheels; a pushed object's body).
    options.floor_elements = world->ElementsTagged(handle.scene->scene, "floor");
    options.scene_bounds_W = handle.scene->scene.bounds;  // absurd base poses: invalid input
  }
  AUTOMOMA_ASSIGN_OR_RETURN(
      validate::ValidationContext context,
      validate::MakeValidationContext(handle.vkc->vkc, handle.vkc->robot.get(),
                                      world ? &world->world : nullptr, options));
  auto built = std::make_shared<const validate::ValidationContext>(std::move(context));
  const uint64_t bytes = ApproxBytes(*built);
  AUTOMOMA_ASSIGN_OR_RETURN(
      handle.context, validation_contexts_.Insert(key, key, std::move(built), bytes,
                                                  {vkc_id, scene_id}, handle.vkc, handle.scene));
  return handle;
}

absl::StatusOr<std::vector<validate::ValidationReport>> ServerCore::ValidateTrajectories(
    const ValidationHandle& handle, std::span<const TimedWaypoints> trajectories,
    const validate::ValidationOptions& options, const StopCondition& stop) {
  if (handle.context == nullptr)
    return absl::InvalidArgumentError("Validate: no validation context");
  std::vector<validate::ValidationReport> reports;
  reports.reserve(trajectories.size());
  for (const TimedWaypoints& t : trajectories) {
    if (stop.ShouldStop())
      return StoppedAfter(stop, "Validate", reports.size(), trajectories.size(), "trajectories");
    reports.push_back(
        validate::ValidateTrajectory(*handle.context, t.waypoints, t.dt, options, stop));
    // Stopped inside the trajectory: no verdict to report.
    if (reports.back().stop_reason != StopReason::kNone)
      return StoppedAfter(stop, "Validate", reports.size() - 1, trajectories.size(),
                          "trajectories");
  }
  return reports;
}

absl::StatusOr<FkBatch> ServerCore::ForwardKinematics(
    const ModelHandle& handle, std::span<const Eigen::VectorXd> configurations,
    const std::vector<std::string>& link_names, const StopCondition& stop) {
  if (handle.empty()) return absl::InvalidArgumentError("ForwardKinematics: no model");
  const Model& model = handle.model();
  FkBatch out;
  for (const std::string& name : link_names) {
    const int link = model.LinkIndex(name);
    if (link < 0)
      return absl::InvalidArgumentError(
          absl::StrCat("links: '", name, "' is not a link of the model"));
    out.links.push_back(link);
  }
  if (out.links.empty()) {
    for (int i = 0; i < model.num_links; ++i) out.links.push_back(i);
  }
  Data data(model);
  out.poses.reserve(configurations.size());
  for (size_t c = 0; c < configurations.size(); ++c) {
    const Eigen::VectorXd& q = configurations[c];
    if (q.size() != model.num_dofs || !q.allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "configurations[", c, "] must be ", model.num_dofs, " finite values, got ", q.size()));
    }
    if ((c & 63) == 63 && stop.ShouldStop()) {
      return StoppedAfter(stop, "ForwardKinematics", c, configurations.size(), "configurations");
    }
    automoma::ForwardKinematics(model, data, q);
    std::vector<Eigen::Isometry3d>& poses = out.poses.emplace_back();
    poses.reserve(out.links.size());
    for (const int link : out.links) poses.push_back(data.X_WL[link]);
  }
  return out;
}

absl::StatusOr<JobSummary> ServerCore::RunDatasetJob(const ValidatedJob& job, bool resume,
                                                     const StopCondition& stop,
                                                     const ProgressCallback& progress) {
  // A slot for the job's whole run, taken before any file is touched; a
  // refused call never holds one.
  int running = dataset_jobs_.load();
  do {
    if (running >= config_.max_concurrent_jobs) {
      return absl::ResourceExhaustedError(absl::StrCat(
          running, " dataset jobs are running (max_concurrent_jobs = ", config_.max_concurrent_jobs,
          "); retry when one has finished"));
    }
  } while (!dataset_jobs_.compare_exchange_weak(running, running + 1));
  struct Release {
    std::atomic<int>& count;
    ~Release() { count.fetch_sub(1); }
  } release{dataset_jobs_};
  RunOptions options;
  options.resume = resume;
  options.num_threads = worker_threads_;
  options.stop = stop;
  options.planner = MakeTaskPlanner(job);
  options.planner_name = "tasks";
  return RunJob(job, options, progress);
}

absl::StatusOr<std::shared_ptr<const LoadedRobot>> ServerCore::FindRobot(const std::string& id) {
  if (id.rfind("robot-", 0) != 0) {
    return absl::NotFoundError(absl::StrCat("unknown robot id '", id, "' (expected a robot- id)"));
  }
  return robots_.Get(id);
}

absl::StatusOr<ModelHandle> ServerCore::FindModel(const std::string& id) {
  if (id.rfind("vkc-", 0) == 0) {
    AUTOMOMA_ASSIGN_OR_RETURN(auto vkc, vkcs_.Get(id));
    return ModelHandle(std::move(vkc));
  }
  if (id.rfind("robot-", 0) == 0) {
    AUTOMOMA_ASSIGN_OR_RETURN(auto robot, robots_.Get(id));
    return ModelHandle(std::move(robot));
  }
  return absl::NotFoundError(
      absl::StrCat("unknown model id '", id, "' (expected a robot- or vkc- id)"));
}

const std::vector<std::string>& ServerCore::CacheKinds() {
  static const std::vector<std::string> kinds = {"robot",
                                                 "object",
                                                 "vkc",
                                                 "scene",
                                                 "ik_collision_model",
                                                 "validation_context",
                                                 "planning_context",
                                                 "motion_context",
                                                 "free_hand_context"};
  return kinds;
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
  add(ik_collision_models_.cache());
  add(validation_contexts_.cache());
  add(planning_contexts_.cache());
  add(motion_contexts_.cache());
  add(free_hand_contexts_.cache());
  return views;
}

absl::Status ServerCore::MakeRoomForContext(const char* what, const std::string& key,
                                            const std::shared_ptr<const LoadedScene>& scene,
                                            bool with_esdf) {
  EsdfEstimate field;
  if (scene != nullptr && scene->esdf != nullptr) {
    field.dims = scene->esdf->spec().dims;
    field.resolution = scene->resolution;
  }
  const uint64_t bytes =
      DerivedContextUpperBound(field, scene ? &scene->scene : nullptr, with_esdf);
  return budget_.MakeRoom(
      bytes, absl::StrCat(what, " '", key, "' needs up to ~", MiB(bytes),
                          scene && with_esdf ? absl::StrCat(" (", field.Describe(), ")") : ""));
}

absl::StatusOr<std::pair<std::vector<std::string>, std::vector<std::string>>> ServerCore::Evict(
    const std::vector<std::string>& ids, bool all) {
  std::vector<std::string> evicted, in_use;
  if (all) {
    // Everything unheld, derived contexts included, in rounds (a VKC's
    // robot is free once the VKC is gone); then what is left is in use.
    for (auto& [kind, key] : budget_.EvictAllUnheld()) {
      if (key.find('|') == std::string::npos) evicted.push_back(key);  // not a derived key
    }
    for (auto& id : robots_.Ids()) in_use.push_back(id);
    for (auto& id : objects_.Ids()) in_use.push_back(id);
    for (auto& id : vkcs_.Ids()) in_use.push_back(id);
    for (auto& id : scenes_.Ids()) in_use.push_back(id);
  }
  std::vector<std::string> targets = ids;
  // VKCs first: they hold their robot.
  std::stable_sort(targets.begin(), targets.end(), [](const std::string& a, const std::string& b) {
    return (a.rfind("vkc-", 0) == 0) > (b.rfind("vkc-", 0) == 0);
  });
  for (const auto& id : targets) {
    if (all && (std::find(evicted.begin(), evicted.end(), id) != evicted.end() ||
                std::find(in_use.begin(), in_use.end(), id) != in_use.end()))
      continue;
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
