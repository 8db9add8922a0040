#include "server/planner_service.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "engine/common/version.h"
#include "engine/dataset/pipeline.h"
#include "server/overload.h"
#include "server/status_conversion.h"
#include "server/wire_conversion.h"

namespace automoma::server {
namespace {

// The end of a batched Plan / PlanMotion call: results to the wire (states
// named by `dof_names`), outcomes and valid trajectories to the metrics.
void FinishPlanCall(grpc::ServerUnaryReactor* reactor, v1::PlanResponse* response,
                    const std::vector<std::string>& dof_names, Metrics* metrics, const char* method,
                    absl::StatusOr<std::vector<tasks::PlanResult>> results) {
  if (!results.ok()) {
    reactor->Finish(ToGrpcStatus(results.status()));
    return;
  }
  int valid = 0;
  for (const tasks::PlanResult& result : *results) {
    PlanResultToWire(result, dof_names, response->add_results());
    valid += result.status == tasks::PlanStatus::kSuccess;
    if (metrics)
      metrics->RecordOutcome(method, v1::ItemStatus_Name(PlanStatusToWire(result.status)));
  }
  if (metrics && valid > 0) metrics->AddValidTrajectories(valid);
  reactor->Finish(grpc::Status::OK);
}

// The gRPC status of `status`; an overload's retry hint goes out as the
// standard "grpc-retry-pushback-ms" trailer (must precede Finish).
grpc::Status WithPushback(grpc::CallbackServerContext* context, const absl::Status& status) {
  if (const std::optional<int64_t> ms = RetryPushbackMs(status)) {
    context->AddTrailingMetadata(kRetryPushbackTrailer, std::to_string(*ms));
  }
  return ToGrpcStatus(status);
}

// Runs a handler body that returns absl::Status and finishes the call with it.
template <typename Body>
grpc::ServerUnaryReactor* Finish(grpc::CallbackServerContext* context, Body&& body) {
  auto* reactor = context->DefaultReactor();
  reactor->Finish(WithPushback(context, body()));
  return reactor;
}

absl::Status CheckBatchSize(int size, int limit, const char* what) {
  if (size > limit) {
    return absl::ResourceExhaustedError(
        absl::StrCat(size, " ", what, " exceed the server's max_batch_size of ", limit));
  }
  return absl::OkStatus();
}

absl::StatusOr<ChainConstraint> FromWire(v1::ChainConstraint c) {
  switch (c) {
    case v1::CHAIN_CONSTRAINT_UNSPECIFIED:
    case v1::FIXED:
      return ChainConstraint::kFixed;
    case v1::PLANAR:
      return ChainConstraint::kPlanar;
    case v1::FREE:
      return ChainConstraint::kFree;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("unknown chain constraint ", static_cast<int>(c)));
  }
}

// The call's gRPC deadline on the steady clock; none when infinite.
std::optional<std::chrono::steady_clock::time_point> SteadyDeadline(
    const grpc::CallbackServerContext& context) {
  const auto deadline = context.deadline();
  const auto now = std::chrono::system_clock::now();
  if (deadline >= now + std::chrono::hours(24 * 365)) return std::nullopt;
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(deadline - now);
}

// The call's stop: its gRPC deadline and its client's cancel, polled by the
// engine's loops (IsCancelled is thread-safe and cheap).
StopCondition CallStop(grpc::CallbackServerContext* context) {
  StopCondition stop;
  stop.deadline = SteadyDeadline(*context);
  stop.callback = [context] { return context->IsCancelled(); };
  return stop;
}

}  // namespace

PlannerService::PlannerService(ServerCore* core, Metrics* metrics)
    : core_(core),
      metrics_(metrics),
      max_inflight_(core->config().max_inflight_calls > 0 ? core->config().max_inflight_calls
                                                          : 4 * core->worker_threads()) {}

PlannerService::Admission::Admission(Admission&& other) noexcept
    : service_(other.service_), start_(other.start_) {
  other.service_ = nullptr;
}

PlannerService::Admission::~Admission() {
  if (service_ == nullptr) return;
  const int64_t us = std::chrono::duration_cast<std::chrono::microseconds>(
                         std::chrono::steady_clock::now() - start_)
                         .count();
  const int64_t avg = service_->call_us_.load(std::memory_order_relaxed);
  service_->call_us_.store(avg == 0 ? us : (4 * avg + us) / 5, std::memory_order_relaxed);
  service_->inflight_.fetch_sub(1);
}

absl::StatusOr<PlannerService::Admission> PlannerService::Admit(const char* rpc) {
  if (draining_) {
    return Overloaded(absl::StrCat(rpc,
                                   ": server is draining (shutting down); retry on another "
                                   "replica or after the restart"),
                      1000);
  }
  const int running = inflight_.fetch_add(1);
  if (running >= max_inflight_) {
    inflight_.fetch_sub(1);
    // A slot frees in about one average call.
    const int64_t retry_ms = std::max<int64_t>(10, call_us_.load() / 1000);
    return Overloaded(absl::StrCat("server overloaded: ", running, " calls in flight (",
                                   "max_inflight_calls = ", max_inflight_, "); ", rpc,
                                   " refused, retry after ~", retry_ms, " ms"),
                      retry_ms);
  }
  return Admission(this);  // releases the slot when the handler is done
}

std::shared_ptr<void> PlannerService::TrackCall() {
  active_.fetch_add(1);
  return std::shared_ptr<void>(nullptr, [this](void*) { active_.fetch_sub(1); });
}

std::vector<std::string> PlannerService::ImplementedRpcs() {
  return {"GetServerInfo",     "LoadRobot", "LoadObject", "LoadScene",  "BuildVkc",
          "ForwardKinematics", "SolveIk",   "Plan",       "PlanMotion", "Validate",
          "GenerateDataset",   "ListCache", "Evict"};
}

grpc::ServerUnaryReactor* PlannerService::GetServerInfo(Context* context,
                                                        const v1::GetServerInfoRequest*,
                                                        v1::ServerInfo* response) {
  return Finish(context, [&] {
    response->set_version(std::string(kVersion));
    response->set_build_flags(std::string(BuildFlags()));
    response->set_backend("cpu");
    response->set_worker_threads(core_->worker_threads());
    response->set_uptime_s(core_->uptime_s());
    response->set_cache_budget_bytes(core_->config().cache_budget_bytes);
    response->set_max_batch_size(core_->config().max_batch_size);
    for (const auto& view : core_->ListCache("")) {
      auto* summary = response->add_caches();
      summary->set_kind(view.kind);
      summary->set_entries(view.stats.entries);
      summary->set_bytes(view.stats.bytes);
    }
    for (const auto& name : ImplementedRpcs()) response->add_implemented_rpcs(name);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* PlannerService::LoadRobot(Context* context,
                                                    const v1::LoadRobotRequest* request,
                                                    v1::LoadRobotResponse* response) {
  return Finish(context, [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("LoadRobot"));
    const auto active = TrackCall();
    AUTOMOMA_ASSIGN_OR_RETURN(const AssetRequest asset, AssetFromWire(request->config(), "config"));
    std::optional<AssetRequest> spheres;
    if (request->has_collision_spheres()) {
      AUTOMOMA_ASSIGN_OR_RETURN(spheres,
                                AssetFromWire(request->collision_spheres(), "collision_spheres"));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(const auto loaded, core_->LoadRobot(asset, spheres));
    const RobotDescription& robot = loaded.value->robot;
    response->set_sphere_source(loaded.value->sphere_source);
    response->set_num_spheres(static_cast<uint32_t>(loaded.value->num_spheres));
    response->set_robot_id(loaded.id);
    response->set_cache_hit(loaded.cache_hit);
    for (const auto& n : robot.model.dof_names) response->add_dof_names(n);
    for (const auto& n : robot.model.link_names) response->add_link_names(n);
    response->set_end_effector_link(robot.end_effector_link);
    for (int i = 0; i < robot.model.num_dofs; ++i) {
      response->add_lower_limits(robot.model.lower[i]);
      response->add_upper_limits(robot.model.upper[i]);
      response->add_joint_weights(robot.joint_weights[i]);
    }
    for (const auto& w : robot.warnings) response->add_warnings(w);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* PlannerService::LoadObject(Context* context,
                                                     const v1::LoadObjectRequest* request,
                                                     v1::LoadObjectResponse* response) {
  return Finish(context, [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("LoadObject"));
    const auto active = TrackCall();
    AUTOMOMA_ASSIGN_OR_RETURN(const AssetRequest asset, AssetFromWire(request->config(), "config"));
    AUTOMOMA_ASSIGN_OR_RETURN(const auto loaded, core_->LoadObject(asset));
    const ObjectDescription& object = *loaded.value;
    response->set_object_id(loaded.id);
    response->set_cache_hit(loaded.cache_hit);
    for (const auto& [name, value] : object.default_joint_values) response->add_joint_names(name);
    for (const auto& link : object.tree.links) response->add_link_names(link.name);
    response->set_fixed_link(object.fixed_link);
    for (const auto& g : object.grasps) {
      auto* grasp = response->add_grasps();
      grasp->set_name(g.name);
      grasp->set_link(g.link);
      PoseToWire(g.X_HG, grasp->mutable_x_hg());
    }
    for (const auto& w : object.warnings) response->add_warnings(w);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* PlannerService::LoadScene(Context* context,
                                                    const v1::LoadSceneRequest* request,
                                                    v1::LoadSceneResponse* response) {
  return Finish(context, [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("LoadScene"));
    const auto active = TrackCall();
    AUTOMOMA_ASSIGN_OR_RETURN(const AssetRequest asset, AssetFromWire(request->scene(), "scene"));
    AUTOMOMA_ASSIGN_OR_RETURN(
        const auto loaded, core_->LoadScene(asset, request->esdf_resolution(), CallStop(context)));
    const SceneDescription& scene = loaded.value->scene;
    response->set_scene_id(loaded.id);
    response->set_cache_hit(loaded.cache_hit);
    const Eigen::Vector3d lo = scene.bounds.min(), hi = scene.bounds.max();
    response->mutable_bounds_min()->set_x(lo.x());
    response->mutable_bounds_min()->set_y(lo.y());
    response->mutable_bounds_min()->set_z(lo.z());
    response->mutable_bounds_max()->set_x(hi.x());
    response->mutable_bounds_max()->set_y(hi.y());
    response->mutable_bounds_max()->set_z(hi.z());
    response->set_num_elements(scene.elements.size());
    for (const auto& w : scene.warnings) response->add_warnings(w);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* PlannerService::BuildVkc(Context* context,
                                                   const v1::BuildVkcRequest* request,
                                                   v1::BuildVkcResponse* response) {
  return Finish(context, [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("BuildVkc"));
    const auto active = TrackCall();
    BuildVkcSpec spec;
    spec.robot_id = request->robot_id();
    spec.object_id = request->object_id();
    if (request->has_grasp_pose()) {
      Grasp grasp;
      grasp.name = request->grasp_pose().name();
      grasp.link = request->grasp_pose().link();
      AUTOMOMA_ASSIGN_OR_RETURN(grasp.X_HG,
                                PoseFromWire(request->grasp_pose().x_hg(), "grasp_pose.X_HG"));
      spec.grasp = grasp;
    } else {
      spec.grasp_index = static_cast<int>(request->grasp_index());
    }
    if (request->has_x_wo()) {
      AUTOMOMA_ASSIGN_OR_RETURN(spec.X_WO, PoseFromWire(request->x_wo(), "X_WO"));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(spec.object_state,
                              JointMapFromWire(request->object_state(), "object_state"));
    spec.task_joints.assign(request->task_joints().begin(), request->task_joints().end());
    if (request->constraint() != v1::CHAIN_CONSTRAINT_UNSPECIFIED) {
      AUTOMOMA_ASSIGN_OR_RETURN(spec.constraint, FromWire(request->constraint()));
    }
    spec.scene_id = request->scene_id();
    AUTOMOMA_ASSIGN_OR_RETURN(const auto loaded, core_->BuildVkc(spec));
    const Vkc& vkc = loaded.value->vkc;
    response->set_vkc_id(loaded.id);
    response->set_cache_hit(loaded.cache_hit);
    for (const auto& n : vkc.model.dof_names) response->add_dof_names(n);
    response->set_num_base_dofs(vkc.num_base_dofs);
    response->set_num_arm_dofs(vkc.num_arm_dofs);
    response->set_num_object_dofs(vkc.num_object_dofs);
    for (const auto& dof : vkc.dofs) {
      if (dof.part == VkcDof::Part::kObject) response->add_object_dof_sign(dof.sign > 0 ? 1 : -1);
    }
    for (int i = 0; i < vkc.num_dofs(); ++i) {
      response->add_lower_limits(vkc.model.lower[i]);
      response->add_upper_limits(vkc.model.upper[i]);
    }
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* PlannerService::ForwardKinematics(
    Context* context, const v1::ForwardKinematicsRequest* request,
    v1::ForwardKinematicsResponse* response) {
  return Finish(context, [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("ForwardKinematics"));
    const auto active = TrackCall();
    AUTOMOMA_RETURN_IF_ERROR(CheckBatchSize(request->configurations_size(),
                                            core_->config().max_batch_size, "configurations"));
    AUTOMOMA_ASSIGN_OR_RETURN(const ModelHandle handle, core_->FindModel(request->model_id()));
    const Model& model = handle.model();
    std::vector<Eigen::VectorXd> configurations;
    configurations.reserve(request->configurations_size());
    for (int c = 0; c < request->configurations_size(); ++c) {
      AUTOMOMA_ASSIGN_OR_RETURN(configurations.emplace_back(),
                                StateFromWire(request->configurations(c), model.dof_names,
                                              absl::StrCat("configurations[", c, "]")));
    }
    const std::vector<std::string> links(request->links().begin(), request->links().end());
    AUTOMOMA_ASSIGN_OR_RETURN(const FkBatch fk, core_->ForwardKinematics(handle, configurations,
                                                                         links, CallStop(context)));
    for (const std::vector<Eigen::Isometry3d>& poses : fk.poses) {
      auto* result = response->add_results();
      for (size_t k = 0; k < fk.links.size(); ++k) {
        auto* pose = result->add_poses();
        pose->set_frame(model.link_names[fk.links[k]]);
        pose->set_parent_frame("world");
        PoseToWire(poses[k], pose->mutable_pose());
      }
    }
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* PlannerService::SolveIk(Context* context,
                                                  const v1::SolveIkRequest* request,
                                                  v1::SolveIkResponse* response) {
  auto* reactor = context->DefaultReactor();
  const absl::Status status = [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("SolveIk"));
    auto active = TrackCall();  // until the batched call is done
    if (request->goals().empty())
      return absl::InvalidArgumentError("SolveIk needs at least one goal");
    AUTOMOMA_RETURN_IF_ERROR(
        CheckBatchSize(request->goals_size(), core_->config().max_batch_size, "goals"));
    IkCall call;
    call.model_id = request->model_id();
    AUTOMOMA_ASSIGN_OR_RETURN(call.model, core_->FindModel(request->model_id()));
    AUTOMOMA_ASSIGN_OR_RETURN(call.options, IkOptionsFromWire(request->options(), call.model));
    call.check_collision = request->options().check_collision();
    call.scene_id = request->options().scene_id();
    call.object_element = request->options().object_element();
    call.goals.reserve(request->goals_size());
    for (int g = 0; g < request->goals_size(); ++g) {
      AUTOMOMA_ASSIGN_OR_RETURN(IkGoal goal, IkGoalFromWire(request->goals(g), call.model, g));
      call.goals.push_back(std::move(goal));
    }
    call.stop = CallStop(context);
    const Model* model = &call.model.model();
    const std::shared_ptr<const void> owner =
        call.model.owner();  // keeps dof_names alive until Finish
    return core_->SubmitIk(std::move(call), [reactor, response, model, owner, metrics = metrics_,
                                             active = std::move(active)](
                                                absl::StatusOr<std::vector<IkResult>> results) {
      if (!results.ok()) {
        reactor->Finish(ToGrpcStatus(results.status()));
        return;
      }
      for (const IkResult& result : *results) {
        IkResultToWire(result, model->dof_names, response->add_results());
        if (metrics)
          metrics->RecordOutcome("SolveIk", v1::ItemStatus_Name(IkOutcomeToWire(result.outcome)));
      }
      reactor->Finish(grpc::Status::OK);
    });
  }();
  if (!status.ok()) reactor->Finish(WithPushback(context, status));
  return reactor;
}

grpc::ServerUnaryReactor* PlannerService::Validate(Context* context,
                                                   const v1::ValidateRequest* request,
                                                   v1::ValidateResponse* response) {
  return Finish(context, [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("Validate"));
    const auto active = TrackCall();
    if (request->trajectories().empty())
      return absl::InvalidArgumentError("Validate needs at least one trajectory");
    AUTOMOMA_RETURN_IF_ERROR(CheckBatchSize(request->trajectories_size(),
                                            core_->config().max_batch_size, "trajectories"));
    AUTOMOMA_ASSIGN_OR_RETURN(const validate::ValidationOptions options,
                              ValidationOptionsFromWire(request->options(), "options"));
    AUTOMOMA_ASSIGN_OR_RETURN(const ValidationHandle handle,
                              core_->GetValidationContext(request->vkc_id(), request->scene_id(),
                                                          request->object_element()));
    const std::vector<std::string>& dofs = handle.vkc->vkc.model.dof_names;
    std::vector<TimedWaypoints> trajectories;
    for (int k = 0; k < request->trajectories_size(); ++k) {
      AUTOMOMA_ASSIGN_OR_RETURN(auto trajectory,
                                TrajectoryFromWire(request->trajectories(k), dofs,
                                                   absl::StrCat("trajectories[", k, "]")));
      trajectories.push_back({std::move(trajectory.first), trajectory.second});
    }
    AUTOMOMA_ASSIGN_OR_RETURN(
        const std::vector<validate::ValidationReport> reports,
        core_->ValidateTrajectories(handle, trajectories, options, CallStop(context)));
    for (const validate::ValidationReport& report : reports) {
      ValidationReportToWire(report, response->add_reports());
      if (metrics_)
        metrics_->RecordOutcome("Validate",
                                v1::ItemStatus_Name(response->reports().rbegin()->verdict()));
    }
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* PlannerService::Plan(Context* context, const v1::PlanRequest* request,
                                               v1::PlanResponse* response) {
  auto* reactor = context->DefaultReactor();
  const absl::Status status = [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("Plan"));
    auto active = TrackCall();  // until the batched call is done
    if (request->items().empty()) return absl::InvalidArgumentError("Plan needs at least one item");
    AUTOMOMA_RETURN_IF_ERROR(
        CheckBatchSize(request->items_size(), core_->config().max_batch_size, "items"));
    AUTOMOMA_ASSIGN_OR_RETURN(const std::shared_ptr<const LoadedVkc> vkc,
                              core_->FindVkc(request->vkc_id()));
    PlanCall call;
    call.vkc_id = request->vkc_id();
    call.scene_id = request->options().scene_id();
    call.object_element = request->options().object_element();
    AUTOMOMA_ASSIGN_OR_RETURN(call.options, PlanOptionsFromWire(request->options()));
    // Range-checked here too, though PlanTasks has no geometric seeds.
    AUTOMOMA_RETURN_IF_ERROR(MotionOptionsFromWire(request->options()).status());
    for (int i = 0; i < request->items_size(); ++i) {
      AUTOMOMA_ASSIGN_OR_RETURN(tasks::PlanItem item,
                                PlanItemFromWire(request->items(i), vkc->vkc, i));
      call.items.push_back(std::move(item));
    }
    call.stop = CallStop(context);
    return core_->SubmitPlan(
        std::move(call), [reactor, response, vkc, metrics = metrics_, active = std::move(active)](
                             absl::StatusOr<std::vector<tasks::PlanResult>> results) {
          FinishPlanCall(reactor, response, vkc->vkc.model.dof_names, metrics, "Plan",
                         std::move(results));
        });
  }();
  if (!status.ok()) reactor->Finish(WithPushback(context, status));
  return reactor;
}

grpc::ServerUnaryReactor* PlannerService::PlanMotion(Context* context,
                                                     const v1::PlanMotionRequest* request,
                                                     v1::PlanResponse* response) {
  auto* reactor = context->DefaultReactor();
  const absl::Status status = [&]() -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Admission admitted, Admit("PlanMotion"));
    auto active = TrackCall();  // until the batched call is done
    if (request->items().empty())
      return absl::InvalidArgumentError("PlanMotion needs at least one item");
    AUTOMOMA_RETURN_IF_ERROR(
        CheckBatchSize(request->items_size(), core_->config().max_batch_size, "items"));
    AUTOMOMA_ASSIGN_OR_RETURN(const std::shared_ptr<const LoadedRobot> robot,
                              core_->FindRobot(request->robot_id()));
    PlanMotionCall call;
    call.robot_id = request->robot_id();
    call.scene_id = request->options().scene_id();
    call.object_element = request->options().object_element();
    AUTOMOMA_ASSIGN_OR_RETURN(call.options, PlanOptionsFromWire(request->options()));
    AUTOMOMA_ASSIGN_OR_RETURN(call.motion, MotionOptionsFromWire(request->options()));
    for (int i = 0; i < request->items_size(); ++i) {
      AUTOMOMA_ASSIGN_OR_RETURN(
          MotionCallItem item,
          MotionItemFromWire(request->items(i), robot->robot, call.options.num_waypoints, i));
      call.items.push_back(std::move(item));
    }
    call.stop = CallStop(context);
    return core_->SubmitPlanMotion(
        std::move(call), [reactor, response, robot, metrics = metrics_, active = std::move(active)](
                             absl::StatusOr<std::vector<tasks::PlanResult>> results) {
          FinishPlanCall(reactor, response, robot->robot.model.dof_names, metrics, "PlanMotion",
                         std::move(results));
        });
  }();
  if (!status.ok()) reactor->Finish(WithPushback(context, status));
  return reactor;
}

namespace {

// Runs a dataset job on its own thread and streams its progress. Progress
// messages are coalesced (a slow reader gets the latest one); the final
// message is always sent, then the status.
class DatasetReactor : public grpc::ServerWriteReactor<v1::DatasetProgress> {
 public:
  // The job starts once the call is bound (initial metadata sent), on its own thread.
  DatasetReactor(ServerCore* core, ValidatedJob job, bool resume, Metrics* metrics,
                 std::shared_ptr<void> active)
      : core_(core),
        job_(std::move(job)),
        resume_(resume),
        metrics_(metrics),
        active_(std::move(active)) {
    StartSendInitialMetadata();
  }
  explicit DatasetReactor(const absl::Status& error) { Finish(ToGrpcStatus(error)); }
  explicit DatasetReactor(const grpc::Status& error) { Finish(error); }

  void OnSendInitialMetadataDone(bool ok) override {
    if (!ok) {
      cancel_ = true;
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "client went away"));
      return;
    }
    worker_ = std::thread([this] { Run(); });
  }
  void OnWriteDone(bool ok) override {
    {
      std::lock_guard lock(mu_);
      writing_ = false;
      if (!ok) cancel_ = true;
    }
    Pump();
  }
  void OnCancel() override { cancel_ = true; }
  void OnDone() override {
    // Finish may complete inline on the worker thread, which then touches nothing more.
    if (worker_.joinable()) {
      if (worker_.get_id() == std::this_thread::get_id())
        worker_.detach();
      else
        worker_.join();
    }
    delete this;
  }

 private:
  static v1::DatasetProgress ToWire(const JobProgress& p) {
    v1::DatasetProgress m;
    m.set_units_done(p.units_done);
    m.set_units_total(p.units_total);
    m.set_valid_trajectories(p.valid);
    m.set_attempted_trajectories(p.attempted);
    m.set_valid_per_second(p.valid_per_s);
    m.set_eta_s(p.eta_s);
    m.set_current_unit(p.unit);
    for (const auto& [status, count] : p.failures)
      (*m.mutable_failures())[status] = static_cast<uint64_t>(count);
    m.set_unit_top_failure(p.unit_top_failure);
    return m;
  }

  void Run() {
    absl::StatusOr<JobSummary> summary =
        core_->RunDatasetJob(job_, resume_, StopCondition{}.WithFlag(&cancel_),
                             [this](const JobProgress& p) { Post(ToWire(p)); });
    v1::DatasetProgress last;
    absl::Status status = summary.status();
    if (summary.ok()) {
      last.set_units_done(summary->units_run + summary->units_skipped);
      last.set_units_total(job_.units.size());
      last.set_valid_trajectories(summary->total.valid);
      last.set_attempted_trajectories(summary->total.attempted);
      last.set_valid_per_second(summary->valid_per_s);
      for (const auto& [status, count] : summary->total.failures) {
        (*last.mutable_failures())[status] = static_cast<uint64_t>(count);
      }
      last.set_unit_top_failure(summary->total.top_failure);
      last.set_finished(!summary->cancelled);
      last.add_output_files(summary->manifest_path);
      last.set_message(absl::StrCat(summary->valid_this_run, " valid trajectories in ",
                                    summary->elapsed_s, " s; output ", summary->output_dir));
      if (metrics_ && summary->valid_this_run > 0)
        metrics_->AddValidTrajectories(summary->valid_this_run);
      if (summary->cancelled)
        status = absl::CancelledError("GenerateDataset was cancelled; rerun with resume");
    }
    {
      std::lock_guard lock(mu_);
      if (status.ok()) queue_.push_back(std::move(last));
      status_ = status;
      done_ = true;
    }
    Pump();  // last statement: the reactor may be gone after it
  }

  void Post(v1::DatasetProgress message) {
    {
      std::lock_guard lock(mu_);
      if (!queue_.empty()) queue_.pop_back();  // coalesce: the newest progress wins
      queue_.push_back(std::move(message));
    }
    Pump();
  }

  // Starts the next write, or finishes; never holds mu_ while calling gRPC.
  void Pump() {
    grpc::Status finish_status;
    bool finish = false;
    {
      std::lock_guard lock(mu_);
      if (writing_ || finished_) return;
      if (!queue_.empty() && !cancel_) {
        current_ = std::move(queue_.front());
        queue_.pop_front();
        writing_ = true;
      } else if (done_) {
        finished_ = finish = true;
        finish_status = ToGrpcStatus(status_);
      } else {
        return;
      }
    }
    if (finish) {
      Finish(finish_status);
    } else {
      StartWrite(&current_);
    }
  }

  ServerCore* core_ = nullptr;
  ValidatedJob job_;
  bool resume_ = false;
  Metrics* metrics_ = nullptr;
  std::mutex mu_;
  std::deque<v1::DatasetProgress> queue_;
  v1::DatasetProgress current_;
  bool writing_ = false, done_ = false, finished_ = false;
  absl::Status status_;
  std::atomic<bool> cancel_{false};
  std::thread worker_;
  std::shared_ptr<void> active_;  // PlannerService::TrackCall, released with the reactor
};

}  // namespace

grpc::ServerWriteReactor<v1::DatasetProgress>* PlannerService::GenerateDataset(
    Context* context, const v1::GenerateDatasetRequest* request) {
  if (draining_) {
    // A job runs for minutes: none starts on a server that is going away.
    const absl::Status refused = Overloaded(
        "GenerateDataset: server is draining (shutting down); retry on another replica", 1000);
    return new DatasetReactor(WithPushback(context, refused));
  }
  auto job = [&]() -> absl::StatusOr<ValidatedJob> {
    AUTOMOMA_ASSIGN_OR_RETURN(const AssetRequest asset, AssetFromWire(request->job(), "job"));
    return core_->PrepareDatasetJob(asset, request->output_dir(), request->seed());
  }();
  if (!job.ok()) return new DatasetReactor(job.status());
  return new DatasetReactor(core_, *std::move(job), request->resume(), metrics_, TrackCall());
}

grpc::ServerUnaryReactor* PlannerService::ListCache(Context* context,
                                                    const v1::ListCacheRequest* request,
                                                    v1::ListCacheResponse* response) {
  return Finish(context, [&]() -> absl::Status {
    const std::string& kind = request->kind();
    const std::vector<std::string>& kinds = ServerCore::CacheKinds();
    if (!kind.empty() && std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown cache kind '", kind, "' (", absl::StrJoin(kinds, ", "), ")"));
    }
    for (const auto& view : core_->ListCache(kind)) {
      auto* summary = response->add_summaries();
      summary->set_kind(view.kind);
      summary->set_entries(view.stats.entries);
      summary->set_bytes(view.stats.bytes);
      for (const auto& e : view.entries) {
        auto* entry = response->add_entries();
        entry->set_id(e.id);
        entry->set_kind(view.kind);
        entry->set_name(e.name);
        entry->set_bytes(e.bytes);
        entry->set_in_use(e.in_use);
        entry->set_last_used_s_ago(e.last_used_s_ago);
        entry->set_hits(e.hits);
      }
    }
    response->set_budget_bytes(core_->config().cache_budget_bytes);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* PlannerService::Evict(Context* context, const v1::EvictRequest* request,
                                                v1::EvictResponse* response) {
  return Finish(context, [&]() -> absl::Status {
    if (request->ids().empty() && !request->all()) {
      return absl::InvalidArgumentError("Evict needs ids, or all=true");
    }
    AUTOMOMA_ASSIGN_OR_RETURN(
        const auto result,
        core_->Evict({request->ids().begin(), request->ids().end()}, request->all()));
    for (const auto& id : result.first) response->add_evicted(id);
    for (const auto& id : result.second) response->add_in_use(id);
    return absl::OkStatus();
  });
}

}  // namespace automoma::server
