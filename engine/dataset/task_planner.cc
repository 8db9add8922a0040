#include "engine/dataset/task_planner.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/validate/validator.h"

namespace automoma {
namespace {

using ContextGetter = std::function<absl::StatusOr<std::shared_ptr<const tasks::PlanningContext>>(
    const std::shared_ptr<const Vkc>&)>;

// A grasp-switching unit: contexts for every listed grasp, one
// PlanWithGraspSwitch call per seed (task_planner.h).
absl::StatusOr<std::vector<PlannedTrajectory>> PlanGraspSwitchUnit(
    const PlanningUnit& unit, const std::vector<uint64_t>& seeds, const StopCondition& stop,
    const tasks::PlanOptions& plan, const tasks::GraspSwitchOptions& switch_options,
    const ContextGetter& get_context) {
  std::vector<std::shared_ptr<const tasks::PlanningContext>> contexts;  // keeps them alive
  std::vector<const tasks::PlanningContext*> raw;
  for (const auto& vkc : unit.vkcs) {
    AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const tasks::PlanningContext> context,
                              get_context(vkc));
    raw.push_back(context.get());
    contexts.push_back(std::move(context));
  }
  tasks::GraspSwitchWorld world;
  world.object = unit.element->object;
  world.X_WO = unit.element->X_WE;
  world.scene = unit.scene;
  world.object_element = unit.element->name;
  tasks::PlanItem item;
  AUTOMOMA_ASSIGN_OR_RETURN(item.start_object, ObjectValuesToVkc(*unit.vkc, unit.start_values));
  AUTOMOMA_ASSIGN_OR_RETURN(item.goal_object, ObjectValuesToVkc(*unit.vkc, unit.goal_values));
  std::vector<PlannedTrajectory> out;
  for (const uint64_t seed : seeds) {
    if (stop.Cancelled()) return absl::CancelledError("cancelled");
    tasks::PlanOptions item_options = plan;
    item_options.random_seed = seed;
    AUTOMOMA_ASSIGN_OR_RETURN(
        tasks::GraspSwitchResult r,
        tasks::PlanWithGraspSwitch(raw, item, world, item_options, switch_options, stop));
    if (r.plan.status == tasks::PlanStatus::kCancelled) return absl::CancelledError("cancelled");
    PlannedTrajectory p;
    p.valid = r.plan.status == tasks::PlanStatus::kSuccess;
    p.failure = p.valid ? ""
                        : absl::StrCat(std::string(tasks::PlanStatusName(r.plan.status)), ": ",
                                       r.plan.message);
    p.waypoints = std::move(r.plan.waypoints);
    p.dt = r.plan.dt;
    if (p.valid) {
      p.grasp_a = r.grasp_a;
      p.grasp_b = r.grasp_b;
      p.transition_begin = r.transition_begin;
      p.switch_index = r.switch_index;
    }
    if (p.waypoints.cols() < 2 || !(p.dt > 0) || p.grasp_a < 0 || p.grasp_b < 0) {
      p.valid = false;
      p.grasp_a = p.grasp_b = 0;
      p.transition_begin = p.switch_index = -1;
      p.waypoints = Eigen::MatrixXd::Zero(unit.vkc->num_dofs(), 2);
      p.dt = plan.dt;
    }
    p.planning_time_s = r.plan.timings.total_s;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

UnitPlanner MakeTaskPlanner(const ValidatedJob& job, const TaskPlannerOptions& options) {
  // A few recent contexts (each holds an ESDF), keyed by VKC: units that
  // share a VKC (same scene, object, grasp, start) share its context.
  struct Cache {
    std::mutex mutex;
    std::deque<std::pair<std::shared_ptr<const Vkc>, std::shared_ptr<const tasks::PlanningContext>>>
        contexts;
  };
  // At least 4; a grasp-switching unit needs all of its grasps' at once.
  size_t max_contexts = 4;
  for (const JobUnit& unit : job.units) max_contexts = std::max(max_contexts, unit.grasps.size());
  auto cache = std::make_shared<Cache>();
  tasks::PlanOptions plan = options.plan;
  plan.ik_seeds = job.config.ik_seeds;
  plan.ik_clusters = job.config.ik_clusters;
  plan.validation.max_position_drift = job.config.max_position_drift;
  plan.validation.max_rotation_drift = job.config.max_rotation_drift;
  plan.num_threads = 1;  // parallelism is over units
  const tasks::PlanningContextOptions context_options = options.context;
  const tasks::GraspSwitchOptions switch_options = options.grasp_switch;
  // The job's robot with its home-pose contacts found once, not per context
  // (on an error, each context looks again and reports it).
  auto robot = std::make_shared<RobotDescription>(*job.robot);
  if (!validate::FindHomePoseContacts(*robot).ok()) robot->home_pose_contacts.reset();
  return [cache, plan, context_options, switch_options, max_contexts, robot](
             const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
             const StopCondition& stop) -> absl::StatusOr<std::vector<PlannedTrajectory>> {
    auto get_context = [&](const std::shared_ptr<const Vkc>& vkc)
        -> absl::StatusOr<std::shared_ptr<const tasks::PlanningContext>> {
      {
        std::lock_guard<std::mutex> lock(cache->mutex);
        for (const auto& [cached_vkc, cached] : cache->contexts) {
          if (cached_vkc == vkc) return cached;
        }
      }
      AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const tasks::PlanningContext> context,
                                tasks::BuildPlanningContext(vkc, *robot, unit.scene,
                                                            unit.element->name, context_options));
      std::lock_guard<std::mutex> lock(cache->mutex);
      cache->contexts.emplace_back(vkc, context);
      if (cache->contexts.size() > max_contexts) cache->contexts.pop_front();
      return context;
    };
    if (unit.unit->grasp_switch)
      return PlanGraspSwitchUnit(unit, seeds, stop, plan, switch_options, get_context);
    AUTOMOMA_ASSIGN_OR_RETURN(const std::shared_ptr<const tasks::PlanningContext> context,
                              get_context(unit.vkc));
    tasks::PlanItem item;
    if (unit.unit->goal_object_pose) {
      // Object-pose goal (planner.h point 5): from the element's placement to
      // X_WF*; q_O (m ≥ 0 object DoFs) given only when there are any.
      item.goal_object_pose = *unit.unit->goal_object_pose;
      item.start_object_pose = *unit.unit->start_object_pose;
      if (unit.vkc->num_object_dofs > 0) {
        AUTOMOMA_ASSIGN_OR_RETURN(item.start_object,
                                  ObjectValuesToVkc(*unit.vkc, unit.start_values));
      }
    } else {
      AUTOMOMA_ASSIGN_OR_RETURN(item.start_object, ObjectValuesToVkc(*unit.vkc, unit.start_values));
      AUTOMOMA_ASSIGN_OR_RETURN(item.goal_object, ObjectValuesToVkc(*unit.vkc, unit.goal_values));
    }
    std::vector<PlannedTrajectory> out;
    for (const uint64_t seed : seeds) {
      if (stop.Cancelled()) return absl::CancelledError("cancelled");
      tasks::PlanOptions item_options = plan;
      item_options.random_seed = seed;
      AUTOMOMA_ASSIGN_OR_RETURN(
          std::vector<tasks::PlanResult> results,
          tasks::PlanTasks(*context, std::span<const tasks::PlanItem>(&item, 1), item_options,
                           stop));
      if (results.size() != 1)
        return absl::InternalError("PlanTasks returned no result for one item");
      tasks::PlanResult& r = results[0];
      if (r.status == tasks::PlanStatus::kCancelled) return absl::CancelledError("cancelled");
      PlannedTrajectory p;
      p.valid = r.status == tasks::PlanStatus::kSuccess && (!plan.validate || r.validation.valid);
      p.failure = p.valid
                      ? ""
                      : absl::StrCat(std::string(tasks::PlanStatusName(r.status)), ": ", r.message);
      if (r.timed && r.timed->waypoints.cols() >= 2 && r.timed->dt > 0) {
        p.waypoints = std::move(r.timed->waypoints);
        p.dt = r.timed->dt;
      } else {
        p.waypoints = std::move(r.waypoints);
        p.dt = r.dt;
      }
      if (p.waypoints.cols() < 2 || !(p.dt > 0)) {
        p.valid = false;
        p.waypoints = Eigen::MatrixXd::Zero(unit.vkc->num_dofs(), 2);
        p.dt = plan.dt;
      }
      p.planning_time_s = r.timings.total_s;
      out.push_back(std::move(p));
    }
    return out;
  };
}

}  // namespace automoma
