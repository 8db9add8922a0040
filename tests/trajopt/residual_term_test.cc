// Every residual term's Jacobian against central finite differences of its
// own residual (FK recomputed at each perturbed state), on the
// summit_franka + wall-cabinet VKC at random states; relative error < 1e-6.
// Plus the assembled trajectory problem: Jᵀr and JᵀJ (banded) against
// finite differences of F and the dense JᵀJ of stacked block Jacobians.

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "engine/trajopt/residual_term.h"
#include "engine/trajopt/trajectory_problem_internal.h"
#include "tests/trajopt/trajopt_test_util.h"

namespace automoma::trajopt {
namespace {

using ::automoma::testing::MakeScenario;
using ::automoma::testing::Scenario;

const Scenario& Door() {
  static const Scenario* s = [] {
    auto r = MakeScenario(AUTOMOMA_SOURCE_DIR, "wall_cabinet", "front_center", 0.0, 0.6);
    EXPECT_TRUE(r.ok()) << r.status();
    return r.ok() ? new Scenario(*std::move(r)) : nullptr;
  }();
  return *s;
}

// Evaluates `term` on the block starting at f of trajectory X (n × T).
struct BlockEval {
  int rows = 0;
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  double violation = 0.0;
};

BlockEval EvalBlock(const Vkc& vkc, const ResidualTerm& term, const Eigen::MatrixXd& X, double dt,
                    int f, bool jacobian) {
  const int span = term.span();
  std::vector<ChainWorkspace> kin;
  for (int k = 0; k < span; ++k) kin.emplace_back(vkc);
  BlockInput in;
  in.vkc = &vkc;
  in.num_waypoints = static_cast<int>(X.cols());
  in.dt = dt;
  in.first = f;
  in.span = span;
  for (int k = 0; k < span; ++k) {
    in.x[k] = X.data() + (f + k) * X.rows();
    ForwardKinematics(vkc.model, kin[k].data, X.col(f + k), vkc.X_W_robot_root);
    in.kinematics[k] = &kin[k];
  }
  auto scratch = term.MakeScratch(vkc);
  BlockEval e;
  const int max_rows = term.max_rows(vkc);
  e.r.setZero(max_rows);
  Eigen::MatrixXd J =
      Eigen::MatrixXd::Constant(max_rows, span * vkc.num_dofs(), 1e300);  // garbage in
  e.violation = -1e300;
  e.rows = term.Evaluate(in, scratch.get(), e.r, jacobian ? &J : nullptr, &e.violation);
  e.r.conservativeResize(e.rows);
  if (jacobian) e.J = J.topRows(e.rows);
  return e;
}

// Checks the Jacobian of block f against central differences.
void CheckJacobian(const Vkc& vkc, const ResidualTerm& term, const Eigen::MatrixXd& X, double dt,
                   int f) {
  SCOPED_TRACE(std::string(term.name()) + " block " + std::to_string(f));
  const BlockEval e = EvalBlock(vkc, term, X, dt, f, true);
  ASSERT_GT(e.rows, 0) << "term inactive: the check would be vacuous";
  const int n = vkc.num_dofs();
  Eigen::MatrixXd J_fd(e.rows, term.span() * n);
  const double h = 1e-6;
  for (int k = 0; k < term.span(); ++k) {
    for (int i = 0; i < n; ++i) {
      Eigen::MatrixXd Xp = X, Xm = X;
      Xp(i, f + k) += h;
      Xm(i, f + k) -= h;
      const BlockEval ep = EvalBlock(vkc, term, Xp, dt, f, false);
      const BlockEval em = EvalBlock(vkc, term, Xm, dt, f, false);
      ASSERT_EQ(ep.rows, e.rows) << "active set changed under the perturbation";
      ASSERT_EQ(em.rows, e.rows);
      J_fd.col(k * n + i) = (ep.r - em.r) / (2 * h);
    }
  }
  const double scale = std::max(1.0, J_fd.cwiseAbs().maxCoeff());
  EXPECT_LT((e.J - J_fd).cwiseAbs().maxCoeff() / scale, 1e-6) << "analytic\n"
                                                              << e.J << "\nfd\n"
                                                              << J_fd;
}

// A random trajectory near the door's start-goal line.
Eigen::MatrixXd RandomTrajectory(const Scenario& s, int T, std::mt19937& rng, double noise) {
  std::normal_distribution<double> g(0.0, noise);
  Eigen::MatrixXd X(s.start.size(), T);
  for (int t = 0; t < T; ++t) {
    X.col(t) = s.start + (static_cast<double>(t) / (T - 1)) * (s.goal - s.start);
    for (int i = 0; i < X.rows(); ++i) X(i, t) += g(rng);
  }
  return X;
}

TEST(ResidualTermJacobians, MatchCentralDifferences) {
  const Scenario& s = Door();
  const Vkc& vkc = *s.vkc;
  const int n = vkc.num_dofs(), T = 8;
  const double dt = 0.15;
  std::mt19937 rng(3);
  // Tiny limits so the hinge rows are active; random weights.
  Eigen::VectorXd w = Eigen::VectorXd::Random(n).cwiseAbs() + Eigen::VectorXd::Constant(n, 0.5);
  const Eigen::VectorXd tiny = Eigen::VectorXd::Constant(n, 1e-3);
  // The obstacle sits near the TCP of waypoint 3 so that it is active.
  const Eigen::MatrixXd X = RandomTrajectory(s, T, rng, 0.05);
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, X.col(3), vkc.X_W_robot_root);
  const Eigen::Vector3d p_LQ(0.01, 0.02, 0.03);
  const Eigen::Vector3d c =
      data.X_WL[vkc.end_effector_link] * p_LQ + Eigen::Vector3d(0.05, -0.02, 0.03);

  std::vector<std::unique_ptr<ResidualTerm>> terms;
  terms.push_back(std::make_unique<VelocitySmoothnessTerm>(w, 0.7));
  terms.push_back(std::make_unique<AccelerationSmoothnessTerm>(w, 1.3));
  terms.push_back(std::make_unique<RestAtEndsTerm>(w, 2.0));
  terms.push_back(std::make_unique<ChainClosureTerm>(300.0, 0.2));
  terms.push_back(std::make_unique<VelocityLimitTerm>(tiny, 5.0, 0.9, 0.0));
  terms.push_back(std::make_unique<AccelerationLimitTerm>(tiny, 5.0, 0.9, 0.0));
  terms.push_back(std::make_unique<DofGoalTerm>(std::vector<int>{0, 4, n - 1},
                                                Eigen::Vector3d(0.1, 0.2, 0.3), 7.0, 1e-3));
  terms.push_back(
      std::make_unique<PointObstacleTerm>(vkc.end_effector_link, p_LQ, c, 0.1, 0.02, 50.0));
  for (const auto& term : terms) {
    for (int f = 0; f + term->span() <= T; ++f) {
      if (!term->Applies(f, T)) continue;
      if (term->name() == "point_obstacle" && f != 3) continue;
      CheckJacobian(vkc, *term, X, dt, f);
    }
  }
}

TEST(ResidualTerms, ValuesAndViolationsAreTheDocumentedOnes) {
  const Scenario& s = Door();
  const Vkc& vkc = *s.vkc;
  const int n = vkc.num_dofs();
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, 4);
  for (int t = 0; t < 4; ++t) X.col(t) = s.start;
  X(0, 1) += 0.03;  // base_x moves at waypoint 1 only
  const double dt = 0.1;
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(n, 2.0);
  // Velocity: r = √c w (x1 − x0)/dt = √4 · 2 · 0.3 = 1.2 on base_x.
  BlockEval e = EvalBlock(vkc, VelocitySmoothnessTerm(w, 4.0), X, dt, 0, false);
  EXPECT_NEAR(e.r[0], 1.2, 1e-12);
  EXPECT_NEAR(e.r.tail(n - 1).norm(), 0.0, 1e-15);
  // Acceleration at t = 1: √c w (x2 − 2x1 + x0)/dt = 2 · (−0.06)/0.1 = −1.2.
  e = EvalBlock(vkc, AccelerationSmoothnessTerm(w, 1.0), X, dt, 0, false);
  EXPECT_NEAR(e.r[0], -1.2, 1e-12);
  // Velocity limit: |ẋ| = 0.3 against v_max = 0.2 with margin 0.5: r = W (0.3 − 0.1), violation 0.3/0.2 − 1.
  Eigen::VectorXd vmax = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  vmax[0] = 0.2;
  e = EvalBlock(vkc, VelocityLimitTerm(vmax, 10.0, 0.5, 0.0), X, dt, 0, false);
  ASSERT_EQ(e.rows, 1);
  EXPECT_NEAR(e.r[0], 10.0 * 0.2, 1e-12);
  EXPECT_NEAR(e.violation, 0.5, 1e-12);
  e = EvalBlock(vkc, VelocityLimitTerm(vmax, 10.0, 0.5, 0.0), X, dt, 2,
                false);  // no motion: inactive
  EXPECT_EQ(e.rows, 0);
  EXPECT_NEAR(e.violation, -1.0, 1e-12);
  // Chain: the start closes it.
  e = EvalBlock(vkc, ChainClosureTerm(1e3, 0.1), X, dt, 0, false);
  ASSERT_EQ(e.rows, 6);
  EXPECT_LT(e.r.norm(), 1e-6);
  // Point obstacle: violation = radius − distance.
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, X.col(0), vkc.X_W_robot_root);
  const Eigen::Vector3d p = data.X_WL[vkc.end_effector_link].translation();
  e = EvalBlock(vkc,
                PointObstacleTerm(vkc.end_effector_link, Eigen::Vector3d::Zero(),
                                  p + Eigen::Vector3d(0.3, 0, 0), 0.25, 0.1, 2.0),
                X, dt, 0, false);
  ASSERT_EQ(e.rows, 1);
  EXPECT_NEAR(e.violation, -0.05, 1e-12);
  EXPECT_NEAR(e.r[0], 2.0 * 0.05, 1e-12);
}

// The assembled problem: gradient vs finite differences of F, banded JᵀJ vs
// the dense product of the stacked Jacobian (built from the gradient's FD
// columns of each residual would be circular; instead JᵀJ is checked as the
// Jacobian of the gradient for a problem whose residuals are LINEAR in X,
// and the gradient for the full nonlinear one).
TEST(TrajectoryProblem, GradientAndNormalEquationsMatchFiniteDifferences) {
  const Scenario& s = Door();
  const Vkc& vkc = *s.vkc;
  const int n = vkc.num_dofs(), T = 6;
  std::mt19937 rng(9);
  const Eigen::MatrixXd X0 = RandomTrajectory(s, T, rng, 0.03);
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(n, 1.5);
  VelocitySmoothnessTerm vel(w, 1.0);
  AccelerationSmoothnessTerm acc(w, 0.5);
  RestAtEndsTerm rest(w, 0.5);
  ChainClosureTerm chain(100.0, 0.1);
  DofGoalTerm goal({n - 1}, Eigen::VectorXd::Constant(1, 0.5), 3.0, 1e-3);

  for (bool linear_only : {false, true}) {
    SCOPED_TRACE(linear_only ? "linear terms" : "all terms");
    std::vector<const ResidualTerm*> terms = {&vel, &acc, &rest, &goal};
    if (!linear_only) terms.push_back(&chain);
    internal::TrajectoryProblem problem;
    const int num_free = T - 1;  // start fixed
    problem.Setup(vkc, T, 0.15, terms, 1, num_free);
    problem.X = X0;
    const int dim = num_free * n;
    Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(X0.data() + n, dim);
    Eigen::VectorXd g(dim);
    BlockBandedMatrix H(num_free, n, 2);
    problem.Evaluate(z.data(), g.data(), &H);
    Eigen::VectorXd g_fd(dim);
    Eigen::MatrixXd H_fd(dim, dim);
    const double h = 1e-6;
    for (int i = 0; i < dim; ++i) {
      Eigen::VectorXd zp = z, zm = z;
      zp[i] += h;
      zm[i] -= h;
      Eigen::VectorXd gp(dim), gm(dim);
      const double Fp = problem.Evaluate(zp.data(), gp.data(), nullptr);
      const double Fm = problem.Evaluate(zm.data(), gm.data(), nullptr);
      g_fd[i] = (Fp - Fm) / (2 * h);
      H_fd.col(i) = (gp - gm) / (2 * h);
    }
    const double gs = std::max(1.0, g_fd.cwiseAbs().maxCoeff());
    EXPECT_LT((g - g_fd).cwiseAbs().maxCoeff() / gs, 1e-6);
    if (linear_only) {  // F is quadratic: its Hessian is exactly JᵀJ
      const Eigen::MatrixXd Hd = H.ToDense();
      EXPECT_LT((Hd - H_fd).cwiseAbs().maxCoeff() / std::max(1.0, H_fd.cwiseAbs().maxCoeff()),
                1e-6);
    }
  }
}

}  // namespace
}  // namespace automoma::trajopt
