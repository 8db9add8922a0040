#pragma once
// Residual terms of trajectory optimization (DESIGN.md §3, eqs. 2–7): the
// objective is F(X) = ½ Σ_terms Σ_blocks ‖r_b(X)‖², and every block r_b
// touches at most three CONSECUTIVE waypoints, so the Gauss–Newton matrix
// JᵀJ is block-banded with bandwidth 2 (banded_cholesky.h).
//
// Notation. X = [x_0 … x_{T−1}] are VKC states (vkc.h: x = [q_B, q_M, q_O],
// n = vkc.num_dofs()), dt the waypoint spacing (s), w ∈ Rⁿ the per-DoF
// weights (RobotDescription::joint_weights, eq. 7). Finite differences:
//   ẋ_t = (x_{t+1} − x_t) / dt                         t = 0 .. T−2
//   ẍ_t = (x_{t+1} − 2 x_t + x_{t−1}) / dt²             t = 1 .. T−2
// A term with span s has one block per first waypoint f ∈ [0, T − s] for
// which Applies(f, T) holds; block f touches x_f .. x_{f+s−1}.
//
// Writing a term (collision, task goals, ...). A term is immutable and
// shared across threads (const methods must be thread-safe); per-thread
// scratch comes from MakeScratch, created once per solve, before the
// iterations. Evaluate must not allocate. It receives the states AND their
// forward kinematics (kinematics[k]->data: X_WL of every VKC link, the VKC's
// robot root pose X_WR applied), computed once per trajectory evaluation by
// the solver, so a term never repeats FK; PointJacobian(vkc.model,
// in.data(k), ...) gives world Jacobians at those states, and
// ChainResidualAfterFk(vkc, *in.kinematics[k], ...) the chain residual.
// kinematics[k]->data is read-only; kinematics[k]->J is scratch that any
// term may overwrite. Only ACTIVE rows need be returned (a
// hinge that is zero contributes nothing): the block returns its row count
// m ≤ max_rows, residual rows 0..m−1, and, when asked, ∂r/∂x_{f+k} in
// columns [k·n, (k+1)·n) of jacobian rows 0..m−1.
//
// Success. Each block also reports a violation (the term's units, e.g.
// penetration in m); a trajectory passes a term when every block's violation
// is ≤ tolerance(). Pure costs keep tolerance() = +∞.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/kinematics/model.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"

namespace automoma::trajopt {

/// What one residual block sees.
struct BlockInput {
  const Vkc* vkc = nullptr;
  int num_waypoints = 0;                             // T
  double dt = 0.0;                                   // s
  int first = 0;                                     // f: waypoint index of x[0]
  int span = 0;                                      // waypoints touched (= the term's span())
  const double* x[3] = {nullptr, nullptr, nullptr};  // x_{f+k}, n entries each, k < span
  ChainWorkspace* kinematics[3] = {nullptr, nullptr, nullptr};  // FK at x_{f+k} (X_WR applied)
  const Data& data(int k) const { return kinematics[k]->data; }
  Eigen::Map<const Eigen::VectorXd> state(int k) const { return {x[k], vkc->num_dofs()}; }
};

/// Per-thread scratch of a term (FK Jacobian buffers, ...).
class TermScratch {
 public:
  virtual ~TermScratch() = default;
};

class ResidualTerm {
 public:
  virtual ~ResidualTerm() = default;

  /// For reports ("chain", "velocity", "world_collision", ...).
  virtual std::string_view name() const = 0;
  /// Consecutive waypoints per block: 1, 2 or 3.
  virtual int span() const = 0;
  /// Upper bound on the rows of one block.
  virtual int max_rows(const Vkc& vkc) const = 0;
  /// Whether block f exists (f ∈ [0, T − span]); default every f.
  virtual bool Applies(int /*first*/, int /*num_waypoints*/) const { return true; }
  /// True when the Jacobian is the same for every X (linear residuals, e.g.
  /// the smoothness terms): the solver then forms this term's JᵀJ once per
  /// solve and only recomputes r and Jᵀr.
  virtual bool constant_jacobian() const { return false; }
  /// Blocks pass when violation ≤ tolerance(); +∞ = a pure cost.
  virtual double tolerance() const { return std::numeric_limits<double>::infinity(); }
  /// Scratch for one thread; nullptr when none is needed.
  virtual std::unique_ptr<TermScratch> MakeScratch(const Vkc& /*vkc*/) const { return nullptr; }

  /// Evaluates block `in.first`: writes m ≤ max_rows rows to residual (size
  /// ≥ max_rows) and, when jacobian is not null, ∂r/∂x_{f+k} into
  /// jacobian->block(0, k·n, m, n) (jacobian is max_rows × span·n; entries
  /// outside the first m rows and the touched columns are ignored). Sets
  /// *violation (initialized to −∞ by the caller). Returns m. No allocation.
  virtual int Evaluate(const BlockInput& in, TermScratch* scratch,
                       Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                       double* violation) const = 0;
};

// ---------------------------------------------------------------------------
// Built-in terms. Each states its residual r, units and Jacobian.

/// Eq. (7), velocity part: r_t = √c · w ⊙ ẋ_t (rad/s-like), span 2,
/// ∂r/∂x_t = −√c·diag(w)/dt, ∂r/∂x_{t+1} = +√c·diag(w)/dt. Constant Jacobian.
class VelocitySmoothnessTerm final : public ResidualTerm {
 public:
  VelocitySmoothnessTerm(Eigen::VectorXd weights, double coefficient);
  std::string_view name() const override { return "velocity_smoothness"; }
  int span() const override { return 2; }
  int max_rows(const Vkc& vkc) const override { return vkc.num_dofs(); }
  bool constant_jacobian() const override { return true; }
  int Evaluate(const BlockInput& in, TermScratch* scratch, Eigen::Ref<Eigen::VectorXd> residual,
               Eigen::MatrixXd* jacobian, double* violation) const override;

 private:
  Eigen::VectorXd scaled_weights_;  // √c · w
};

/// Eq. (7), acceleration part: r_t = √c · w ⊙ (ẋ_t − ẋ_{t−1}) = √c · w ⊙
/// ẍ_t · dt (rad/s-like), span 3, blocks f = t − 1 = 0 .. T−3:
/// ∂r/∂(x_{t−1}, x_t, x_{t+1}) = √c·diag(w)/dt · (1, −2, 1). Constant Jacobian.
class AccelerationSmoothnessTerm final : public ResidualTerm {
 public:
  AccelerationSmoothnessTerm(Eigen::VectorXd weights, double coefficient);
  std::string_view name() const override { return "acceleration_smoothness"; }
  int span() const override { return 3; }
  int max_rows(const Vkc& vkc) const override { return vkc.num_dofs(); }
  bool constant_jacobian() const override { return true; }
  int Evaluate(const BlockInput& in, TermScratch* scratch, Eigen::Ref<Eigen::VectorXd> residual,
               Eigen::MatrixXd* jacobian, double* violation) const override;

 private:
  Eigen::VectorXd scaled_weights_;
};

/// Rest at both ends: the acceleration rows at t = 0 and t = T−1 with
/// ẋ_{−1} = ẋ_{T−1} = 0, i.e. r = √c · w ⊙ ẋ_0 and r = −√c · w ⊙ ẋ_{T−2}
/// (span 2, blocks f = 0 and f = T−2 only). Constant Jacobian.
class RestAtEndsTerm final : public ResidualTerm {
 public:
  RestAtEndsTerm(Eigen::VectorXd weights, double coefficient);
  std::string_view name() const override { return "rest_at_ends"; }
  int span() const override { return 2; }
  int max_rows(const Vkc& vkc) const override { return vkc.num_dofs(); }
  bool Applies(int first, int num_waypoints) const override {
    return first == 0 || first == num_waypoints - 2;
  }
  bool constant_jacobian() const override { return true; }
  int Evaluate(const BlockInput& in, TermScratch* scratch, Eigen::Ref<Eigen::VectorXd> residual,
               Eigen::MatrixXd* jacobian, double* violation) const override;

 private:
  Eigen::VectorXd scaled_weights_;
};

/// Eq. (2), chain closure as a weighted penalty, span 1:
///   r_t = W · S · h_chain(x_t),  S = diag(1, 1, 1, ρ, ρ, ρ) (kFixed) or
///   diag(1, ρ, ρ) (kPlanar), ρ = orientation_weight (m/rad),
/// so W is in 1/m and ‖r‖ = W · (position error ⊕ ρ · rotation error).
/// Jacobian W·S·∂h/∂x (chain_constraint.h, analytic). Uses the solver's FK;
/// no extra FK. Violation: −∞ (the solver checks closure exactly: d, θ).
class ChainClosureTerm final : public ResidualTerm {
 public:
  ChainClosureTerm(double weight, double orientation_weight);
  std::string_view name() const override { return "chain"; }
  int span() const override { return 1; }
  int max_rows(const Vkc& vkc) const override { return vkc.num_residuals(); }
  int Evaluate(const BlockInput& in, TermScratch* scratch, Eigen::Ref<Eigen::VectorXd> residual,
               Eigen::MatrixXd* jacobian, double* violation) const override;

 private:
  double weight_;
  double orientation_weight_;
};

/// Eq. (5) as a hinge penalty, span 2: for each DoF i with
/// |ẋ_t,i| > margin · v_max,i one row r = W · (|ẋ_t,i| − margin · v_max,i)
/// (rad/s), ∂r/∂x_{t+1,i} = −∂r/∂x_{t,i} = W · sign(ẋ_t,i)/dt. Violation:
/// max_i |ẋ_t,i| / v_max,i − 1 (≤ 0 within the limits). Infinite limits
/// are skipped.
class VelocityLimitTerm final : public ResidualTerm {
 public:
  VelocityLimitTerm(Eigen::VectorXd limits, double weight, double margin, double tolerance);
  std::string_view name() const override { return "velocity_limit"; }
  int span() const override { return 2; }
  int max_rows(const Vkc& vkc) const override { return vkc.num_dofs(); }
  double tolerance() const override { return tolerance_; }
  int Evaluate(const BlockInput& in, TermScratch* scratch, Eigen::Ref<Eigen::VectorXd> residual,
               Eigen::MatrixXd* jacobian, double* violation) const override;

 private:
  Eigen::VectorXd limits_;
  double weight_, margin_, tolerance_;
};

/// Eq. (6) as a hinge penalty on ẍ_t, span 3 (blocks f = t − 1): rows
/// r = W · (|ẍ_t,i| − margin · a_max,i) (rad/s²) where active; Jacobian
/// W · sign(ẍ_t,i) · (1, −2, 1)/dt². Violation max_i |ẍ_t,i|/a_max,i − 1.
class AccelerationLimitTerm final : public ResidualTerm {
 public:
  AccelerationLimitTerm(Eigen::VectorXd limits, double weight, double margin, double tolerance);
  std::string_view name() const override { return "acceleration_limit"; }
  int span() const override { return 3; }
  int max_rows(const Vkc& vkc) const override { return vkc.num_dofs(); }
  double tolerance() const override { return tolerance_; }
  int Evaluate(const BlockInput& in, TermScratch* scratch, Eigen::Ref<Eigen::VectorXd> residual,
               Eigen::MatrixXd* jacobian, double* violation) const override;

 private:
  Eigen::VectorXd limits_;
  double weight_, margin_, tolerance_;
};

/// Soft goal on selected DoFs at the last waypoint (eq. 3 as a cost, e.g.
/// the object joint at φ_T when it is not imposed as a bound), span 1,
/// block f = T−1 only: r = W · (x_{T−1,i} − g_i) for each listed DoF i,
/// Jacobian W·e_iᵀ. Violation max_i |x_{T−1,i} − g_i| (rad or m).
class DofGoalTerm final : public ResidualTerm {
 public:
  DofGoalTerm(std::vector<int> dofs, Eigen::VectorXd values, double weight, double tolerance);
  std::string_view name() const override { return "dof_goal"; }
  int span() const override { return 1; }
  int max_rows(const Vkc&) const override { return static_cast<int>(dofs_.size()); }
  bool Applies(int first, int num_waypoints) const override { return first == num_waypoints - 1; }
  double tolerance() const override { return tolerance_; }
  int Evaluate(const BlockInput& in, TermScratch* scratch, Eigen::Ref<Eigen::VectorXd> residual,
               Eigen::MatrixXd* jacobian, double* violation) const override;

 private:
  std::vector<int> dofs_;
  Eigen::VectorXd values_;
  double weight_, tolerance_;
};

/// A simple obstacle (tests, and a stand-in until the sphere/ESDF costs of
/// engine/collision are wired): point Q on `link` (p_LQ in the link frame)
/// must stay out of the ball of `radius` (m) around p_WoC_W, inflated by the
/// activation distance η. Span 1, one row when active:
///   d = radius + η − ‖p_WQ − p_WoC‖ (m),   r = W · d  (d > 0),
///   ∂r/∂x = −W · n̂ᵀ J_v,   n̂ = (p_WQ − p_WoC)/‖p_WQ − p_WoC‖,
/// J_v the linear rows of PointJacobian at Q. Violation: radius −
/// ‖p_WQ − p_WoC‖ (penetration of the un-inflated ball), tolerance 0.
class PointObstacleTerm final : public ResidualTerm {
 public:
  PointObstacleTerm(int link, Eigen::Vector3d p_LQ, Eigen::Vector3d p_WoC, double radius,
                    double activation, double weight);
  std::string_view name() const override { return "point_obstacle"; }
  int span() const override { return 1; }
  int max_rows(const Vkc&) const override { return 1; }
  double tolerance() const override { return 0.0; }
  std::unique_ptr<TermScratch> MakeScratch(const Vkc& vkc) const override;
  int Evaluate(const BlockInput& in, TermScratch* scratch, Eigen::Ref<Eigen::VectorXd> residual,
               Eigen::MatrixXd* jacobian, double* violation) const override;

 private:
  int link_;
  Eigen::Vector3d p_LQ_, p_WoC_;
  double radius_, activation_, weight_;
};

}  // namespace automoma::trajopt
