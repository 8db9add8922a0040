#pragma once
// The trajectory least-squares problem over residual terms (private to
// engine/trajopt): decision variables are the free waypoints
// x_{first_free} .. x_{first_free + num_free − 1} (one block of n per
// waypoint); the fixed ones (the start, and a fixed goal) stay in X.

#include <Eigen/Core>
#include <memory>
#include <span>
#include <vector>

#include "engine/trajopt/banded_lm.h"
#include "engine/trajopt/residual_term.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"

namespace automoma::trajopt::internal {

class TrajectoryProblem final : public BandedLeastSquares {
 public:
  /// Sizes everything for (vkc, T, dt, terms); X (n × T) must then be
  /// filled by the caller (fixed columns included). Allocates.
  void Setup(const Vkc& vkc, int num_waypoints, double dt,
             std::span<const ResidualTerm* const> terms, int first_free, int num_free);

  int num_blocks() const override { return num_free_; }
  int block_size() const override { return n_; }
  int bandwidth() const override { return bandwidth_; }
  /// Copies z into the free columns of X, runs FK at every waypoint, and
  /// evaluates every block. No allocation.
  double Evaluate(const double* z, double* gradient, BlockBandedMatrix* normal) override;

  /// Evaluates every block at the current X (FK included) without
  /// derivatives; per-term cost ½Σ‖r‖² and max violation (−∞ when none).
  double Report(std::vector<double>* term_cost, std::vector<double>* term_violation);

  /// The full trajectory (n × T, column t = x_t).
  Eigen::MatrixXd X;
  /// FK of waypoint t after the last Evaluate / Report.
  const Data& data(int t) const { return kin_[t].data; }
  int num_waypoints() const { return T_; }

 private:
  void RunFk();
  double EvaluateBlocks(double* gradient, BlockBandedMatrix* normal, std::vector<double>* term_cost,
                        std::vector<double>* term_violation, bool constant_only_normal);

  struct TermInstance {
    const ResidualTerm* term = nullptr;
    std::unique_ptr<TermScratch> scratch;
    int span = 1;
    int max_rows = 0;
    bool constant = false;
  };

  const Vkc* vkc_ = nullptr;
  int T_ = 0, n_ = 0, first_free_ = 0, num_free_ = 0, bandwidth_ = 2;
  double dt_ = 0.0;
  std::vector<ChainWorkspace> kin_;
  std::vector<unsigned char> fk_fixed_done_;
  std::vector<TermInstance> terms_;
  Eigen::VectorXd r_;
  Eigen::MatrixXd J_;
  BlockBandedMatrix constant_H_;  // Σ JᵀJ of the constant-Jacobian terms
  bool constant_H_ready_ = false;
};

}  // namespace automoma::trajopt::internal
