// ServerCore's PlanMotion dispatch. Joint and link-pose goals plan on the
// robot-motion context of (robot, scene) with tasks::PlanRobotMotion; grasp
// goals on the free-hand world of (robot, object, grasp, placement, state,
// scene, element) with tasks::PlanApproach, from a grasp configuration found
// here by pose IK of the TCP at the grasp. A call's items are grouped by the
// context they need; each group is queued on the motion batcher under the
// context and the options, so items of concurrent calls that share both are
// planned in one engine call, and the call answers when its last group is done.
#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik.h"
#include "engine/vkc/vkc_task.h"
#include "server/batch_key.h"
#include "server/call_stop.h"
#include "server/context_bytes.h"
#include "server/server_core.h"

namespace automoma::server {
namespace {

std::string PoseKey(const Eigen::Isometry3d& X) {
  std::string key;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) absl::StrAppend(&key, X.matrix()(r, c), ",");
  }
  return key;
}

// Weighted squared joint distance, continuous DoFs (infinite limits) wrapped.
double WeightedDistance(const Model& model, const Eigen::VectorXd& w, const Eigen::VectorXd& a,
                        const Eigen::VectorXd& b) {
  double d = 0.0;
  for (int i = 0; i < model.num_dofs; ++i) {
    double e = a[i] - b[i];
    if (std::isinf(model.lower[i])) e = std::remainder(e, 2.0 * M_PI);
    d += (i < w.size() ? w[i] : 1.0) * e * e;
  }
  return d;
}

// Mixes an item's index into the call's seed (splitmix64), so each grasp
// item has its own stream and keeps it whatever it is batched with.
uint64_t ItemSeed(uint64_t seed, int index) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ull * (static_cast<uint64_t>(index) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// A copy of the VKC whose base DoFs are pinned at x's (fixed-base planning).
std::shared_ptr<const Vkc> PinnedBase(const Vkc& vkc, const Eigen::VectorXd& x) {
  auto pinned = std::make_shared<Vkc>(vkc);
  for (int i = 0; i < vkc.num_base_dofs; ++i) {
    pinned->model.lower[i] = x[i];
    pinned->model.upper[i] = x[i];
  }
  return pinned;
}

}  // namespace

// The free-hand world of one grasp goal and where the TCP ends.
struct ServerCore::GraspWorld {
  std::string key;  // the free-hand context's cache key
  std::shared_ptr<const ObjectDescription> object;
  std::shared_ptr<const tasks::FreeHandContext> context;
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();  // the robot's TCP at the grasp, in W
};

// Items of one call that plan in the same context.
struct ServerCore::MotionGroup {
  std::string context_key;
  std::vector<int> items;
  std::shared_ptr<const tasks::PlanningContext> motion;  // joint / link-pose goals, or
  std::optional<GraspWorld> grasp;                       // grasp goals
};

struct ServerCore::MotionCallState {
  PlanMotionCall call;
  PlanDone done;
  std::shared_ptr<const LoadedRobot> robot;
  std::shared_ptr<const LoadedScene> scene;
  std::vector<MotionGroup> groups;
  std::vector<tasks::PlanResult> results;  // slot per item, filled by the groups
  std::atomic<int> pending_groups{0};
  CallStopLatch stop;

  bool Stopped() { return stop.Stopped(call.stop); }
  absl::Status StopStatus() const {
    return stop.Status("PlanMotion", call.items.size(), "items were planned");
  }
};

absl::StatusOr<std::shared_ptr<const tasks::PlanningContext>> ServerCore::GetMotionContext(
    const std::string& robot_id, const std::shared_ptr<const LoadedRobot>& robot,
    const std::string& scene_id, const std::shared_ptr<const LoadedScene>& scene) {
  const std::string key = absl::StrCat(robot_id, "|", scene_id);
  if (auto hit = motion_contexts_.Find(key, robot, scene)) return hit;
  AUTOMOMA_RETURN_IF_ERROR(MakeRoomForContext("motion context", key, scene, /*with_esdf=*/true));
  if (scene) ++esdf_builds_started_;
  tasks::PlanningContextOptions options;
  if (scene) options.esdf_resolution = scene->resolution;
  options.sphere_config = robot->spheres;  // the robot's declared spheres (null: fitted)
  AUTOMOMA_ASSIGN_OR_RETURN(
      std::shared_ptr<const tasks::PlanningContext> context,
      tasks::BuildRobotMotionContext(robot->robot, scene ? &scene->scene : nullptr, options));
  // The wire names robot states by the robot's DoFs; the context must agree.
  if (context->vkc == nullptr || context->vkc->model.dof_names != robot->robot.model.dof_names) {
    return absl::InternalError(
        absl::StrCat("motion context '", key, "': its DoFs are not the robot's, in order"));
  }
  const uint64_t bytes = ApproxBytes(*context);
  return motion_contexts_.Insert(key, key, std::move(context), bytes, {robot_id, scene_id}, robot,
                                 scene);
}

absl::StatusOr<ServerCore::GraspWorld> ServerCore::GetGraspWorld(
    const PlanMotionCall& call, int index, const std::shared_ptr<const LoadedRobot>& robot,
    const std::shared_ptr<const LoadedScene>& scene) {
  const MotionGraspGoal& goal = *call.items[index].grasp;
  const std::string field = absl::StrCat("items[", index, "].goal.grasp");
  GraspWorld out;
  {
    absl::StatusOr<std::shared_ptr<const ObjectDescription>> object = objects_.Get(goal.object_id);
    if (!object.ok()) {
      return absl::Status(object.status().code(),
                          absl::StrCat(field, ".object_id: ", object.status().message()));
    }
    out.object = *std::move(object);
  }
  const ObjectDescription& object = *out.object;
  Grasp grasp;
  if (goal.grasp) {
    grasp = *goal.grasp;
    if (grasp.link.empty()) grasp.link = object.handle_link;
    if (object.tree.FindLink(grasp.link) == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".grasp_pose.link: '", grasp.link,
                                                     "' is not a link of object '", object.name,
                                                     "'"));
    }
  } else {
    const int g = goal.grasp_index.value_or(0);
    if (g < 0 || g >= static_cast<int>(object.grasps.size())) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".grasp_index ", g,
                                                     " is out of range: object '", object.name,
                                                     "' has ", object.grasps.size(), " grasps"));
    }
    grasp = object.grasps[g];
  }
  // Joint values over the object's defaults, each an actuated joint within its limits.
  std::map<std::string, double> joints = object.default_joint_values;
  for (const auto& [name, value] : goal.object_state) {
    if (!object.default_joint_values.contains(name)) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".object_state: '", name,
                                                     "' is not an actuated joint of object '",
                                                     object.name, "'"));
    }
    for (const JointDescription& j : object.tree.joints) {
      if (j.name == name && j.limits && (value < j.limits->lower || value > j.limits->upper)) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".object_state: '", name, "' = ", value, " is outside its limits [",
                         j.limits->lower, ", ", j.limits->upper, "]"));
      }
    }
    joints[name] = value;
  }
  // Where the TCP ends: X_WE = X_WH(q) · X_HG · X_GT (FK of the object tree).
  {
    AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(object.tree));
    Eigen::VectorXd q = NeutralConfiguration(model);
    for (const auto& [name, value] : joints) {
      if (const int i = model.DofIndex(name); i >= 0) q[i] = value;
    }
    Data data(model);
    automoma::ForwardKinematics(model, data, q, goal.X_WO);
    const int link = model.LinkIndex(grasp.link);
    if (link < 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          field, ": grasp link '", grasp.link, "' is not a link of object '", object.name, "'"));
    }
    out.X_WE = data.X_WL[link] * RobotTcpInGrasp(robot->robot, grasp.X_HG);
  }
  std::string state_key;
  for (const auto& [name, value] : joints) absl::StrAppend(&state_key, name, "=", value, ";");
  out.key = absl::StrCat(call.robot_id, "|", goal.object_id, "|", grasp.link, ":",
                         PoseKey(grasp.X_HG), "|", PoseKey(goal.X_WO), "|", state_key, "|",
                         call.scene_id, "|", call.object_element);
  if (auto hit = free_hand_contexts_.Find(out.key, robot, out.object, scene)) {
    out.context = std::move(hit);
    return out;
  }
  tasks::FreeHandContextOptions options;
  if (scene) {
    AUTOMOMA_RETURN_IF_ERROR(
        MakeRoomForContext("free-hand context", out.key, scene, /*with_esdf=*/true));
    options.context.esdf_resolution = scene->resolution;
  } else {
    // Free space: the context's ESDF covers a box around the object.
    const double e = options.free_space_extent;
    const Eigen::Vector3d p = goal.X_WO.translation();
    AUTOMOMA_ASSIGN_OR_RETURN(
        const EsdfEstimate field_estimate,
        EstimateEsdf(Eigen::AlignedBox3d(Eigen::Vector3d(p.x() - e, p.y() - e, -0.1),
                                         Eigen::Vector3d(p.x() + e, p.y() + e, 2.3)),
                     options.context.esdf_resolution));
    const uint64_t bytes =
        DerivedContextUpperBound({}, nullptr, /*with_esdf=*/false) + field_estimate.bytes;
    AUTOMOMA_RETURN_IF_ERROR(
        budget_.MakeRoom(bytes, absl::StrCat("free-hand context '", out.key, "' needs up to ~",
                                             MiB(bytes), " (", field_estimate.Describe(), ")")));
  }
  ++esdf_builds_started_;
  options.context.sphere_config = robot->spheres;
  AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const Vkc> hand,
                            tasks::BuildFreeHandVkc(robot->robot, Eigen::Isometry3d::Identity()));
  tasks::FreeHandWorld world;
  world.object = out.object;
  world.X_WO = goal.X_WO;
  world.object_joint_values = joints;
  world.scene = scene ? &scene->scene : nullptr;
  world.object_element = call.object_element;
  AUTOMOMA_ASSIGN_OR_RETURN(tasks::FreeHandContext built,
                            tasks::BuildFreeHandContext(hand, robot->robot, world, options));
  auto value = std::make_shared<const tasks::FreeHandContext>(std::move(built));
  const uint64_t bytes = ApproxBytes(*value);
  AUTOMOMA_ASSIGN_OR_RETURN(
      out.context, free_hand_contexts_.Insert(
                       out.key,
                       absl::StrCat(robot->robot.name, "@", object.name, ":",
                                    grasp.name.empty() ? grasp.link : grasp.name),
                       std::move(value), bytes, {call.robot_id, goal.object_id, call.scene_id},
                       robot, out.object, scene));
  return out;
}

absl::Status ServerCore::SubmitPlanMotion(PlanMotionCall call, PlanDone done) {
  if (call.items.empty()) return absl::InvalidArgumentError("PlanMotion needs at least one item");
  auto state = std::make_shared<MotionCallState>();
  AUTOMOMA_ASSIGN_OR_RETURN(state->robot, FindRobot(call.robot_id));
  if (!call.scene_id.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(state->scene, scenes_.Get(call.scene_id));
  }
  const bool any_grasp = std::any_of(call.items.begin(), call.items.end(),
                                     [](const MotionCallItem& i) { return i.grasp.has_value(); });
  if (!call.object_element.empty()) {
    if (state->scene == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("options.object_element '", call.object_element, "' needs a scene_id"));
    }
    if (!any_grasp) {
      return absl::InvalidArgumentError(
          absl::StrCat("options.object_element '", call.object_element,
                       "' is only used by grasp goals (the scene element the object replaces); "
                       "no item has one"));
    }
    if (state->scene->scene.FindElement(call.object_element) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("options.object_element: '", call.object_element,
                       "' is not an element of scene '", state->scene->scene.name, "'"));
    }
  }
  for (size_t i = 0; i < call.items.size(); ++i) {
    const MotionCallItem& item = call.items[i];
    std::string key;
    std::shared_ptr<const tasks::PlanningContext> motion;
    std::optional<GraspWorld> grasp;
    if (item.grasp) {
      AUTOMOMA_ASSIGN_OR_RETURN(
          grasp, GetGraspWorld(call, static_cast<int>(i), state->robot, state->scene));
      key = absl::StrCat("grasp|", grasp->key);
    } else {
      AUTOMOMA_ASSIGN_OR_RETURN(
          motion, GetMotionContext(call.robot_id, state->robot, call.scene_id, state->scene));
      key = absl::StrCat("motion|", call.robot_id, "|", call.scene_id);
    }
    auto group = std::find_if(state->groups.begin(), state->groups.end(),
                              [&](const MotionGroup& g) { return g.context_key == key; });
    if (group == state->groups.end()) {
      state->groups.push_back({key, {}, std::move(motion), std::move(grasp)});
      group = state->groups.end() - 1;
    }
    group->items.push_back(static_cast<int>(i));
  }
  const std::string options_key = absl::StrCat(BatchKey(call.options), "|", BatchKey(call.motion));
  state->call = std::move(call);
  state->done = std::move(done);
  state->results.resize(state->call.items.size());
  state->pending_groups = static_cast<int>(state->groups.size());
  for (size_t g = 0; g < state->groups.size(); ++g) {
    std::vector<MotionWorkItem> work;
    for (const int i : state->groups[g].items) work.push_back({state, i, static_cast<int>(g)});
    const absl::Status queued = motion_batcher_->Submit(
        absl::StrCat(state->groups[g].context_key, "|", options_key), std::move(work),
        &state->stop.stopped, [state, g](std::vector<tasks::PlanResult> results) {
          const std::vector<int>& slots = state->groups[g].items;
          for (size_t k = 0; k < slots.size(); ++k)
            state->results[slots[k]] = std::move(results[k]);
          if (state->pending_groups.fetch_sub(1) != 1) return;
          PlanDone done = std::move(state->done);
          if (state->Stopped()) {
            done(state->StopStatus());
          } else {
            done(std::move(state->results));
          }
        });
    if (!queued.ok()) {
      // The call is answered with this error: groups already queued are
      // skipped, and the call's `done` never runs (its count never reaches 0).
      state->stop.stopped = true;
      return queued;
    }
  }
  return absl::OkStatus();
}

namespace {

// A grasp goal (header comment of motion_dispatch.cc): grasp configurations
// by pose IK of the TCP at the grasp, seeded by the start and by base poses
// in front of the grasp facing along the approach (the arm at its retract
// pose); those the exact checker accepts under the touch rule, nearest the
// start first, are tried with PlanApproach until one plans.
tasks::PlanResult PlanGraspGoal(const tasks::FreeHandContext& world, const Eigen::Isometry3d& X_WE,
                                const RobotDescription& robot, const Eigen::VectorXd& start,
                                const MotionGraspGoal& goal, int stream_index,
                                tasks::PlanOptions options, const StopCondition& call_stop) {
  using tasks::PlanStatus;
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  tasks::PlanResult out;
  auto finish = [&](PlanStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    out.timings.total_s = elapsed();
    return out;
  };
  const StopCondition stop = call_stop.WithBudget(options.time_budget_s);
  const Vkc& hand = *world.context->vkc;
  const int n = hand.num_dofs();
  if (start.size() != n || !start.allFinite())
    return finish(PlanStatus::kInvalidInput, absl::StrCat("start must be ", n, " finite values"));
  options.random_seed = ItemSeed(options.random_seed, stream_index);

  // Fixed base: the move's trajopt and the approach's IK run on a copy whose
  // base limits are pinned at the start's.
  const tasks::FreeHandContext* use = &world;
  std::optional<tasks::FreeHandContext> pinned;
  if (options.fixed_base && hand.num_base_dofs > 0) {
    pinned = world;
    auto context = std::make_shared<tasks::PlanningContext>(*world.context);
    context->vkc = PinnedBase(hand, start);
    pinned->context = std::move(context);
    use = &*pinned;
  }

  // Seeds: the start, then base poses in front of the grasp.
  Eigen::VectorXd retract = start;
  if (auto r = RobotVectorToVkc(hand, robot.model, robot.retract_config, 0.0); r.ok())
    retract = r->cwiseMax(hand.model.lower).cwiseMin(hand.model.upper);
  std::vector<Eigen::VectorXd> seeds = {start};
  if (hand.num_base_dofs >= 3 && !options.fixed_base) {
    Eigen::Vector3d approach = X_WE.linear() * tasks::TcpApproachAxis(robot);
    approach.z() = 0.0;
    approach = approach.norm() > 1e-3 ? approach.normalized() : Eigen::Vector3d::UnitX();
    for (const double yaw : {0.0, 0.35, -0.35, 0.7, -0.7}) {
      for (const double dist : {0.7, 0.85, 0.6, 0.95}) {
        if (seeds.size() > 12) break;
        Eigen::VectorXd x = retract;
        const Eigen::Vector3d base = X_WE.translation() - dist * approach;
        x[0] = base.x();
        x[1] = base.y();
        x[2] = std::atan2(approach.y(), approach.x()) + yaw;
        seeds.push_back(x);
      }
    }
  }
  IkGoal ik_goal;
  PoseTarget target;
  target.link = hand.end_effector_link;
  target.X_WT = X_WE;
  ik_goal.poses.push_back(target);
  if (options.fixed_base) {
    for (int i = 0; i < hand.num_base_dofs; ++i) ik_goal.fixed_dofs.push_back({i, start[i]});
  }
  ik_goal.seeds.resize(n, static_cast<Eigen::Index>(seeds.size()));
  for (size_t k = 0; k < seeds.size(); ++k)
    ik_goal.seeds.col(static_cast<Eigen::Index>(k)) = seeds[k];
  IkOptions io;
  io.tolerance = IkTolerance::Strict();
  io.num_seeds = options.ik_seeds;
  io.enough_solutions = std::max(4 * options.ik_clusters, 8);
  io.max_iterations = options.ik_iterations;
  io.joint_weights = world.context->dof.joint_weights;
  io.random_seed = options.random_seed;
  io.num_threads = 1;
  const auto ik_start = std::chrono::steady_clock::now();
  absl::StatusOr<std::vector<IkResult>> ik =
      SolveVkcIk(hand, std::span<const IkGoal>(&ik_goal, 1), io, stop);
  out.timings.ik_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - ik_start).count();
  if (!ik.ok()) return finish(PlanStatus::kInvalidInput, std::string(ik.status().message()));
  if (stop.Cancelled()) return finish(PlanStatus::kCancelled, "cancelled during the grasp IK");
  if (stop.Expired()) return finish(PlanStatus::kTimedOut, "time budget spent in the grasp IK");

  // The exact checker decides which grasp configurations are free: the
  // gripper may touch the object (the touch rule), nothing else.
  validate::ValidationOptions check = options.validation;
  check.check_collision = true;
  check.check_limits = true;
  std::vector<Eigen::VectorXd> grasps;
  std::string first_collision;
  for (const IkSolution& s : (*ik)[0].solutions) {
    const validate::ValidationReport r = tasks::ValidateFreeHandSamples(
        *use, Eigen::MatrixXd(s.q), 0.02, tasks::PieceRule::kGripperMayTouch, check);
    if (r.valid) {
      grasps.push_back(s.q);
    } else if (first_collision.empty()) {
      first_collision = r.message;
    }
  }
  if (grasps.empty()) {
    if ((*ik)[0].solutions.empty())
      return finish(PlanStatus::kIkFail, absl::StrCat("no IK solution puts the TCP at the grasp (",
                                                      (*ik)[0].message, ")"));
    return finish(PlanStatus::kGoalInCollision,
                  absl::StrCat("all ", (*ik)[0].solutions.size(),
                               " grasp configurations collide (first: ", first_collision, ")"));
  }
  const Eigen::VectorXd& w = world.context->dof.joint_weights;
  std::stable_sort(grasps.begin(), grasps.end(), [&](const auto& a, const auto& b) {
    return WeightedDistance(hand.model, w, a, start) < WeightedDistance(hand.model, w, b, start);
  });
  if (static_cast<int>(grasps.size()) > std::max(options.ik_clusters, 1))
    grasps.resize(std::max(options.ik_clusters, 1));
  out.num_goals = static_cast<int>(grasps.size());
  out.num_starts = 1;

  tasks::ApproachOptions approach;
  approach.approach.distance = goal.pre_grasp_distance;
  approach.approach.tcp_approach = tasks::TcpApproachAxis(robot);
  approach.move_waypoints = options.num_waypoints;
  tasks::PlanOptions each = options;
  each.time_budget_s = std::numeric_limits<double>::infinity();  // `stop` holds the item's budget
  std::string messages;
  for (const Eigen::VectorXd& grasp : grasps) {
    ++out.pairs_tried;
    absl::StatusOr<tasks::ApproachResult> r =
        tasks::PlanApproach(*use, start, grasp, each, approach, stop);
    if (!r.ok()) return finish(PlanStatus::kInvalidInput, std::string(r.status().message()));
    out.timings.ik_s += r->ik_s;
    out.timings.trajopt_s += r->trajopt_s;
    out.timings.validate_s += r->validate_s;
    out.waypoints = r->waypoints;
    out.dt = r->dt;
    out.validation = r->move_validation.valid ? r->approach_validation : r->move_validation;
    if (r->status == PlanStatus::kSuccess) {
      out.source = tasks::PlanSource::kTrajopt;
      return finish(PlanStatus::kSuccess, r->message);
    }
    out.status = r->status;
    absl::StrAppend(&messages, messages.empty() ? "" : "; ",
                    std::string(tasks::PlanStatusName(r->status)), ": ", r->message);
    if (r->status == PlanStatus::kStartInCollision || r->status == PlanStatus::kInvalidInput ||
        r->status == PlanStatus::kCancelled || r->status == PlanStatus::kTimedOut)
      break;  // no other grasp configuration changes these
  }
  return finish(out.status, absl::StrCat("no grasp configuration planned: ", messages));
}

}  // namespace

void ServerCore::PlanMotionBatch(std::span<const BatchItem<MotionWorkItem>> items,
                                 std::span<tasks::PlanResult> results) {
  std::vector<size_t> slots;
  std::vector<MotionCallState*> calls;
  for (size_t i = 0; i < items.size(); ++i) {
    MotionCallState* state = items[i].item->state.get();
    if (state->Stopped()) {
      results[i].status = state->stop.client_cancelled ? tasks::PlanStatus::kCancelled
                                                       : tasks::PlanStatus::kTimedOut;
      continue;
    }
    if (std::find(calls.begin(), calls.end(), state) == calls.end()) calls.push_back(state);
    slots.push_back(i);
  }
  if (slots.empty()) return;
  const MotionWorkItem& first = *items[slots.front()].item;
  const MotionCallState& call = *first.state;
  tasks::PlanOptions options = call.call.options;
  options.num_threads = 1;
  if (const MotionGroup& group = call.groups[first.group]; group.motion != nullptr) {
    // Every item of the batch shares this context (the batch key names it).
    std::vector<tasks::RobotMotionItem> batch;
    for (const size_t i : slots) {
      const MotionWorkItem& w = *items[i].item;
      batch.push_back(std::move(w.state->call.items[w.item].motion));
      // Randomness keyed by the item's place in ITS call, not in this batch.
      batch.back().stream_index = w.item;
    }
    absl::StatusOr<std::vector<tasks::PlanResult>> planned =
        tasks::PlanRobotMotion(*group.motion, batch, options, call.call.motion, BatchStop(calls));
    for (size_t k = 0; k < slots.size(); ++k) {
      if (planned.ok()) {
        results[slots[k]] = std::move((*planned)[k]);
      } else {
        results[slots[k]].status = tasks::PlanStatus::kInvalidInput;
        results[slots[k]].message = std::string(planned.status().message());
      }
    }
    return;
  }
  // Grasp goals, one after the other, each under its own call's stop.
  for (const size_t i : slots) {
    const MotionWorkItem& w = *items[i].item;
    MotionCallState* state = w.state.get();
    const GraspWorld& world = *state->groups[w.group].grasp;
    const MotionCallItem& item = state->call.items[w.item];
    results[i] = PlanGraspGoal(*world.context, world.X_WE, state->robot->robot, item.motion.start,
                               *item.grasp, w.item, options,
                               BatchStop(std::vector<MotionCallState*>{state}));
  }
}

}  // namespace automoma::server
