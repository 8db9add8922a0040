#include "engine/trajopt/residual_term.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/vkc/so3.h"

namespace automoma::trajopt {

// ---- Smoothness.

VelocitySmoothnessTerm::VelocitySmoothnessTerm(Eigen::VectorXd weights, double coefficient)
    : scaled_weights_(std::sqrt(coefficient) * weights) {}

int VelocitySmoothnessTerm::Evaluate(const BlockInput& in, TermScratch*,
                                     Eigen::Ref<Eigen::VectorXd> residual,
                                     Eigen::MatrixXd* jacobian, double*) const {
  const int n = in.vkc->num_dofs();
  const double inv_dt = 1.0 / in.dt;
  for (int i = 0; i < n; ++i) residual[i] = scaled_weights_[i] * (in.x[1][i] - in.x[0][i]) * inv_dt;
  if (jacobian != nullptr) {
    jacobian->topRows(n).setZero();
    for (int i = 0; i < n; ++i) {
      (*jacobian)(i, i) = -scaled_weights_[i] * inv_dt;
      (*jacobian)(i, n + i) = scaled_weights_[i] * inv_dt;
    }
  }
  return n;
}

AccelerationSmoothnessTerm::AccelerationSmoothnessTerm(Eigen::VectorXd weights, double coefficient)
    : scaled_weights_(std::sqrt(coefficient) * weights) {}

int AccelerationSmoothnessTerm::Evaluate(const BlockInput& in, TermScratch*,
                                         Eigen::Ref<Eigen::VectorXd> residual,
                                         Eigen::MatrixXd* jacobian, double*) const {
  const int n = in.vkc->num_dofs();
  const double inv_dt = 1.0 / in.dt;
  for (int i = 0; i < n; ++i) {
    residual[i] = scaled_weights_[i] * (in.x[2][i] - 2.0 * in.x[1][i] + in.x[0][i]) * inv_dt;
  }
  if (jacobian != nullptr) {
    jacobian->topRows(n).setZero();
    for (int i = 0; i < n; ++i) {
      const double s = scaled_weights_[i] * inv_dt;
      (*jacobian)(i, i) = s;
      (*jacobian)(i, n + i) = -2.0 * s;
      (*jacobian)(i, 2 * n + i) = s;
    }
  }
  return n;
}

RestAtEndsTerm::RestAtEndsTerm(Eigen::VectorXd weights, double coefficient)
    : scaled_weights_(std::sqrt(coefficient) * weights) {}

int RestAtEndsTerm::Evaluate(const BlockInput& in, TermScratch*,
                             Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                             double*) const {
  const int n = in.vkc->num_dofs();
  // Start block: ẋ_0 − 0; end block: 0 − ẋ_{T−2}.
  const double sign = in.first == 0 ? 1.0 : -1.0;
  const double inv_dt = 1.0 / in.dt;
  for (int i = 0; i < n; ++i)
    residual[i] = sign * scaled_weights_[i] * (in.x[1][i] - in.x[0][i]) * inv_dt;
  if (jacobian != nullptr) {
    jacobian->topRows(n).setZero();
    for (int i = 0; i < n; ++i) {
      (*jacobian)(i, i) = -sign * scaled_weights_[i] * inv_dt;
      (*jacobian)(i, n + i) = sign * scaled_weights_[i] * inv_dt;
    }
  }
  return n;
}

// ---- Chain closure.

ChainClosureTerm::ChainClosureTerm(double weight, double orientation_weight)
    : weight_(weight), orientation_weight_(orientation_weight) {}

int ChainClosureTerm::Evaluate(const BlockInput& in, TermScratch*,
                               Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                               double*) const {
  const Vkc& vkc = *in.vkc;
  const int m = vkc.num_residuals();
  if (m == 0) return 0;
  const int n = vkc.num_dofs();
  auto r = residual.head(m);
  if (jacobian != nullptr) {
    ChainResidualAfterFk(vkc, *in.kinematics[0], r, jacobian->block(0, 0, m, n));
  } else {
    ChainResidualAfterFk(vkc, *in.kinematics[0], r);
  }
  // Rows: kFixed [p (3), rot (3)]; kPlanar [z (1), rot (2)].
  const int first_rotation = vkc.constraint == ChainConstraint::kFixed ? 3 : 1;
  for (int row = 0; row < m; ++row) {
    const double s = row >= first_rotation ? weight_ * orientation_weight_ : weight_;
    r[row] *= s;
    if (jacobian != nullptr) jacobian->row(row).head(n) *= s;
  }
  return m;
}

// ---- Limits.

VelocityLimitTerm::VelocityLimitTerm(Eigen::VectorXd limits, double weight, double margin,
                                     double tolerance)
    : limits_(std::move(limits)), weight_(weight), margin_(margin), tolerance_(tolerance) {}

int VelocityLimitTerm::Evaluate(const BlockInput& in, TermScratch*,
                                Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                                double* violation) const {
  const int n = in.vkc->num_dofs();
  const double inv_dt = 1.0 / in.dt;
  int m = 0;
  double worst = -1.0;
  for (int i = 0; i < n; ++i) {
    const double vmax = limits_[i];
    if (!std::isfinite(vmax)) continue;
    const double v = (in.x[1][i] - in.x[0][i]) * inv_dt;
    worst = std::max(worst, std::abs(v) / vmax - 1.0);
    const double excess = std::abs(v) - margin_ * vmax;
    if (excess <= 0.0) continue;
    residual[m] = weight_ * excess;
    if (jacobian != nullptr) {
      jacobian->row(m).head(2 * n).setZero();
      const double s = (v >= 0.0 ? 1.0 : -1.0) * weight_ * inv_dt;
      (*jacobian)(m, i) = -s;
      (*jacobian)(m, n + i) = s;
    }
    ++m;
  }
  *violation = worst;
  return m;
}

AccelerationLimitTerm::AccelerationLimitTerm(Eigen::VectorXd limits, double weight, double margin,
                                             double tolerance)
    : limits_(std::move(limits)), weight_(weight), margin_(margin), tolerance_(tolerance) {}

int AccelerationLimitTerm::Evaluate(const BlockInput& in, TermScratch*,
                                    Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                                    double* violation) const {
  const int n = in.vkc->num_dofs();
  const double inv_dt2 = 1.0 / (in.dt * in.dt);
  int m = 0;
  double worst = -1.0;
  for (int i = 0; i < n; ++i) {
    const double amax = limits_[i];
    if (!std::isfinite(amax)) continue;
    const double a = (in.x[2][i] - 2.0 * in.x[1][i] + in.x[0][i]) * inv_dt2;
    worst = std::max(worst, std::abs(a) / amax - 1.0);
    const double excess = std::abs(a) - margin_ * amax;
    if (excess <= 0.0) continue;
    residual[m] = weight_ * excess;
    if (jacobian != nullptr) {
      jacobian->row(m).head(3 * n).setZero();
      const double s = (a >= 0.0 ? 1.0 : -1.0) * weight_ * inv_dt2;
      (*jacobian)(m, i) = s;
      (*jacobian)(m, n + i) = -2.0 * s;
      (*jacobian)(m, 2 * n + i) = s;
    }
    ++m;
  }
  *violation = worst;
  return m;
}

// ---- Goal.

DofGoalTerm::DofGoalTerm(std::vector<int> dofs, Eigen::VectorXd values, double weight,
                         double tolerance)
    : dofs_(std::move(dofs)), values_(std::move(values)), weight_(weight), tolerance_(tolerance) {
  assert(static_cast<int>(dofs_.size()) == values_.size());
}

int DofGoalTerm::Evaluate(const BlockInput& in, TermScratch*, Eigen::Ref<Eigen::VectorXd> residual,
                          Eigen::MatrixXd* jacobian, double* violation) const {
  const int n = in.vkc->num_dofs();
  const int m = static_cast<int>(dofs_.size());
  double worst = 0.0;
  for (int k = 0; k < m; ++k) {
    const double e = in.x[0][dofs_[k]] - values_[k];
    worst = std::max(worst, std::abs(e));
    residual[k] = weight_ * e;
    if (jacobian != nullptr) {
      jacobian->row(k).head(n).setZero();
      (*jacobian)(k, dofs_[k]) = weight_;
    }
  }
  *violation = worst;
  return m;
}

// ---- Point obstacle.

namespace {
struct PointObstacleScratch final : TermScratch {
  explicit PointObstacleScratch(int n) : J(6, n) { J.setZero(); }
  Matrix6Xd J;
};
}  // namespace

PointObstacleTerm::PointObstacleTerm(int link, Eigen::Vector3d p_LQ, Eigen::Vector3d p_WoC,
                                     double radius, double activation, double weight)
    : link_(link),
      p_LQ_(p_LQ),
      p_WoC_(p_WoC),
      radius_(radius),
      activation_(activation),
      weight_(weight) {}

std::unique_ptr<TermScratch> PointObstacleTerm::MakeScratch(const Vkc& vkc) const {
  return std::make_unique<PointObstacleScratch>(vkc.num_dofs());
}

int PointObstacleTerm::Evaluate(const BlockInput& in, TermScratch* scratch,
                                Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                                double* violation) const {
  const Data& data = in.data(0);
  const Eigen::Vector3d p_WQ = data.X_WL[link_] * p_LQ_;
  const Eigen::Vector3d delta = p_WQ - p_WoC_;
  const double dist = delta.norm();
  *violation = radius_ - dist;
  const double d = radius_ + activation_ - dist;
  if (d <= 0.0) return 0;
  residual[0] = weight_ * d;
  if (jacobian != nullptr) {
    auto& J = static_cast<PointObstacleScratch*>(scratch)->J;
    PointJacobian(in.vkc->model, data, link_, p_LQ_, J);
    const Eigen::Vector3d normal =
        dist > 1e-12 ? Eigen::Vector3d(delta / dist) : Eigen::Vector3d::UnitZ();
    jacobian->row(0).head(in.vkc->num_dofs()).noalias() =
        -weight_ * normal.transpose() * J.topRows<3>();
  }
  return 1;
}

}  // namespace automoma::trajopt
