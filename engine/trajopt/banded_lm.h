#pragma once
// Bound-constrained nonlinear least squares with block-banded Gauss–Newton
// matrices, and the two solvers trajectory optimization chooses between
// (DESIGN.md §3 solver notes; measured in bench/RESULTS.md):
//
//   minimize F(z) = ½ ‖r(z)‖²   subject to  lo ≤ z ≤ hi,
//   z ∈ R^{N·n} in N blocks of n (one block per free waypoint),
//   JᵀJ block-banded with bandwidth B (BandedLeastSquares::bandwidth()).
//
// Levenberg–Marquardt (SolveBandedLm). Per iteration, with g = Jᵀr and
// H = JᵀJ at z:
//   1. active set A: DoFs with lo = hi, or at a bound with g pointing out
//      of the box (z_i ≤ lo_i and g_i > 0, or z_i ≥ hi_i and g_i < 0);
//   2. step: (H + λ D) δ = −g on the free DoFs, δ_A = 0, with Marquardt
//      scaling D = diag(max(H_ii, min_diagonal)), solved by the banded
//      Cholesky (banded_cholesky.h) in O(N·B²·n³) — no dense (N·n)² matrix;
//   3. projection: z' = Π_[lo,hi](z + δ), δ' = z' − z;
//   4. gain ratio ρ = (F(z) − F(z')) / (−gᵀδ' − ½ δ'ᵀHδ'); accept when
//      ρ > 0 and F decreases; Nielsen's damping update
//      (λ ← λ·max(1/3, 1 − (2ρ − 1)³), ν ← 2 on success; λ ← λν, ν ← 2ν on
//      failure). The trial point is evaluated WITH its Jacobian, so an
//      accepted step costs one evaluation (rejected ones waste the JᵀJ).
//   Stops: converged when an accepted step decreases F by less than
//   function_tolerance·F, when ‖δ'‖∞ ≤ step_tolerance·(1 + ‖z‖∞), or when the
//   projected gradient ‖g_free‖∞ ≤ gradient_tolerance; stalled when λ
//   exceeds max_damping; else max_iterations.
//
// Projected L-BFGS (SolveProjectedLbfgs), the reference method (cuRobo's
// trajopt): two-loop recursion with `memory` pairs on the free DoFs (same
// active set as above; memory cleared when the direction is not a descent
// direction), initial Hessian γI with γ = sᵀy/yᵀy, projected backtracking
// line search z(α) = Π(z + α d) with Armijo condition F(z(α)) ≤ F(z) +
// c₁·gᵀ(z(α) − z), α halved up to max_line_search times; pairs with
// sᵀy ≤ 1e-12·yᵀy are skipped. Same convergence tests.
//
// Both check `stop` once per iteration. Allocation happens only when a
// workspace grows (the first solve of a given size).

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <optional>
#include <string_view>

#include "engine/common/stop.h"
#include "engine/trajopt/banded_cholesky.h"

namespace automoma::trajopt {

/// The problem interface both solvers use.
class BandedLeastSquares {
 public:
  virtual ~BandedLeastSquares() = default;
  virtual int num_blocks() const = 0;  // N
  virtual int block_size() const = 0;  // n
  virtual int bandwidth() const = 0;   // B
  /// F(z) = ½‖r(z)‖² (z of size N·n). When gradient is not null it receives
  /// Jᵀr; when normal is not null it receives JᵀJ (already sized N, n, B;
  /// the callee overwrites every stored block).
  virtual double Evaluate(const double* z, double* gradient, BlockBandedMatrix* normal) = 0;
};

enum class SolveStatus {
  kConverged,
  kMaxIterations,
  kStalled,  // damping beyond its cap, or no line-search progress
  kCancelled,
  kTimedOut,
  kNumericalFailure,  // non-finite cost at the start
};
std::string_view SolveStatusName(SolveStatus status);

struct LmOptions {
  int max_iterations = 100;
  double initial_damping = 1e-3;  // λ₀ (relative: D carries the scale)
  double min_diagonal = 1e-6;     // floor of D_ii
  double max_damping = 1e10;
  double function_tolerance = 1e-6;  // relative decrease of F per accepted step
  double step_tolerance = 1e-10;
  double gradient_tolerance = 1e-10;
};

struct LbfgsOptions {
  int max_iterations = 100;
  int memory = 10;
  double armijo = 1e-4;  // c₁
  int max_line_search = 30;
  double function_tolerance = 1e-9;
  double step_tolerance = 1e-12;
  double gradient_tolerance = 1e-10;
};

struct SolveSummary {
  SolveStatus status = SolveStatus::kMaxIterations;
  int iterations = 0;
  int evaluations = 0;             // calls of Evaluate (with or without derivatives)
  int derivative_evaluations = 0;  // of which with gradient (and JᵀJ for LM)
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

/// Reusable buffers (one per thread).
struct BandedLmWorkspace {
  BlockBandedMatrix H, H_trial, A;
  Eigen::VectorXd g, g_trial, step, z_trial, Hstep;
  std::vector<unsigned char> held;
  void Resize(int num_blocks, int block_size, int bandwidth);
};

struct LbfgsWorkspace {
  Eigen::MatrixXd S, Y;  // dim × memory
  Eigen::VectorXd rho, alpha, g, g_trial, d, z_trial;
  std::vector<unsigned char> held;
  void Resize(int dim, int memory);
};

/// LM on `problem` from z (size N·n, projected into [lo, hi] first); z is
/// updated in place to the last accepted iterate.
SolveSummary SolveBandedLm(BandedLeastSquares& problem, double* z, const double* lo,
                           const double* hi, const LmOptions& options, const StopCondition& stop,
                           BandedLmWorkspace& ws);

/// Projected L-BFGS, same contract.
SolveSummary SolveProjectedLbfgs(BandedLeastSquares& problem, double* z, const double* lo,
                                 const double* hi, const LbfgsOptions& options,
                                 const StopCondition& stop, LbfgsWorkspace& ws);

}  // namespace automoma::trajopt
