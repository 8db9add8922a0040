#pragma once
// The production UnitPlanner: engine/tasks (planner.h). Per unit, one
// PlanningContext (scene ESDF without the task object, spheres, validator)
// built by BuildPlanningContext and cached per VKC (the 4 most recent); per seed one PlanTasks
// call with a single item (start_object → goal_object, IK from scratch) and
// PlanOptions::random_seed = the item seed, so item i's result depends only
// on its seed (deterministic; the pipeline's units run on separate threads).
// The job's ik.seeds / ik.clusters and validation thresholds go into
// PlanOptions; an item is valid when PlanStatus is kSuccess and its
// validation report says valid. The written trajectory is the time-scaled
// one (TimedTrajectory waypoints and dt) when time scaling ran.

#include "engine/dataset/pipeline.h"
#include "engine/tasks/planner.h"

namespace automoma {

struct TaskPlannerOptions {
  tasks::PlanningContextOptions context;
  tasks::PlanOptions plan;  // ik_seeds, ik_clusters, random_seed, validation: set from the job
};

UnitPlanner MakeTaskPlanner(const ValidatedJob& job, const TaskPlannerOptions& options = {});

}  // namespace automoma
