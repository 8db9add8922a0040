#include "engine/trajopt/trajectory_problem_internal.h"

#include <algorithm>
#include <cassert>
#include <limits>

namespace automoma::trajopt::internal {

void TrajectoryProblem::Setup(const Vkc& vkc, int num_waypoints, double dt,
                              std::span<const ResidualTerm* const> terms, int first_free,
                              int num_free) {
  const bool same_vkc = vkc_ == &vkc && T_ == num_waypoints;
  vkc_ = &vkc;
  T_ = num_waypoints;
  n_ = vkc.num_dofs();
  dt_ = dt;
  first_free_ = first_free;
  num_free_ = num_free;
  if (!same_vkc) {
    kin_.clear();
    kin_.reserve(T_);
    for (int t = 0; t < T_; ++t) kin_.emplace_back(vkc);
  }
  fk_fixed_done_.assign(T_, 0);
  terms_.clear();
  int rows = 1, span = 1;
  for (const ResidualTerm* term : terms) {
    TermInstance inst;
    inst.term = term;
    inst.scratch = term->MakeScratch(vkc);
    inst.span = term->span();
    assert(inst.span >= 1 && inst.span <= 3);
    inst.max_rows = term->max_rows(vkc);
    inst.constant = term->constant_jacobian();
    rows = std::max(rows, inst.max_rows);
    span = std::max(span, inst.span);
    terms_.push_back(std::move(inst));
  }
  bandwidth_ = std::max(span - 1, 0);
  if (bandwidth_ < 2) bandwidth_ = 2;  // keep the shape fixed (solver workspaces are reused)
  r_.setZero(rows);
  J_.setZero(rows, 3 * n_);
  if (X.rows() != n_ || X.cols() != T_) X.setZero(n_, T_);
  constant_H_.Resize(num_free_, n_, bandwidth_);
  constant_H_ready_ = false;
}

void TrajectoryProblem::RunFk() {
  for (int t = 0; t < T_; ++t) {
    const bool free = t >= first_free_ && t < first_free_ + num_free_;
    if (!free && fk_fixed_done_[t]) continue;
    ForwardKinematics(vkc_->model, kin_[t].data, X.col(t), vkc_->X_W_robot_root);
    if (!free) fk_fixed_done_[t] = 1;
  }
}

double TrajectoryProblem::EvaluateBlocks(double* gradient, BlockBandedMatrix* normal,
                                         std::vector<double>* term_cost,
                                         std::vector<double>* term_violation,
                                         bool constant_only_normal) {
  const int n = n_;
  const bool jac = gradient != nullptr || normal != nullptr;
  if (gradient != nullptr) std::fill(gradient, gradient + num_free_ * n, 0.0);
  double total = 0.0;
  BlockInput in;
  in.vkc = vkc_;
  in.num_waypoints = T_;
  in.dt = dt_;
  for (size_t ti = 0; ti < terms_.size(); ++ti) {
    TermInstance& inst = terms_[ti];
    if (constant_only_normal && !inst.constant) continue;
    double cost = 0.0, violation = -std::numeric_limits<double>::infinity();
    in.span = inst.span;
    for (int f = 0; f + inst.span <= T_; ++f) {
      if (!inst.term->Applies(f, T_)) continue;
      in.first = f;
      bool touches_free = false;
      for (int k = 0; k < inst.span; ++k) {
        in.x[k] = X.data() + static_cast<size_t>(f + k) * n;
        in.kinematics[k] = &kin_[f + k];
        const int w = f + k;
        touches_free |= w >= first_free_ && w < first_free_ + num_free_;
      }
      const bool want_jac = jac && touches_free;
      double block_violation = -std::numeric_limits<double>::infinity();
      const int m = inst.term->Evaluate(in, inst.scratch.get(), r_, want_jac ? &J_ : nullptr,
                                        &block_violation);
      assert(m <= inst.max_rows);
      violation = std::max(violation, block_violation);
      if (m == 0) continue;
      const auto r = r_.head(m);
      cost += 0.5 * r.squaredNorm();
      if (!want_jac) continue;
      for (int k = 0; k < inst.span; ++k) {
        const int vk = f + k - first_free_;
        if (vk < 0 || vk >= num_free_) continue;
        const auto Jk = J_.block(0, k * n, m, n);
        if (gradient != nullptr && !constant_only_normal) {
          Eigen::Map<Eigen::VectorXd>(gradient + static_cast<size_t>(vk) * n, n).noalias() +=
              Jk.transpose() * r;
        }
        if (normal == nullptr || (inst.constant && !constant_only_normal)) continue;
        for (int l = 0; l <= k; ++l) {
          const int vl = f + l - first_free_;
          if (vl < 0 || vl >= num_free_) continue;
          normal->Block(vk, k - l).noalias() += Jk.transpose() * J_.block(0, l * n, m, n);
        }
      }
    }
    if (term_cost != nullptr) (*term_cost)[ti] = cost;
    if (term_violation != nullptr) (*term_violation)[ti] = violation;
    total += cost;
  }
  return total;
}

double TrajectoryProblem::Evaluate(const double* z, double* gradient, BlockBandedMatrix* normal) {
  if (num_free_ > 0) {
    std::copy(z, z + static_cast<size_t>(num_free_) * n_,
              X.data() + static_cast<size_t>(first_free_) * n_);
  }
  RunFk();
  if (normal != nullptr) {
    if (!constant_H_ready_) {
      constant_H_.SetZero();
      EvaluateBlocks(nullptr, &constant_H_, nullptr, nullptr, /*constant_only_normal=*/true);
      constant_H_ready_ = true;
    }
    *normal = constant_H_;
  }
  return EvaluateBlocks(gradient, normal, nullptr, nullptr, false);
}

double TrajectoryProblem::Report(std::vector<double>* term_cost,
                                 std::vector<double>* term_violation) {
  term_cost->assign(terms_.size(), 0.0);
  term_violation->assign(terms_.size(), -std::numeric_limits<double>::infinity());
  RunFk();
  return EvaluateBlocks(nullptr, nullptr, term_cost, term_violation, false);
}

}  // namespace automoma::trajopt::internal
