#pragma once
// Shared by the engine/tasks tests: small planning budgets that keep each
// test binary fast on a 2-core CI machine, with strict validation.

#include "engine/tasks/planner.h"
#include "engine/validate/validator.h"

namespace automoma::tasks::test_util {

/// 32 IK seeds → 2 clusters, 2 trajopt seeds, ≤ 4 start × goal pairs,
/// seed 7, 60 s budget, strict validation (1 mm / 0.01 rad).
inline PlanOptions FastPlanOptions() {
  PlanOptions o;
  o.ik_seeds = 32;
  o.ik_clusters = 2;
  o.trajopt_seeds = 2;
  o.max_pairs = 4;
  o.random_seed = 7;
  o.time_budget_s = 60.0;
  o.validation = validate::ValidationOptions::Strict();
  return o;
}

}  // namespace automoma::tasks::test_util
