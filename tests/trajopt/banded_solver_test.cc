// Banded Cholesky against Eigen's dense LLT on random SPD block-banded
// matrices, and the banded LM / projected L-BFGS solvers on a chained
// Rosenbrock-style problem with a known minimizer (no robot involved).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <atomic>
#include <cmath>
#include <random>

#include "engine/trajopt/banded_cholesky.h"
#include "engine/trajopt/banded_lm.h"

namespace automoma::trajopt {
namespace {

// A random SPD block-banded matrix: JᵀJ + εI with J having rows that touch
// B + 1 consecutive blocks (exactly the trajectory structure).
BlockBandedMatrix RandomBanded(int N, int n, int B, std::mt19937& rng, double eps = 1e-3) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(0, N * n);
  for (int f = 0; f + B < N + B; ++f) {  // block rows starting at f, clipped at the end
    const int span_end = std::min(N, f + B + 1);
    Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(n + 1, N * n);
    for (int r = 0; r < n + 1; ++r) {
      for (int c = f * n; c < span_end * n; ++c) rows(r, c) = g(rng);
    }
    J.conservativeResize(J.rows() + rows.rows(), Eigen::NoChange);
    J.bottomRows(rows.rows()) = rows;
  }
  const Eigen::MatrixXd A = J.transpose() * J + eps * Eigen::MatrixXd::Identity(N * n, N * n);
  BlockBandedMatrix M(N, n, B);
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k <= B && k <= i; ++k) M.Block(i, k) = A.block(i * n, (i - k) * n, n, n);
  }
  // Sanity: nothing outside the band.
  EXPECT_LT((M.ToDense() - A).cwiseAbs().maxCoeff(), 1e-12);
  return M;
}

struct Shape {
  int N, n, B;
};

class BandedCholeskyTest : public ::testing::TestWithParam<Shape> {};

TEST_P(BandedCholeskyTest, MatchesDenseLltFactorAndSolve) {
  const Shape s = GetParam();
  std::mt19937 rng(17 + s.N * 31 + s.n * 7 + s.B);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    BlockBandedMatrix M = RandomBanded(s.N, s.n, s.B, rng);
    const Eigen::MatrixXd A = M.ToDense();
    Eigen::VectorXd b(s.N * s.n);
    for (int i = 0; i < b.size(); ++i) b[i] = g(rng);
    // Multiply agrees with the dense product.
    Eigen::VectorXd y(b.size());
    M.Multiply(b.data(), y.data());
    EXPECT_LT((y - A * b).norm(), 1e-10 * (1.0 + (A * b).norm()));

    const Eigen::LLT<Eigen::MatrixXd> llt(A);
    ASSERT_EQ(llt.info(), Eigen::Success);
    ASSERT_TRUE(BandedCholeskyFactor(M));
    const Eigen::MatrixXd L_dense = llt.matrixL();
    const Eigen::MatrixXd L_banded = M.LowerToDense();
    EXPECT_LT((L_banded - L_dense).cwiseAbs().maxCoeff(),
              1e-9 * (1.0 + L_dense.cwiseAbs().maxCoeff()));
    Eigen::VectorXd x = b;
    BandedCholeskySolve(M, x.data());
    const Eigen::VectorXd x_dense = llt.solve(b);
    EXPECT_LT((x - x_dense).norm(), 1e-9 * (1.0 + x_dense.norm()));
    EXPECT_LT((A * x - b).norm(), 1e-9 * (1.0 + b.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, BandedCholeskyTest,
                         ::testing::Values(Shape{1, 1, 2}, Shape{1, 5, 2}, Shape{2, 3, 2},
                                           Shape{7, 4, 2}, Shape{31, 11, 2}, Shape{10, 3, 1},
                                           Shape{9, 2, 3}, Shape{6, 1, 0}, Shape{12, 7, 2}));

TEST(BandedCholesky, RejectsIndefiniteMatrices) {
  std::mt19937 rng(5);
  BlockBandedMatrix M = RandomBanded(6, 3, 2, rng);
  // Make the matrix indefinite: a large negative entry on one diagonal.
  M.Block(4, 0)(1, 1) = -10.0;
  EXPECT_FALSE(BandedCholeskyFactor(M));
  BlockBandedMatrix Z(3, 2, 2);  // zero matrix: singular
  EXPECT_FALSE(BandedCholeskyFactor(Z));
}

TEST(BandedCholesky, HoldVariableSolvesTheReducedSystem) {
  std::mt19937 rng(8);
  BlockBandedMatrix M = RandomBanded(5, 3, 2, rng);
  const Eigen::MatrixXd A = M.ToDense();
  const int held = 7;  // block 2, row 1
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(15, -1.0, 2.0);
  b[held] = 0.0;
  M.HoldVariable(held);
  ASSERT_TRUE(BandedCholeskyFactor(M));
  Eigen::VectorXd x = b;
  BandedCholeskySolve(M, x.data());
  EXPECT_EQ(x[held], 0.0);
  // Reference: drop row/column `held` from A.
  std::vector<int> keep;
  for (int i = 0; i < 15; ++i) {
    if (i != held) keep.push_back(i);
  }
  Eigen::MatrixXd Ar(14, 14);
  Eigen::VectorXd br(14);
  for (int r = 0; r < 14; ++r) {
    br[r] = b[keep[r]];
    for (int c = 0; c < 14; ++c) Ar(r, c) = A(keep[r], keep[c]);
  }
  const Eigen::VectorXd xr = Ar.llt().solve(br);
  for (int r = 0; r < 14; ++r) EXPECT_NEAR(x[keep[r]], xr[r], 1e-10);
}

// ---- Chained Rosenbrock-style problem: blocks z_b ∈ R², residuals
//   10 (z_b1 − z_b0²),  1 − z_b0                     (Rosenbrock in each block)
//   2 (z_{b+1,0} − z_b0),  (z_b0 z_{b+2,1} − z_{b+1,1})  (coupling over 2 and 3 blocks)
// so JᵀJ has bandwidth 2; F = 0 exactly at z = 1, its minimizer.
class ChainedRosenbrock final : public BandedLeastSquares {
 public:
  explicit ChainedRosenbrock(int N) : N_(N) {}
  int num_blocks() const override { return N_; }
  int block_size() const override { return 2; }
  int bandwidth() const override { return 2; }
  double Evaluate(const double* z, double* gradient, BlockBandedMatrix* normal) override {
    ++evaluations;
    const int dim = 2 * N_;
    if (gradient != nullptr) std::fill(gradient, gradient + dim, 0.0);
    if (normal != nullptr) normal->SetZero();
    double F = 0.0;
    // One residual with its sparse gradient (indices, partials).
    auto add = [&](double r, std::initializer_list<std::pair<int, double>> jac) {
      F += 0.5 * r * r;
      for (const auto& [i, ji] : jac) {
        if (gradient != nullptr) gradient[i] += ji * r;
        if (normal == nullptr) continue;
        for (const auto& [j, jj] : jac) {
          if (i < j) continue;
          const int bi = i / 2, bj = j / 2;
          normal->Block(bi, bi - bj)(i % 2, j % 2) += ji * jj;
          if (bi == bj && i != j) normal->Block(bi, 0)(j % 2, i % 2) += ji * jj;
        }
      }
    };
    for (int b = 0; b < N_; ++b) {
      const int a0 = 2 * b, a1 = 2 * b + 1;
      add(10.0 * (z[a1] - z[a0] * z[a0]), {{a1, 10.0}, {a0, -20.0 * z[a0]}});
      add(1.0 - z[a0], {{a0, -1.0}});
      if (b + 1 < N_) {
        const int c0 = 2 * (b + 1), c1 = c0 + 1;
        add(2.0 * (z[c0] - z[a0]), {{c0, 2.0}, {a0, -2.0}});
        if (b + 2 < N_) {
          const int d1 = 2 * (b + 2) + 1;
          add(z[a0] * z[d1] - z[c1], {{d1, z[a0]}, {c1, -1.0}, {a0, z[d1]}});
        }
      }
    }
    return F;
  }
  int evaluations = 0;

 private:
  int N_;
};

Eigen::VectorXd RosenbrockStart(int N) {
  Eigen::VectorXd z(2 * N);
  for (int i = 0; i < 2 * N; ++i) z[i] = (i % 2 == 0) ? -1.2 : 1.0;  // the classic start
  return z;
}

TEST(BandedLm, SolvesChainedRosenbrockToTheKnownMinimum) {
  for (int N : {1, 2, 5, 20}) {
    SCOPED_TRACE(N);
    ChainedRosenbrock problem(N);
    Eigen::VectorXd z = RosenbrockStart(N);
    const Eigen::VectorXd lo = Eigen::VectorXd::Constant(2 * N, -1e9), hi = -lo;
    LmOptions options;
    options.max_iterations = 200;
    options.function_tolerance = 0.0;  // run to the gradient/step tests
    BandedLmWorkspace ws;
    const SolveSummary s = SolveBandedLm(problem, z.data(), lo.data(), hi.data(), options, {}, ws);
    EXPECT_EQ(s.status, SolveStatus::kConverged) << SolveStatusName(s.status);
    EXPECT_LT((z - Eigen::VectorXd::Ones(2 * N)).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(s.final_cost, 1e-18);
    EXPECT_LT(s.iterations, 100);
  }
}

TEST(ProjectedLbfgs, SolvesChainedRosenbrockToTheKnownMinimum) {
  for (int N : {1, 5, 20}) {
    SCOPED_TRACE(N);
    ChainedRosenbrock problem(N);
    Eigen::VectorXd z = RosenbrockStart(N);
    const Eigen::VectorXd lo = Eigen::VectorXd::Constant(2 * N, -1e9), hi = -lo;
    LbfgsOptions options;
    options.max_iterations = 5000;
    options.function_tolerance = 0.0;
    LbfgsWorkspace ws;
    const SolveSummary s =
        SolveProjectedLbfgs(problem, z.data(), lo.data(), hi.data(), options, {}, ws);
    EXPECT_NE(s.status, SolveStatus::kMaxIterations);
    EXPECT_LT((z - Eigen::VectorXd::Ones(2 * N)).cwiseAbs().maxCoeff(), 1e-5);
  }
}

// With bounds that exclude z = 1, both solvers must end at a KKT point: every
// free coordinate has zero gradient, every coordinate at a bound has its
// gradient pointing out of the box.
void ExpectKkt(ChainedRosenbrock& problem, const Eigen::VectorXd& z, const Eigen::VectorXd& lo,
               const Eigen::VectorXd& hi, double tol) {
  Eigen::VectorXd g(z.size());
  problem.Evaluate(z.data(), g.data(), nullptr);
  for (int i = 0; i < z.size(); ++i) {
    EXPECT_GE(z[i], lo[i]);
    EXPECT_LE(z[i], hi[i]);
    if (z[i] <= lo[i]) {
      EXPECT_GE(g[i], -tol) << i;
    } else if (z[i] >= hi[i]) {
      EXPECT_LE(g[i], tol) << i;
    } else {
      EXPECT_NEAR(g[i], 0.0, tol) << i;
    }
  }
}

TEST(BandedSolvers, RespectBoundsAndReachTheSameKktPoint) {
  const int N = 6;
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(2 * N, -2.0),
                  hi = Eigen::VectorXd::Constant(2 * N, 2.0);
  hi[4] = 0.5;  // z_{2,0} ≤ 0.5
  lo[9] = 1.2;  // z_{4,1} ≥ 1.2
  ChainedRosenbrock p1(N), p2(N);
  Eigen::VectorXd z_lm = RosenbrockStart(N), z_lb = RosenbrockStart(N);
  LmOptions lm;
  lm.max_iterations = 500;
  lm.function_tolerance = 0.0;
  BandedLmWorkspace wl;
  const SolveSummary s1 = SolveBandedLm(p1, z_lm.data(), lo.data(), hi.data(), lm, {}, wl);
  EXPECT_EQ(s1.status, SolveStatus::kConverged) << SolveStatusName(s1.status);
  ExpectKkt(p1, z_lm, lo, hi, 1e-6);
  // The unconstrained minimizer z = 1 is excluded: F > 0 and some bound is active.
  EXPECT_GT(s1.final_cost, 1e-3);
  int active = 0;
  for (int i = 0; i < 2 * N; ++i) active += (z_lm[i] == lo[i] || z_lm[i] == hi[i]);
  EXPECT_GE(active, 1);
  LbfgsOptions lb;
  lb.max_iterations = 20000;
  lb.function_tolerance = 0.0;
  LbfgsWorkspace wb;
  SolveProjectedLbfgs(p2, z_lb.data(), lo.data(), hi.data(), lb, {}, wb);
  ExpectKkt(p2, z_lb, lo, hi, 1e-4);
  EXPECT_LT((z_lm - z_lb).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(BandedSolvers, StopWhenCancelledOrPastTheDeadline) {
  ChainedRosenbrock problem(10);
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(20, -1e9), hi = -lo;
  std::atomic<bool> cancel{true};
  StopCondition stop;
  stop.flag = &cancel;
  Eigen::VectorXd z = RosenbrockStart(10);
  BandedLmWorkspace wl;
  SolveSummary s = SolveBandedLm(problem, z.data(), lo.data(), hi.data(), LmOptions{}, stop, wl);
  EXPECT_EQ(s.status, SolveStatus::kCancelled);
  EXPECT_EQ(s.iterations, 0);
  LbfgsWorkspace wb;
  s = SolveProjectedLbfgs(problem, z.data(), lo.data(), hi.data(), LbfgsOptions{}, stop, wb);
  EXPECT_EQ(s.status, SolveStatus::kCancelled);
  StopCondition late;
  late.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  s = SolveBandedLm(problem, z.data(), lo.data(), hi.data(), LmOptions{}, late, wl);
  EXPECT_EQ(s.status, SolveStatus::kTimedOut);
}

}  // namespace
}  // namespace automoma::trajopt
