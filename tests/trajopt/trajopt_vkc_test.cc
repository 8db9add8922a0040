// Trajectory optimization on the project's summit_franka with its
// articulated objects. Every check of the result is independent of the
// optimizer: the ORIGINAL object's links are recomputed by FK through the
// VKC's object links (ObjectLinkPose) and compared with the world placement
// and with an independent tree walk of the original object at φ_T
// (TreeFk, tests/vkc/vkc_test_util.h); limits are re-checked on the waypoints
// and, after time scaling, on finite differences of the resampled samples.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>

#include "engine/trajopt/trajopt.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/trajopt/trajopt_test_util.h"
#include "tests/vkc/vkc_test_util.h"

namespace automoma::trajopt {
namespace {

using ::automoma::testing::MakeScenario;
using ::automoma::testing::Scenario;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

const Scenario& Door() {
  static const Scenario* s = [] {
    auto r = MakeScenario(AUTOMOMA_SOURCE_DIR, "wall_cabinet", "front_center", 0.0, 1.0);
    EXPECT_TRUE(r.ok()) << r.status();
    return r.ok() ? new Scenario(*std::move(r)) : nullptr;
  }();
  return *s;
}

const Scenario& Drawer() {
  static const Scenario* s = [] {
    auto r = MakeScenario(AUTOMOMA_SOURCE_DIR, "base_cabinet_drawer", "front_center", 0.0, 0.3);
    EXPECT_TRUE(r.ok()) << r.status();
    return r.ok() ? new Scenario(*std::move(r)) : nullptr;
  }();
  return *s;
}

TrajoptOptions OptionsFor(const Scenario& s) {
  TrajoptOptions o;
  auto v = MakeVkcDofVectors(*s.vkc, s.robot);
  EXPECT_TRUE(v.ok()) << v.status();
  if (v.ok()) SetDofVectors(*v, o);
  return o;
}

double RotationAngle(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return Eigen::AngleAxisd(A.linear().transpose() * B.linear()).angle();
}

// The independent checks of the header comment.
void CheckTrajectory(const Scenario& s, const TrajoptOptions& o, const TrajoptResult& r,
                     double pos_tol, double rot_tol) {
  const Vkc& vkc = *s.vkc;
  ASSERT_EQ(r.outcome, TrajoptOutcome::kSuccess) << r.message;
  ASSERT_EQ(r.waypoints.rows(), vkc.num_dofs());
  ASSERT_EQ(r.waypoints.cols(), o.num_waypoints);
  const int T = o.num_waypoints;
  Data data(vkc.model);
  const int body = vkc.ObjectLinkIndex(s.object.fixed_link);
  ASSERT_GE(body, 0);
  double worst_p = 0.0, worst_r = 0.0;
  for (int t = 0; t < T; ++t) {
    const Eigen::VectorXd x = r.waypoints.col(t);
    ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
    const Eigen::Isometry3d X = ObjectLinkPose(vkc, data, body);
    worst_p = std::max(worst_p, (X.translation() - s.X_WO.translation()).norm());
    worst_r = std::max(worst_r, RotationAngle(X, s.X_WO));
    for (int i = 0; i < vkc.num_dofs(); ++i) {
      EXPECT_GE(x[i], vkc.model.lower[i]) << "waypoint " << t << " DoF " << vkc.model.dof_names[i];
      EXPECT_LE(x[i], vkc.model.upper[i]) << "waypoint " << t << " DoF " << vkc.model.dof_names[i];
    }
  }
  EXPECT_LT(worst_p, pos_tol);
  EXPECT_LT(worst_r, rot_tol);
  // Ends: the start as given, the object at φ_T — every original link where
  // an independent walk of the original object puts it.
  EXPECT_EQ(r.waypoints.col(0), s.start);
  ForwardKinematics(vkc.model, data, r.waypoints.col(T - 1), vkc.X_W_robot_root);
  std::map<std::string, double> values = s.object.default_joint_values;
  values[s.task_joint] = s.phi_goal;
  const auto X_ref = testing::TreeFk(s.object.tree, s.X_WO, values);
  for (const LinkDescription& link : s.object.tree.links) {
    const Eigen::Isometry3d X = ObjectLinkPose(vkc, data, vkc.ObjectLinkIndex(link.name));
    EXPECT_LT((X.translation() - X_ref.at(link.name).translation()).norm(), pos_tol) << link.name;
    EXPECT_LT(RotationAngle(X, X_ref.at(link.name)), rot_tol) << link.name;
  }
  // Time scaling: finite differences of the samples within the robot's limits.
  ASSERT_TRUE(r.timed.has_value());
  const TimedTrajectory& tt = *r.timed;
  ASSERT_GT(tt.samples.cols(), 2);
  EXPECT_LT((tt.samples.col(0) - r.waypoints.col(0)).norm(), 1e-12);
  EXPECT_LT((tt.samples.col(tt.samples.cols() - 1) - r.waypoints.col(T - 1)).norm(), 1e-12);
  auto v = MakeVkcDofVectors(vkc, s.robot);
  ASSERT_TRUE(v.ok());
  const double h = tt.sample_dt;
  for (int k = 0; k + 1 < tt.samples.cols(); ++k) {
    for (int i = 0; i < vkc.num_dofs(); ++i) {
      const double vel = (tt.samples(i, k + 1) - tt.samples(i, k)) / h;
      EXPECT_LE(std::abs(vel), v->velocity_limits[i] * (1 + 1e-9))
          << "sample " << k << " DoF " << i;
      if (k >= 1) {
        const double acc =
            (tt.samples(i, k + 1) - 2 * tt.samples(i, k) + tt.samples(i, k - 1)) / (h * h);
        EXPECT_LE(std::abs(acc), v->acceleration_limits[i] * (1 + 1e-9))
            << "sample " << k << " DoF " << i;
      }
    }
  }
}

void PrintResult(const char* label, const TrajoptResult& r) {
  std::cout << "[ info ] " << label << ": " << TrajoptOutcomeName(r.outcome) << " seed "
            << r.best_seed << " iters " << r.iterations << " (total " << r.total_iterations
            << ", evals " << r.evaluations << ") cost " << r.evaluation.cost << " chain "
            << r.evaluation.max_chain_position_error << " m / "
            << r.evaluation.max_chain_rotation_error << " rad, " << r.solve_time_s * 1e3 << " ms";
  if (r.timed) std::cout << ", duration " << r.timed->duration << " s";
  std::cout << " " << r.message << "\n";
  for (const TermReport& t : r.evaluation.terms)
    std::cout << "         " << t.name << " cost " << t.cost << " viol " << t.violation << "\n";
}

TEST(TrajoptVkc, WallCabinetDoorOpensToOneRadianWithTheChainClosed) {
  const Scenario& s = Door();
  TrajoptOptions o = OptionsFor(s);
  const std::vector<TrajoptProblem> problems = {TrajoptProblem::ToConfiguration(s.start, s.goal)};
  ASSERT_OK_AND_ASSIGN(const std::vector<TrajoptResult> results,
                       OptimizeTrajectories(*s.vkc, problems, o));
  PrintResult("door, fixed goal, LM", results[0]);
  CheckTrajectory(s, o, results[0], 1e-3, 0.01);
}

TEST(TrajoptVkc, WallCabinetDoorTaskGoal) {
  const Scenario& s = Door();
  TrajoptOptions o = OptionsFor(s);
  ASSERT_OK_AND_ASSIGN(const Eigen::VectorXd q_O, ObjectValuesToVkc(*s.vkc, {{s.task_joint, 1.0}}));
  const std::vector<TrajoptProblem> problems = {
      TrajoptProblem::ToObjectJoints(s.start, q_O, s.goal),
      TrajoptProblem::ToObjectJoints(s.start, q_O)};
  ASSERT_OK_AND_ASSIGN(const std::vector<TrajoptResult> results,
                       OptimizeTrajectories(*s.vkc, problems, o));
  PrintResult("door, task goal with guess, LM", results[0]);
  PrintResult("door, task goal without guess, LM", results[1]);
  CheckTrajectory(s, o, results[0], 1e-3, 0.01);
  CheckTrajectory(s, o, results[1], 1e-3, 0.01);
}

TEST(TrajoptVkc, DoorWithLbfgs) {
  const Scenario& s = Door();
  TrajoptOptions o = OptionsFor(s);
  o.solver = TrajoptSolver::kLbfgs;
  const std::vector<TrajoptProblem> problems = {TrajoptProblem::ToConfiguration(s.start, s.goal)};
  ASSERT_OK_AND_ASSIGN(const std::vector<TrajoptResult> results,
                       OptimizeTrajectories(*s.vkc, problems, o));
  PrintResult("door, fixed goal, L-BFGS", results[0]);
}

TEST(TrajoptVkc, DrawerPullsThirtyCentimetres) {
  const Scenario& s = Drawer();
  TrajoptOptions o = OptionsFor(s);
  const std::vector<TrajoptProblem> problems = {TrajoptProblem::ToConfiguration(s.start, s.goal)};
  ASSERT_OK_AND_ASSIGN(const std::vector<TrajoptResult> results,
                       OptimizeTrajectories(*s.vkc, problems, o));
  PrintResult("drawer, fixed goal, LM", results[0]);
  CheckTrajectory(s, o, results[0], 1e-3, 0.01);
}

}  // namespace
}  // namespace automoma::trajopt
