#pragma once
// Shared by the dataset tests that run a job through the production planner
// (engine/dataset/task_planner.h): the small planning budgets and the suite
// preamble "parse the job text, validate it with its output in a fresh temp
// dir, run it with MakeTaskPlanner as planner 'tasks', keep what the planner
// returned".

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/status_macros.h"
#include "engine/dataset/job.h"
#include "engine/dataset/pipeline.h"
#include "engine/dataset/task_planner.h"
#include "tests/common/temp_dir.h"

namespace automoma::testing {

/// The small budgets of tests/tasks (tasks_test_util.h FastPlanOptions): 2
/// trajopt seeds, ≤ 4 start × goal pairs, 60 s; the job's IK seeds and
/// thresholds.
inline TaskPlannerOptions FastTaskPlannerOptions() {
  TaskPlannerOptions o;
  o.plan.trajopt_seeds = 2;
  o.plan.max_pairs = 4;
  o.plan.time_budget_s = 60.0;
  return o;
}

/// A job that has run (RunJobWithTaskPlanner). Its output is dir/"run".
struct PlannedJob {
  explicit PlannedJob(std::string_view dir_prefix) : dir(dir_prefix) {}
  TempDir dir;
  ValidatedJob job;
  JobSummary summary;
  /// What the planner returned (ok calls only), by unit id: the last call
  /// of each unit.
  std::map<std::string, std::vector<PlannedTrajectory>> plans;

  /// plans of a one-unit job (empty when the planner never succeeded).
  const std::vector<PlannedTrajectory>& OnlyUnitPlans() const {
    static const std::vector<PlannedTrajectory> kNone;
    return plans.empty() ? kNone : plans.begin()->second;
  }
};

/// Parses `job_text` (ParseJob with base_dir and source), sets its output
/// to <temp dir>/run, validates it and runs it with MakeTaskPlanner(job,
/// options) recorded as planner "tasks". Errors: those of ParseJob,
/// ValidateJob and RunJob.
inline absl::StatusOr<std::unique_ptr<PlannedJob>> RunJobWithTaskPlanner(
    std::string_view dir_prefix, const std::string& job_text, const std::string& base_dir,
    const std::string& source, const TaskPlannerOptions& options) {
  auto run = std::make_unique<PlannedJob>(dir_prefix);
  AUTOMOMA_ASSIGN_OR_RETURN(JobConfig config, ParseJob(job_text, base_dir, source));
  config.output_dir = (run->dir / "run").string();
  AUTOMOMA_ASSIGN_OR_RETURN(run->job, ValidateJob(config));
  const UnitPlanner planner = MakeTaskPlanner(run->job, options);
  auto mutex = std::make_shared<std::mutex>();
  RunOptions run_options;
  run_options.planner =
      [planner, mutex, plans = &run->plans](
          const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
          const StopCondition& stop) -> absl::StatusOr<std::vector<PlannedTrajectory>> {
    auto planned = planner(unit, seeds, stop);
    if (planned.ok()) {
      const std::lock_guard<std::mutex> lock(*mutex);
      (*plans)[unit.unit->id] = *planned;
    }
    return planned;
  };
  run_options.planner_name = "tasks";
  AUTOMOMA_ASSIGN_OR_RETURN(run->summary, RunJob(run->job, run_options));
  return run;
}

}  // namespace automoma::testing
