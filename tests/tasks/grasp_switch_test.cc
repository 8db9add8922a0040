// Grasp switching (engine/tasks/grasp_switch.h) on the dishwasher door with
// summit_franka in free space (door 1.1 m in front of the origin, facing
// it), over the door's FULL range 0 → 1.57 rad (door horizontal).
// The dishwasher's grip bar sits on the door's top edge (configs/objects/
// dishwasher.{urdf,yaml}): closed, it is 0.87 m up; flat, 0.10 m up beyond
// the door's free edge. Its grasps split by approach: front_* (45° from the
// front and above) hold the closed door, but with the door flat they would
// come from under the floor — the goal IK at 1.57 does not even converge
// (kinematically out of reach of the arm); from_door_top_45* (over the top
// edge, from the inner side) and from_door_edge (along the door, from
// beyond its edge) reach the opened door, but on the closed door they find
// no collision-free start (the hand over the carcass top). Measured with
// these options (seed 7): every grasp alone fails on 0 → 1.57 (front_*:
// ik_fail at the goal, the others: ik_fail at the start). The switch: with
// the default split order, f = 1/2 (φ_mid = 0.785) finds segment A for 3
// front grasps but no grasp plans 0.785 → 1.57, f = 2/3 and 1/3 fail too,
// f = 0.6 (φ_mid = 0.942) succeeds: front_center on [0, φ_mid], then
// from_door_top_45_pos_y on [φ_mid, 1.57]; the test tries f = 0.6 first.
// Independent checks on the spliced
// result: per-sample steps against the velocity limits, the object value
// (original convention, from the DoF signs) monotone and held during the
// transition, the grasp schedule, each segment re-validated strictly with
// its own grasp's VKC validator, the chain closure by FK of the original
// object's fixed link, and the TCP's distance from the handle during the
// transition (the hand does leave it).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "engine/common/status_macros.h"
#include "engine/objects/object_config.h"
#include "engine/tasks/grasp_switch.h"
#include "engine/tasks/planner.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/vkc_tasks.h"
#include "tests/tasks/tasks_test_util.h"

namespace automoma::tasks {
namespace {

using ::automoma::testing::BuildObjectVkc;
using ::automoma::testing::ProjectFile;

constexpr double kGoal = 1.57;  // rad, door_joint: the full range

struct Dishwasher {
  std::shared_ptr<const RobotDescription> robot;
  std::shared_ptr<const ObjectDescription> object;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::vector<std::shared_ptr<const PlanningContext>> contexts;  // one per grasp, config order
  std::vector<const PlanningContext*> raw;
};

absl::StatusOr<Dishwasher> MakeDishwasher() {
  Dishwasher d;
  AUTOMOMA_ASSIGN_OR_RETURN(RobotDescription robot,
                            LoadRobotConfig(ProjectFile("configs/robots/summit_franka.yaml")));
  d.robot = std::make_shared<const RobotDescription>(std::move(robot));
  AUTOMOMA_ASSIGN_OR_RETURN(ObjectDescription object,
                            LoadObjectConfig(ProjectFile("configs/objects/dishwasher.yaml")));
  d.object = std::make_shared<const ObjectDescription>(std::move(object));
  d.X_WO.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  d.X_WO.translation() = Eigen::Vector3d(1.1, 0.0, 0.0);
  for (const Grasp& g : d.object->grasps) {
    AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc,
                              BuildObjectVkc(*d.robot, *d.object, g, {.X_W_root = d.X_WO}));
    AUTOMOMA_ASSIGN_OR_RETURN(
        auto ctx,
        BuildPlanningContext(std::make_shared<const Vkc>(std::move(vkc)), *d.robot, nullptr, ""));
    d.contexts.push_back(ctx);
    d.raw.push_back(ctx.get());
  }
  return d;
}

const Dishwasher& Get() {
  static const Dishwasher* d = [] {
    auto made = MakeDishwasher();
    EXPECT_TRUE(made.ok()) << made.status();
    return new Dishwasher(made.ok() ? *std::move(made) : Dishwasher{});
  }();
  return *d;
}

PlanOptions TestOptions() { return test_util::FastPlanOptions(); }

PlanItem Item(const Vkc& vkc, double phi0, double phi1) {
  PlanItem item;
  auto q0 = ObjectValuesToVkc(vkc, {{"door_joint", phi0}});
  auto q1 = ObjectValuesToVkc(vkc, {{"door_joint", phi1}});
  EXPECT_TRUE(q0.ok() && q1.ok());
  item.start_object = *q0;
  item.goal_object = *q1;
  return item;
}

// door_joint in the ORIGINAL convention from a VKC state (q = sign · x).
double Door(const Vkc& vkc, const Eigen::VectorXd& x) {
  const int i = vkc.num_dofs() - 1;
  EXPECT_EQ(vkc.dofs[i].joint, "door_joint");
  return vkc.dofs[i].sign * x[i];
}

// (a) Each grasp alone fails on the full range 0 → 1.57 (file comment).
TEST(GraspSwitchTest, NoSingleGraspOpensTheDoor) {
  const Dishwasher& d = Get();
  ASSERT_EQ(d.contexts.size(), 7u);
  for (size_t g = 0; g < d.contexts.size(); ++g) {
    const PlanItem item = Item(*d.contexts[g]->vkc, 0.0, kGoal);
    ASSERT_OK_AND_ASSIGN(auto r, PlanTasks(*d.contexts[g], std::span(&item, 1), TestOptions()));
    std::cout << "[ info ] " << d.object->grasps[g].name << " 0 → " << kGoal << ": "
              << PlanStatusName(r[0].status) << " " << r[0].message << "\n";
    EXPECT_NE(r[0].status, PlanStatus::kSuccess) << d.object->grasps[g].name << " to " << kGoal;
  }
}

// (b) Switching succeeds; the spliced trajectory is checked independently.
TEST(GraspSwitchTest, SwitchOpensTheDoor) {
  const Dishwasher& d = Get();
  ASSERT_EQ(d.contexts.size(), 7u);
  const Vkc& v0 = *d.contexts[0]->vkc;
  const PlanItem item = Item(v0, 0.0, kGoal);
  GraspSwitchWorld world;
  world.object = d.object;
  world.X_WO = d.X_WO;
  GraspSwitchOptions so;
  so.try_single_grasp = false;                 // shown by NoSingleGraspOpensTheDoor
  so.split_fractions = {0.6, 0.5, 2.0 / 3.0};  // measured: 0.6 (φ_mid = 0.942) works (file comment)
  ASSERT_OK_AND_ASSIGN(GraspSwitchResult r,
                       PlanWithGraspSwitch(d.raw, item, world, TestOptions(), so));
  std::cout << "[ info ] switch: " << PlanStatusName(r.plan.status) << " " << r.plan.message
            << "; grasps " << (r.grasp_a >= 0 ? d.object->grasps[r.grasp_a].name : "-") << " → "
            << (r.grasp_b >= 0 ? d.object->grasps[r.grasp_b].name : "-") << ", splits "
            << r.splits_tried << ", transitions " << r.transitions_tried << ", samples "
            << r.plan.waypoints.cols() << " (transition [" << r.transition_begin << ", "
            << r.switch_index << "]), dt " << r.plan.dt << " s; time: total "
            << r.plan.timings.total_s << " s (IK " << r.plan.timings.ik_s << ", trajopt "
            << r.plan.timings.trajopt_s << ", validate " << r.plan.timings.validate_s
            << "), transition world " << r.transition_world_s << " s, transition " << r.transition_s
            << " s\n";
  for (const std::string& line : r.attempts) std::cout << "[ info ]   " << line << "\n";
  ASSERT_EQ(r.plan.status, PlanStatus::kSuccess) << r.plan.message;
  ASSERT_GE(r.grasp_a, 0);
  ASSERT_GE(r.grasp_b, 0);
  ASSERT_NE(r.grasp_a, r.grasp_b);
  const Vkc& va = *d.contexts[r.grasp_a]->vkc;
  const Vkc& vb = *d.contexts[r.grasp_b]->vkc;
  const Eigen::MatrixXd& X = r.plan.waypoints;
  const int n = v0.num_dofs();
  ASSERT_EQ(X.rows(), n);
  const int T = static_cast<int>(X.cols());
  ASSERT_GT(r.transition_begin, 0);
  ASSERT_GT(r.switch_index, r.transition_begin);
  ASSERT_LT(r.switch_index, T - 1);
  ASSERT_GT(r.plan.dt, 0.0);

  // Grasp schedule: A … A then B … B, switching at switch_index.
  ASSERT_EQ(static_cast<int>(r.plan.grasp_schedule.size()), T);
  for (int t = 0; t < T; ++t) {
    EXPECT_EQ(r.plan.grasp_schedule[t], t < r.switch_index ? r.grasp_a : r.grasp_b) << t;
  }

  // Continuity: no step larger than the velocity limit allows at dt.
  const Eigen::VectorXd& vmax = d.contexts[0]->dof.velocity_limits;
  double worst = 0.0;
  for (int t = 0; t + 1 < T; ++t) {
    for (int i = 0; i < n; ++i) {
      const double step = std::abs(X(i, t + 1) - X(i, t));
      if (std::isfinite(vmax[i])) worst = std::max(worst, step / (vmax[i] * r.plan.dt));
      ASSERT_LE(step, vmax[i] * r.plan.dt * (1.0 + 1e-6) + 1e-9)
          << "dof " << v0.model.dof_names[i] << " at " << t;
    }
  }
  std::cout << "[ info ] worst step / (v_max dt) = " << worst << "\n";
  {
    // Position, velocity and acceleration limits over the WHOLE spliced
    // trajectory, junctions included (no drift or collision check: no one
    // VKC describes all three parts).
    validate::ValidationOptions limits_only = validate::ValidationOptions::Strict();
    limits_only.check_collision = false;
    limits_only.max_position_drift = std::numeric_limits<double>::infinity();
    limits_only.max_rotation_drift = std::numeric_limits<double>::infinity();
    const auto rep =
        validate::ValidateTrajectory(*d.contexts[0]->validation, X, r.plan.dt, limits_only);
    EXPECT_TRUE(rep.valid) << rep.message;
    Eigen::MatrixXd jump = X;  // control: a 0.2 rad jump of the first arm joint after the switch
    jump.rightCols(T - r.switch_index).row(3).array() += 0.2;
    const auto bad =
        validate::ValidateTrajectory(*d.contexts[0]->validation, jump, r.plan.dt, limits_only);
    EXPECT_FALSE(bad.valid);
  }

  // Object value: from 0 to the goal, monotone, held during the transition.
  EXPECT_NEAR(Door(v0, X.col(0)), 0.0, 1e-9);
  EXPECT_NEAR(Door(v0, X.col(T - 1)), kGoal, 1e-9);
  const double mid = Door(v0, X.col(r.transition_begin));
  EXPECT_GT(mid, 0.05);
  EXPECT_LT(mid, kGoal - 0.05);
  // Monotone up to 1e-4 rad: the clamped-spline resampling of segment A
  // wiggles by ≤ 3e-5 rad while the door is still at 0 (measured).
  for (int t = 0; t + 1 < T; ++t) EXPECT_GE(Door(v0, X.col(t + 1)), Door(v0, X.col(t)) - 1e-4) << t;
  for (int t = r.transition_begin; t <= r.switch_index; ++t)
    EXPECT_EQ(Door(v0, X.col(t)), mid) << t;

  // Segments: strict validation with their own VKC's validator, on the
  // spliced columns (independently of what PlanTasks reported).
  EXPECT_TRUE(r.segment_a.validation.valid);
  EXPECT_TRUE(r.segment_b.validation.valid);
  const auto strict = validate::ValidationOptions::Strict();
  const auto rep_a = validate::ValidateTrajectory(
      *d.contexts[r.grasp_a]->validation, X.leftCols(r.transition_begin + 1), r.plan.dt, strict);
  const auto rep_b = validate::ValidateTrajectory(
      *d.contexts[r.grasp_b]->validation, X.rightCols(T - r.switch_index), r.plan.dt, strict);
  EXPECT_TRUE(rep_a.valid) << rep_a.message;
  EXPECT_TRUE(rep_b.valid) << rep_b.message;
  EXPECT_TRUE(r.transition_validation.valid) << r.transition_validation.message;
  EXPECT_TRUE(r.transition_validation.world_collision_checked);
  EXPECT_TRUE(r.transition_validation.self_collision_checked);

  // The transition's world holds the dishwasher at φ_mid: re-validating the
  // transition's robot columns there passes, and the same robot pushed
  // 0.3 m further into the door (base x toward the dishwasher) collides.
  ASSERT_NE(r.transition_context, nullptr);
  const int nr = r.transition_context->vkc->num_dofs();
  ASSERT_EQ(nr, n - 1);
  const Eigen::MatrixXd R =
      X.block(0, r.transition_begin, nr, r.switch_index - r.transition_begin + 1);
  const auto rep_t =
      validate::ValidateTrajectory(*r.transition_context->validation, R, r.plan.dt, strict);
  std::cout << "[ info ] transition re-validated: " << rep_t.message << " (" << rep_t.poses_checked
            << " poses)\n";
  Eigen::MatrixXd pushed = R.col(0);
  const Eigen::Vector3d toward =
      (d.X_WO.translation() - Eigen::Vector3d(R(0, 0), R(1, 0), 0.0)).normalized();
  pushed(0, 0) += 0.3 * toward.x();
  pushed(1, 0) += 0.3 * toward.y();
  const auto rep_p =
      validate::ValidateTrajectory(*r.transition_context->validation, pushed, r.plan.dt, strict);
  EXPECT_FALSE(rep_p.valid);
  EXPECT_EQ(rep_p.kind, validate::ViolationKind::kWorldCollision) << rep_p.message;

  // Chain closure by FK of the dishwasher body (original frame) in A and B.
  auto chain_error = [&](const Vkc& vkc, int t) {
    Data data(vkc.model);
    ForwardKinematics(vkc.model, data, X.col(t), vkc.X_W_robot_root);
    const Eigen::Isometry3d Xb =
        ObjectLinkPose(vkc, data, vkc.ObjectLinkIndex(d.object->fixed_link));
    return (Xb.translation() - d.X_WO.translation()).norm();
  };
  for (int t = 0; t <= r.transition_begin; ++t) EXPECT_LT(chain_error(va, t), 1e-2) << t;
  for (int t = r.switch_index; t < T; ++t) EXPECT_LT(chain_error(vb, t), 1e-2) << t;

  // The hand leaves the handle during the transition: the TCP's largest
  // distance from grasp A's TCP pose at φ_mid (= the handle, held still).
  Data da(va.model);
  ForwardKinematics(va.model, da, X.col(r.transition_begin), va.X_W_robot_root);
  const Eigen::Vector3d p_grasp_a = da.X_WL[va.end_effector_link].translation();
  double away = 0.0;
  for (int t = r.transition_begin; t <= r.switch_index; ++t) {
    Data dt(va.model);
    ForwardKinematics(va.model, dt, X.col(t), va.X_W_robot_root);
    away = std::max(away, (dt.X_WL[va.end_effector_link].translation() - p_grasp_a).norm());
  }
  std::cout << "[ info ] gripper touch-free through the retreat/approach: "
            << r.transition_touch_free << "\n";
  std::cout << "[ info ] TCP leaves grasp A's pose by up to " << away << " m\n";
  EXPECT_GT(away, so.retreat_distance - 1e-3);
}

// A goal one grasp reaches alone: returned as is, constant schedule.
TEST(GraspSwitchTest, SingleGraspWhenItSuffices) {
  const Dishwasher& d = Get();
  ASSERT_EQ(d.contexts.size(), 7u);
  const std::vector<const PlanningContext*> ctxs = {
      d.raw[6], d.raw[2]};  // from_door_edge fails (start), front_neg_y works
  GraspSwitchWorld world;
  world.object = d.object;
  world.X_WO = d.X_WO;
  const PlanItem item = Item(*d.contexts[2]->vkc, 0.0, 0.6);
  ASSERT_OK_AND_ASSIGN(GraspSwitchResult r, PlanWithGraspSwitch(ctxs, item, world, TestOptions()));
  ASSERT_EQ(r.plan.status, PlanStatus::kSuccess) << r.plan.message;
  EXPECT_EQ(r.grasp_a, 1);
  EXPECT_EQ(r.grasp_b, 1);
  EXPECT_EQ(r.switch_index, -1);
  ASSERT_EQ(r.plan.grasp_schedule.size(), static_cast<size_t>(r.plan.waypoints.cols()));
  for (const int g : r.plan.grasp_schedule) EXPECT_EQ(g, 1);
  EXPECT_NEAR(Door(*d.contexts[2]->vkc, r.plan.waypoints.col(r.plan.waypoints.cols() - 1)), 0.6,
              1e-9);
  const auto rep = validate::ValidateTrajectory(*d.contexts[2]->validation, r.plan.waypoints,
                                                r.plan.dt, validate::ValidationOptions::Strict());
  EXPECT_TRUE(rep.valid) << rep.message;
}

// No grasp of the list plans segment B (φ_mid = 0.785 → 1.57: front_neg_y's
// goal IK fails, from_door_edge's IK at φ_mid too): a failure status, no
// transition tried, no trajectory, no schedule.
TEST(GraspSwitchTest, FailsWhenNoGraspCoversSegmentB) {
  const Dishwasher& d = Get();
  ASSERT_EQ(d.contexts.size(), 7u);
  const std::vector<const PlanningContext*> ctxs = {d.raw[2], d.raw[6]};
  GraspSwitchWorld world;
  world.object = d.object;
  world.X_WO = d.X_WO;
  GraspSwitchOptions so;
  so.try_single_grasp = false;
  so.split_fractions = {0.5};
  const PlanItem item = Item(*d.contexts[2]->vkc, 0.0, kGoal);
  ASSERT_OK_AND_ASSIGN(GraspSwitchResult r,
                       PlanWithGraspSwitch(ctxs, item, world, TestOptions(), so));
  EXPECT_NE(r.plan.status, PlanStatus::kSuccess);
  EXPECT_EQ(r.splits_tried, 1);
  EXPECT_EQ(r.transitions_tried, 0);
  EXPECT_TRUE(r.plan.grasp_schedule.empty());
  EXPECT_EQ(r.plan.waypoints.cols(), 0);
}

TEST(GraspSwitchTest, RejectsMalformedCalls) {
  const Dishwasher& d = Get();
  ASSERT_FALSE(d.raw.empty());
  GraspSwitchWorld world;
  world.object = d.object;
  const PlanItem item = Item(*d.contexts[0]->vkc, 0.0, kGoal);
  EXPECT_THAT(PlanWithGraspSwitch({}, item, world, TestOptions()).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  GraspSwitchOptions bad;
  bad.split_fractions = {1.0};
  EXPECT_THAT(PlanWithGraspSwitch(d.raw, item, world, TestOptions(), bad).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  EXPECT_THAT(PlanWithGraspSwitch(d.raw, PlanItem{}, world, TestOptions()).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  PlanItem short_state = item;
  short_state.start_state = Eigen::VectorXd::Zero(3);
  EXPECT_THAT(PlanWithGraspSwitch(d.raw, short_state, world, TestOptions()).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  GraspSwitchWorld no_object;
  EXPECT_THAT(PlanWithGraspSwitch(d.raw, item, no_object, TestOptions()).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
}

}  // namespace
}  // namespace automoma::tasks
