#pragma once
// ServerCore: the state behind the handlers — asset policy, the content-hash
// caches of robots, objects, VKCs and scenes, the contexts derived from them,
// the batchers and the thread budget — and the domain operations the RPCs
// call. No gRPC or proto types here (handlers only translate,
// planner_service.cc); tests drive it in-process (server_core_test.cc).
//
// The implementation is split by concern: server_core.cc (caches, FK,
// validation, dataset jobs), asset_loading.cc (robots, objects, scenes, VKCs,
// job files through the asset policy), ik_dispatch.cc and plan_dispatch.cc
// (batched SolveIk and Plan).

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/stop.h"
#include "engine/dataset/job.h"
#include "engine/dataset/pipeline.h"
#include "engine/ik/ik.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/tasks/collision_ik.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/planner.h"
#include "engine/tasks/robot_motion.h"
#include "engine/validate/validator.h"
#include "engine/vkc/vkc.h"
#include "engine/vkc/vkc_task.h"
#include "server/asset_policy.h"
#include "server/config.h"
#include "server/derived_cache.h"
#include "server/dynamic_batcher.h"
#include "server/lru_cache.h"
#include "server/memory_budget.h"
#include "server/model_handle.h"

namespace automoma::server {

/// Where a request's asset comes from: a server path (checked against the
/// asset roots) or inline text. Inline robot/object YAML may only name files
/// by absolute paths, which are checked the same way.
struct AssetRequest {
  std::string path;
  std::string inline_text;
  std::map<std::string, std::string> package_roots;  // package → server folder
};

template <typename T>
struct Loaded {
  std::string id;
  std::shared_ptr<const T> value;
  bool cache_hit = false;
};

/// A scene and its ESDF over the scene bounds, built once at load.
struct LoadedScene {
  SceneDescription scene;
  std::shared_ptr<const sdf::Esdf> esdf;
  double resolution = 0.02;  // m
};

struct BuildVkcSpec {
  std::string robot_id;
  std::string object_id;
  std::optional<int> grasp_index;  // into the object's grasps, or
  std::optional<Grasp> grasp;      // an explicit grasp
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::map<std::string, double> object_state;  // original object convention; missing → defaults
  std::vector<std::string> task_joints;        // empty → the object's task joints
  /// Unset: the object's declared constraint (ObjectDescription::constraint;
  /// a rigid object without a fixed link is carried: kFree).
  std::optional<ChainConstraint> constraint;
  /// A loaded scene: the base's x/y limits are narrowed to its bounds
  /// (NarrowBaseToBounds). Empty: the robot's own limits.
  std::string scene_id;
};

/// One SolveIk request in engine terms. Goals of concurrent calls with the
/// same model id and options are solved together (one engine call per
/// batch); each goal's IkGoal::stream_index is its index in its own request,
/// so a goal's result does not depend on what it was batched with.
struct IkCall {
  std::string model_id;
  ModelHandle model;
  std::vector<IkGoal> goals;
  IkOptions options;  // time_budget_s is per goal here (the wire's meaning)
  /// Collision-aware IK (tasks::SolveCollisionFreeIk): ESDF + self sphere
  /// costs and a final FCL check against scene `scene_id`; without a scene
  /// id, self-collision only (costs and FCL). SubmitIk fills `collision`.
  bool check_collision = false;
  std::string scene_id;
  /// With a scene: the element that is the manipulated object (VKC models
  /// only), left out of the world like the planner does.
  std::string object_element;
  std::shared_ptr<const tasks::IkCollisionModel> collision;
  std::shared_ptr<const LoadedScene> scene;  // held while the call runs
  /// The call's deadline and client cancel, polled while queued and solving.
  StopCondition stop;
};

/// Per-goal results in goal order, or DEADLINE_EXCEEDED / CANCELLED when the
/// call was stopped before its goals were solved.
using IkDone = std::function<void(absl::StatusOr<std::vector<IkResult>>)>;

/// A validation context for trajectories of one VKC in one scene (or free
/// space), with the cache entries it points into.
struct ValidationHandle {
  std::shared_ptr<const LoadedVkc> vkc;
  std::shared_ptr<const LoadedScene> scene;  // null: no world checks
  std::shared_ptr<const validate::ValidationContext> context;
};

/// One Plan request in engine terms. Items of concurrent calls with the same
/// planning context and options are planned in one PlanTasks call per
/// batch. The engine keys an item's random streams by its index in the
/// engine call, so results equal an in-process PlanTasks on the request's
/// items when the request is planned alone (batching off, or no concurrent
/// request on the same context and options).
struct PlanCall {
  std::string vkc_id;
  std::string scene_id;        // empty: free space
  std::string object_element;  // scene element that is the manipulated object
  std::vector<tasks::PlanItem> items;
  tasks::PlanOptions options;  // num_threads is the server's
  /// The call's deadline and client cancel, polled while queued and planning.
  StopCondition stop;
};
using PlanDone = std::function<void(absl::StatusOr<std::vector<tasks::PlanResult>>)>;

/// A PlanMotion grasp goal (GraspGoal) in engine terms: the object
/// `object_id` standing still at X_WO (its URDF root in W) with its joints
/// at object_state, and the grasp the hand ends at.
struct MotionGraspGoal {
  std::string object_id;
  std::optional<int> grasp_index;  // into the object's grasps, or
  std::optional<Grasp> grasp;      // an explicit grasp (empty link: the handle link)
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::map<std::string, double> object_state;  // original convention; missing → defaults
  double pre_grasp_distance = 0.08;            // m along the approach axis
};

/// One PlanMotion item: the robot-motion item (start, joint or link-pose
/// goal, warm start), or with `grasp` set a grasp goal from `motion.start`.
struct MotionCallItem {
  tasks::RobotMotionItem motion;
  std::optional<MotionGraspGoal> grasp;
};

/// One PlanMotion request in engine terms. Joint and link-pose items of
/// concurrent calls with the same robot, scene and options are planned in
/// one tasks::PlanRobotMotion call per batch; grasp items in one free-hand
/// context (robot, object, grasp, placement, state, scene, element) the same
/// way, each by tasks::PlanApproach. Randomness is keyed by an item's index
/// in its own call, as Plan's.
struct PlanMotionCall {
  std::string robot_id;
  std::string scene_id;        // empty: free space
  std::string object_element;  // grasp goals: the scene element the object replaces
  std::vector<MotionCallItem> items;
  tasks::PlanOptions options;  // num_threads is the server's
  tasks::RobotMotionOptions motion;
  StopCondition stop;
};

/// Link poses of a batch of configurations: poses[c][k] is X_W of links[k] at
/// configuration c.
struct FkBatch {
  std::vector<int> links;
  std::vector<std::vector<Eigen::Isometry3d>> poses;
};

/// A trajectory to validate: waypoints (n × T) sampled every dt seconds.
struct TimedWaypoints {
  Eigen::MatrixXd waypoints;
  double dt = 0.0;
};

/// Observers of the server's batchers (metrics).
struct CoreObservers {
  BatcherObserver ik;
  BatcherObserver plan;
  BatcherObserver motion;
};

class ServerCore {
 public:
  explicit ServerCore(const ServerConfig& config, CoreObservers observers = {});
  ~ServerCore();

  const ServerConfig& config() const { return config_; }
  int worker_threads() const { return worker_threads_; }
  double uptime_s() const;

  /// Loads a robot config or bare URDF. `collision_spheres` (a cuRobo robot
  /// YAML or a bare sphere file, through the asset policy like every file)
  /// replaces the spheres the config declares; absent, the config's cuRobo
  /// YAML's collision_spheres when it has any, else the spheres are fitted.
  /// The id hashes the sphere source with the rest. Errors: the loaders',
  /// PERMISSION_DENIED outside the asset roots, INVALID_ARGUMENT for a sphere
  /// file that does not parse (naming its line), declares no sphere or names
  /// a link the robot does not have.
  absl::StatusOr<Loaded<LoadedRobot>> LoadRobot(
      const AssetRequest& request, const std::optional<AssetRequest>& collision_spheres = {});
  absl::StatusOr<Loaded<ObjectDescription>> LoadObject(const AssetRequest& request);
  absl::StatusOr<Loaded<LoadedVkc>> BuildVkc(const BuildVkcSpec& spec);
  /// Loads a scene and builds its ESDF at `resolution` (m; 0 = 0.02).
  /// RESOURCE_EXHAUSTED before building when the ESDF's estimate (voxels ×
  /// 4 B) exceeds the cache budget, or cannot fit beside the entries calls
  /// hold; otherwise older entries are evicted to make room first. Also
  /// RESOURCE_EXHAUSTED for a grid above automoma::limits::kMaxEsdfVoxels
  /// (checked before allocating); DeadlineExceeded / Cancelled when `stop`
  /// (the call's) fires during the build.
  absl::StatusOr<Loaded<LoadedScene>> LoadScene(const AssetRequest& request, double resolution,
                                                const StopCondition& stop = {});

  /// A robot or VKC by id (NOT_FOUND says whether it was evicted).
  absl::StatusOr<ModelHandle> FindModel(const std::string& id);
  /// A robot by id (NOT_FOUND says whether it was evicted).
  absl::StatusOr<std::shared_ptr<const LoadedRobot>> FindRobot(const std::string& id);

  /// FK of every configuration (each of size num_dofs, finite) at the named
  /// links (empty: every link, in model order). Errors: InvalidArgument for an
  /// unknown link or a bad configuration (naming its index); the stop's
  /// deadline/cancel as DEADLINE_EXCEEDED / CANCELLED.
  absl::StatusOr<FkBatch> ForwardKinematics(const ModelHandle& model,
                                            std::span<const Eigen::VectorXd> configurations,
                                            const std::vector<std::string>& link_names,
                                            const StopCondition& stop);

  /// Validates each trajectory (validate::ValidateTrajectory) in `handle`'s
  /// context; reports in order. DEADLINE_EXCEEDED / CANCELLED when the stop
  /// fires before the last one (saying how many were done).
  absl::StatusOr<std::vector<validate::ValidationReport>> ValidateTrajectories(
      const ValidationHandle& handle, std::span<const TimedWaypoints> trajectories,
      const validate::ValidationOptions& options, const StopCondition& stop);

  /// Queues an IK call. Errors at once: InvalidArgument for bad options,
  /// UNAVAILABLE with a retry hint (overload.h) when the queue is full,
  /// RESOURCE_EXHAUSTED when its collision context cannot fit the cache
  /// budget (estimated before building). Otherwise `done` runs exactly
  /// once, on a batch worker. Stopping (deadline, cancel) is checked before
  /// every batch and inside the solver; a stopped call's remaining goals are
  /// skipped and the solver stops when every call of its batch is stopped.
  absl::Status SubmitIk(IkCall call, IkDone done);

  /// The collision model of a robot or VKC in scene `scene_id` ("" = self
  /// only), built once per (model id, scene id) and rebuilt when either was
  /// reloaded. Robot: spheres fitted to every link (covering, as the
  /// planner), self mask + FCL checker of tasks::BuildIkCollisionModel, the
  /// scene without its "floor"-tagged elements (ESDF at the scene's
  /// resolution over its bounds, FCL world). VKC: the planner's context
  /// (tasks::BuildPlanningContext with `object_element` left out of the
  /// scene; empty: the scene is taken as is). Errors: NOT_FOUND ids,
  /// INVALID_ARGUMENT for an object element on a robot model or an unknown
  /// element, sphere/mesh/ESDF errors.
  absl::StatusOr<std::shared_ptr<const tasks::IkCollisionModel>> GetIkCollisionModel(
      const std::string& model_id, const ModelHandle& model, const std::string& scene_id,
      const std::shared_ptr<const LoadedScene>& scene, const std::string& object_element);

  /// The VKC by id (NOT_FOUND says whether it was evicted).
  absl::StatusOr<std::shared_ptr<const LoadedVkc>> FindVkc(const std::string& id);

  /// The validator of `vkc_id` in `scene_id` ("" = free space), built once
  /// per (vkc, scene, object element) and rebuilt if either was reloaded.
  /// `object_element` (may be empty) is left out of the world. Errors:
  /// NOT_FOUND ids, InvalidArgument (unknown element), mesh errors,
  /// RESOURCE_EXHAUSTED (cannot fit the cache budget).
  absl::StatusOr<ValidationHandle> GetValidationContext(const std::string& vkc_id,
                                                        const std::string& scene_id,
                                                        const std::string& object_element);

  /// Builds (once per vkc, scene, element) the planning context and queues
  /// the call's items; `done` runs once on a batch worker. Errors at once:
  /// NOT_FOUND ids, InvalidArgument (bad options, unknown element),
  /// UNAVAILABLE + retry hint (queue full), RESOURCE_EXHAUSTED (the context
  /// cannot fit the cache budget).
  absl::Status SubmitPlan(PlanCall call, PlanDone done);

  /// Builds (once per robot and scene; per free-hand world for grasp goals)
  /// the contexts and queues the call's items; `done` runs once on a batch
  /// worker with one result per item, in item order. Errors at once:
  /// NOT_FOUND ids (robot, scene, a grasp goal's object), INVALID_ARGUMENT
  /// naming the item and field (a grasp index out of range, an unknown
  /// object joint or link, object_element without a scene or without a
  /// grasp goal, an unknown element), UNAVAILABLE + retry hint (queue full),
  /// RESOURCE_EXHAUSTED (a context cannot fit the cache budget).
  absl::Status SubmitPlanMotion(PlanMotionCall call, PlanDone done);

  /// Loads and validates a dataset job (engine/dataset/job.h). The job
  /// file, its robot and scene files (and the files those name) must lie in
  /// the asset roots (PERMISSION_DENIED otherwise); so must the output
  /// folder (`output_dir` if non-empty, else the job's), which must exist or
  /// have an existing parent there. `seed` != 0 overrides the job's seed.
  absl::StatusOr<ValidatedJob> PrepareDatasetJob(const AssetRequest& job,
                                                 const std::string& output_dir, uint64_t seed);

  /// Runs a prepared job (RunJob with the engine/tasks planner) on the
  /// caller's thread with the server's worker-thread budget. `progress` is
  /// called after every unit. A cancel is not an error (summary.cancelled).
  /// At most config.max_concurrent_jobs run at once (each takes
  /// worker_threads threads for hours): beyond, ResourceExhausted at once.
  /// FailedPrecondition when another job (of this or another process) holds
  /// the output folder (RunJob's lock).
  absl::StatusOr<JobSummary> RunDatasetJob(const ValidatedJob& job, bool resume,
                                           const StopCondition& stop,
                                           const ProgressCallback& progress);

  struct CacheView {
    std::string kind;
    CacheStats stats;
    std::vector<CacheEntryInfo> entries;
  };
  /// Every cache kind (robot, object, vkc, scene, and the derived
  /// ik_collision_model, validation_context, planning_context,
  /// motion_context, free_hand_context), or one. All
  /// count against one budget: the sum of their bytes is cache_bytes().
  std::vector<CacheView> ListCache(const std::string& kind);
  /// The kinds ListCache knows.
  static const std::vector<std::string>& CacheKinds();
  /// Estimated bytes of everything cached (≤ config().cache_budget_bytes).
  uint64_t cache_bytes() { return budget_.used_bytes(); }
  CacheBudget& cache_budget() { return budget_; }
  /// ESDF builds started (scene loads, derived contexts with a scene): a
  /// refused oversize request must not have started one (tests).
  uint64_t esdf_builds_started() const { return esdf_builds_started_.load(); }
  /// Evicts the ids (or everything unheld when all=true, derived contexts
  /// included) and what was built from them; returns evicted and in-use
  /// ids. Unknown ids are NOT_FOUND.
  absl::StatusOr<std::pair<std::vector<std::string>, std::vector<std::string>>> Evict(
      const std::vector<std::string>& ids, bool all);

 private:
  /// Load options whose package roots (server folders) and every file go
  /// through `files`; a missing mesh is an error.
  absl::StatusOr<UrdfLoadOptions> ResolvePackages(const std::map<std::string, std::string>& roots,
                                                  const FileResolver& files) const;

  ServerConfig config_;
  int worker_threads_;
  std::atomic<int> dataset_jobs_{0};  // RunDatasetJob calls in progress
  AssetPolicy policy_;
  std::chrono::steady_clock::time_point start_time_ = std::chrono::steady_clock::now();
  // One budget over every cache below (declared first: it outlives them).
  CacheBudget budget_;
  std::atomic<uint64_t> esdf_builds_started_{0};
  LruCache<LoadedRobot> robots_;
  LruCache<ObjectDescription> objects_;
  LruCache<LoadedVkc> vkcs_;
  LruCache<LoadedScene> scenes_;

  struct IkCallState;
  struct IkWorkItem {
    std::shared_ptr<IkCallState> state;
    int goal = 0;
  };
  void SolveIkBatch(std::span<const BatchItem<IkWorkItem>> items, std::span<IkResult> results);

  /// The planning context of a VKC in a scene (or free space), built once
  /// per (vkc, scene, element).
  absl::StatusOr<std::shared_ptr<const tasks::PlanningContext>> GetPlanningContext(
      const std::string& vkc_id, const std::shared_ptr<const LoadedVkc>& vkc,
      const std::string& scene_id, const std::shared_ptr<const LoadedScene>& scene,
      const std::string& object_element);

  /// Before building a context derived from `scene` (may be null): refuses
  /// (RESOURCE_EXHAUSTED) when its upper-bound estimate cannot fit the
  /// budget, else evicts to make room for it.
  absl::Status MakeRoomForContext(const char* what, const std::string& key,
                                  const std::shared_ptr<const LoadedScene>& scene, bool with_esdf);

  // Derived contexts, keyed by "model|scene|element"; they point into the
  // model and scene entries without owning them (so those stay evictable),
  // are used only while a call holds the entries, count against the budget
  // and are dropped when an entry they were built from is evicted. A VKC's
  // IK collision model is its planning context's (not cached twice).
  DerivedCache<validate::ValidationContext, LoadedVkc, LoadedScene> validation_contexts_;
  DerivedCache<tasks::PlanningContext, LoadedVkc, LoadedScene> planning_contexts_;
  DerivedCache<tasks::IkCollisionModel, void, LoadedScene> ik_collision_models_;
  // PlanMotion: the robot-motion context per "robot|scene", and the free-hand
  // world of grasp goals per "robot|object|grasp|X_WO|state|scene|element".
  DerivedCache<tasks::PlanningContext, LoadedRobot, LoadedScene> motion_contexts_;
  DerivedCache<tasks::FreeHandContext, LoadedRobot, ObjectDescription, LoadedScene>
      free_hand_contexts_;

  absl::StatusOr<std::shared_ptr<const tasks::PlanningContext>> GetMotionContext(
      const std::string& robot_id, const std::shared_ptr<const LoadedRobot>& robot,
      const std::string& scene_id, const std::shared_ptr<const LoadedScene>& scene);
  struct GraspWorld;
  absl::StatusOr<GraspWorld> GetGraspWorld(const PlanMotionCall& call, int index,
                                           const std::shared_ptr<const LoadedRobot>& robot,
                                           const std::shared_ptr<const LoadedScene>& scene);

  struct PlanCallState;
  struct PlanWorkItem {
    std::shared_ptr<PlanCallState> state;
    int item = 0;
  };
  void PlanBatch(std::span<const BatchItem<PlanWorkItem>> items,
                 std::span<tasks::PlanResult> results);

  struct MotionCallState;
  struct MotionGroup;
  struct MotionWorkItem {
    std::shared_ptr<MotionCallState> state;
    int item = 0;
    int group = 0;
  };
  void PlanMotionBatch(std::span<const BatchItem<MotionWorkItem>> items,
                       std::span<tasks::PlanResult> results);

  // Last members: their workers stop before the caches go.
  std::unique_ptr<DynamicBatcher<IkWorkItem, IkResult>> ik_batcher_;
  std::unique_ptr<DynamicBatcher<PlanWorkItem, tasks::PlanResult>> plan_batcher_;
  std::unique_ptr<DynamicBatcher<MotionWorkItem, tasks::PlanResult>> motion_batcher_;
};

/// Rough resident size of a tree / model, for cache accounting.
uint64_t EstimateBytes(const KinematicTree& tree);
uint64_t EstimateBytes(const Model& model);

}  // namespace automoma::server
