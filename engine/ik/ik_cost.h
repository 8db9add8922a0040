#pragma once
// Extra cost terms for the IK solver (ik.h): the plug for collision (sphere
// vs. ESDF, self-collision) and for any other residual a caller needs.
//
// The solver minimizes a sum of squares over the free DoFs of x,
//
//   F(x) = ½ ‖r_goal(x)‖² + ½ Σ_k ‖r_k(x)‖²,
//
// where r_goal stacks the pose and chain-closure rows of the goal and r_k are
// the rows of the extra terms (ik.h explains the goal rows). Each term gives
// its residual r_k ∈ R^{m_k} and Jacobian ∂r_k/∂x (m_k × num_dofs), so that
// Levenberg–Marquardt sees it with the same Gauss–Newton model as the goal.
// A term may also be a FEASIBILITY requirement: a seed counts as a solution
// only when max_i |r_k,i| ≤ tolerance() for every term (e.g. "no sphere
// penetrates the scene"); the default tolerance is +∞ (a soft cost).
//
// Scalar costs c(x) ≥ 0 with a gradient (what collision code usually gives)
// enter as one residual r = √(2c) with Jacobian ∇cᵀ / r (MakeScalarCostTerm):
// exact Gauss–Newton when c = ½ h² for a hinge h ≥ 0, a sound approximation
// otherwise. Prefer a per-sphere residual term when one is available: it
// gives LM a better model than one scalar row.
//
// Contract for implementations:
//   - const members are thread safe: the solver calls Evaluate concurrently
//     from several threads, each with its own Workspace (NewWorkspace, once
//     per thread and term, outside the hot loop);
//   - Evaluate does not allocate and is called after
//     ForwardKinematics(model, data, x), so data.X_WL holds the world pose of
//     every link (for a VKC, including its X_W_robot_root);
//   - the row count depends on the model only (fixed problem shape).

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include "engine/kinematics/model.h"

namespace automoma {

class IkCostTerm {
 public:
  /// Per-thread scratch (sphere centres, distance buffers, ...).
  struct Workspace {
    virtual ~Workspace() = default;
  };

  virtual ~IkCostTerm() = default;

  /// For messages and metrics.
  virtual std::string_view name() const = 0;

  /// m_k, the number of residual rows for `model` (≥ 0).
  virtual int num_residuals(const Model& model) const = 0;

  /// A solution needs max_i |r_i| ≤ tolerance() (+∞: a soft cost).
  virtual double tolerance() const { return std::numeric_limits<double>::infinity(); }

  /// Scratch for one thread; nullptr when the term needs none.
  virtual std::unique_ptr<Workspace> NewWorkspace(const Model& /*model*/) const { return nullptr; }

  /// Writes r_k(x) into `residual` (size num_residuals(model)) and, when
  /// `jacobian` is not null, ∂r_k/∂x into *jacobian (num_residuals × num_dofs,
  /// every entry written). `workspace` is this thread's NewWorkspace() result.
  virtual void Evaluate(const Model& model, const Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& x, Workspace* workspace,
                        Eigen::Ref<Eigen::VectorXd> residual,
                        Eigen::Ref<Eigen::MatrixXd>* jacobian) const = 0;
};

/// A scalar cost c(x) ≥ 0. Writes ∇c (size num_dofs) into `gradient` when
/// its size is num_dofs; `gradient` has size 0 when only the value is wanted.
/// Called after ForwardKinematics, like IkCostTerm::Evaluate; must be thread
/// safe and allocation-free.
using IkScalarCost = std::function<double(const Model& model, const Data& data,
                                          const Eigen::Ref<const Eigen::VectorXd>& x,
                                          Eigen::Ref<Eigen::VectorXd> gradient)>;

/// One residual row r = √(2c), Jacobian ∇cᵀ/r (a zero row where c = 0). A
/// solution needs r ≤ tolerance, i.e. c ≤ tolerance²/2. Costs one call of `cost`.
std::shared_ptr<const IkCostTerm> MakeScalarCostTerm(
    std::string name, IkScalarCost cost,
    double tolerance = std::numeric_limits<double>::infinity());

/// Keeps point Q of a link on the positive side of a plane in W:
///   n · p_WQ ≥ c,   n unit (normalized here), c in m.
/// One residual row, a hinge: r = weight · max(0, c − n · p_WQ), with
/// ∂r/∂x = −weight · nᵀ J_v(Q) where violated, 0 otherwise (J_v: the linear
/// rows of PointJacobian). Feasible when the violation is ≤ tolerance (m).
/// Example: the TCP above a table, a link above the floor. O(depth).
class HalfSpaceCost final : public IkCostTerm {
 public:
  HalfSpaceCost(int link, const Eigen::Vector3d& p_LQ, const Eigen::Vector3d& n_W, double c,
                double weight = 1.0, double tolerance = 1e-4);

  std::string_view name() const override { return "half_space"; }
  int num_residuals(const Model&) const override { return 1; }
  /// weight · (violation tolerance), in residual units.
  double tolerance() const override { return weight_ * tolerance_; }
  std::unique_ptr<Workspace> NewWorkspace(const Model& model) const override;
  void Evaluate(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                Workspace* workspace, Eigen::Ref<Eigen::VectorXd> residual,
                Eigen::Ref<Eigen::MatrixXd>* jacobian) const override;

 private:
  int link_;
  Eigen::Vector3d p_LQ_;
  Eigen::Vector3d n_W_;
  double c_;
  double weight_;
  double tolerance_;
};

}  // namespace automoma
