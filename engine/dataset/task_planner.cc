#include "engine/dataset/task_planner.h"

#include <deque>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"

namespace automoma {

UnitPlanner MakeTaskPlanner(const ValidatedJob& job, const TaskPlannerOptions& options) {
  // A few recent contexts (each holds an ESDF), keyed by VKC: units that
  // share a VKC (same scene, object, grasp, start) share its context.
  struct Cache {
    std::mutex mutex;
    std::deque<std::pair<std::shared_ptr<const Vkc>, std::shared_ptr<const tasks::PlanningContext>>> contexts;
  };
  constexpr size_t kMaxContexts = 4;
  auto cache = std::make_shared<Cache>();
  tasks::PlanOptions plan = options.plan;
  plan.ik_seeds = job.config.ik_seeds;
  plan.ik_clusters = job.config.ik_clusters;
  plan.validation.max_position_drift = job.config.max_position_drift;
  plan.validation.max_rotation_drift = job.config.max_rotation_drift;
  plan.num_threads = 1;  // parallelism is over units
  const tasks::PlanningContextOptions context_options = options.context;
  return [cache, plan, context_options, kMaxContexts](const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
                                        const std::atomic<bool>* cancel)
             -> absl::StatusOr<std::vector<PlannedTrajectory>> {
    std::shared_ptr<const tasks::PlanningContext> context;
    {
      std::lock_guard<std::mutex> lock(cache->mutex);
      for (const auto& [vkc, cached] : cache->contexts) {
        if (vkc == unit.vkc) context = cached;
      }
    }
    if (!context) {
      AUTOMOMA_ASSIGN_OR_RETURN(context, tasks::BuildPlanningContext(unit.vkc, *unit.job->robot, unit.scene,
                                                                     unit.element->name, context_options));
      std::lock_guard<std::mutex> lock(cache->mutex);
      cache->contexts.emplace_back(unit.vkc, context);
      if (cache->contexts.size() > kMaxContexts) cache->contexts.pop_front();
    }
    tasks::PlanItem item;
    AUTOMOMA_ASSIGN_OR_RETURN(item.start_object, ObjectValuesToVkc(*unit.vkc, unit.start_values));
    AUTOMOMA_ASSIGN_OR_RETURN(item.goal_object, ObjectValuesToVkc(*unit.vkc, unit.goal_values));
    std::vector<PlannedTrajectory> out;
    for (const uint64_t seed : seeds) {
      if (cancel != nullptr && cancel->load()) return absl::CancelledError("cancelled");
      tasks::PlanOptions item_options = plan;
      item_options.random_seed = seed;
      AUTOMOMA_ASSIGN_OR_RETURN(std::vector<tasks::PlanResult> results,
                                tasks::PlanTasks(*context, std::span<const tasks::PlanItem>(&item, 1), item_options,
                                                 cancel));
      if (results.size() != 1) return absl::InternalError("PlanTasks returned no result for one item");
      tasks::PlanResult& r = results[0];
      if (r.status == tasks::PlanStatus::kCancelled) return absl::CancelledError("cancelled");
      PlannedTrajectory p;
      p.valid = r.status == tasks::PlanStatus::kSuccess && (!plan.validate || r.validation.valid);
      p.failure = p.valid ? "" : absl::StrCat(std::string(tasks::PlanStatusName(r.status)), ": ", r.message);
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
