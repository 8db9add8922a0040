#pragma once
// The production UnitPlanner: engine/tasks (planner.h). Per unit, one
// PlanningContext (scene ESDF without the task object, spheres, validator)
// built by BuildPlanningContext and cached per VKC (the 4 most recent); per seed one PlanTasks
// call with a single item (start_object → goal_object, IK from scratch; for
// an object-pose task goal_object_pose = the unit's X_WF* from
// start_object_pose = the element's placement X_WF0, planner.h point 5) and
// PlanOptions::random_seed = the item seed, so item i's result depends only
// on its seed (deterministic; the pipeline's units run on separate threads).
// The job's ik.seeds / ik.clusters and validation thresholds go into
// PlanOptions; an item is valid when PlanStatus is kSuccess and its
// validation report says valid. The written trajectory is the time-scaled
// one (TimedTrajectory waypoints and dt) when time scaling ran.
//
// Grasp-switching units (job.h): one context per listed grasp (built and
// cached like the per-grasp units' — a unit over K grasps keeps all K), per
// seed one PlanWithGraspSwitch call (tasks/grasp_switch.h) with the same
// PlanOptions (random_seed = the item seed) and GraspSwitchWorld = the
// unit's scene with the task element replaced by the object at φ_mid. Valid
// when its plan.status is kSuccess (that verdict covers segment A, the
// transition and segment B, each with its own validator); the written
// trajectory is the spliced one (plan.waypoints at plan.dt) with the grasps
// and transition columns of the result. planning_time_s = plan.timings.total_s.

#include "engine/dataset/pipeline.h"
#include "engine/tasks/grasp_switch.h"
#include "engine/tasks/planner.h"

namespace automoma {

struct TaskPlannerOptions {
  tasks::PlanningContextOptions context;
  tasks::PlanOptions plan;  // ik_seeds, ik_clusters, random_seed, validation: set from the job
  tasks::GraspSwitchOptions grasp_switch;  // for grasp-switching units
};

UnitPlanner MakeTaskPlanner(const ValidatedJob& job, const TaskPlannerOptions& options = {});

}  // namespace automoma
