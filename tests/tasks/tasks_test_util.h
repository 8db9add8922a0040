#pragma once
// Shared by the engine/tasks tests: small planning budgets that keep each
// test binary fast on a 2-core CI machine, with strict validation.

#include <gtest/gtest.h>

#include <memory>

#include "engine/kinematics/robot.h"
#include "engine/tasks/planner.h"
#include "engine/validate/validator.h"
#include "tests/common/assets.h"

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

/// summit_franka (configs/robots/summit_franka.yaml), loaded once per test
/// binary; a load failure is a test failure (and a null pointer).
inline const std::shared_ptr<const RobotDescription>& SummitFranka() {
  static const auto* robot = [] {
    auto r = LoadRobotConfig(testing::ProjectFile("configs/robots/summit_franka.yaml"));
    EXPECT_TRUE(r.ok()) << r.status();
    return new std::shared_ptr<const RobotDescription>(
        r.ok() ? std::make_shared<const RobotDescription>(*std::move(r)) : nullptr);
  }();
  return *robot;
}

/// The carry room of the box tests: a floor, two 0.45 m tables 1 m apart
/// (y = ±0.5 at x = 1.05) and a 0.65 m divider between them, so the box
/// must be lifted over it.
inline constexpr const char* kTableRoomYaml = R"(name: table_room
bounds: {min: [-1.0, -1.5, -0.05], max: [2.0, 1.5, 1.6]}
elements:
  - {name: floor, type: box, size: [3.0, 3.0, 0.05], xyz: [0.5, 0, -0.025], tags: [floor]}
  - {name: table_a, type: box, size: [0.6, 0.6, 0.45], xyz: [1.05, -0.5, 0.225]}
  - {name: table_b, type: box, size: [0.6, 0.6, 0.45], xyz: [1.05, 0.5, 0.225]}
  - {name: divider, type: box, size: [0.4, 0.06, 0.65], xyz: [1.05, 0, 0.325]}
)";

}  // namespace automoma::tasks::test_util
