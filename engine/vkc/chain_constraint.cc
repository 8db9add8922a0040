#include "engine/vkc/chain_constraint.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "engine/vkc/so3.h"

namespace automoma {

ChainWorkspace::ChainWorkspace(const Vkc& vkc) : data(vkc.model), J(6, vkc.num_dofs()) {
  J.setZero();
}

namespace {

// Shared body; `jacobian` may be null.
void Evaluate(const Vkc& vkc, ChainWorkspace& ws, Eigen::Ref<Eigen::VectorXd> residual,
              Eigen::Ref<Eigen::MatrixXd>* jacobian) {
  assert(residual.size() == vkc.num_residuals());
  if (vkc.constraint == ChainConstraint::kFree) return;
  const Eigen::Isometry3d X_WL = ws.data.X_WL[vkc.fixed_link];
  const Eigen::Matrix3d R = X_WL.linear() * vkc.X_LF.linear();
  const Eigen::Vector3d p = X_WL * vkc.X_LF.translation();
  const Eigen::Matrix3d& R_target = vkc.X_WF_target.linear();
  const Eigen::Vector3d& p_target = vkc.X_WF_target.translation();
  if (jacobian != nullptr) {
    assert(jacobian->rows() == vkc.num_residuals() && jacobian->cols() == vkc.num_dofs());
    PointJacobian(vkc.model, ws.data, vkc.fixed_link, vkc.X_LF.translation(), ws.J);
  }

  if (vkc.constraint == ChainConstraint::kFixed) {
    const Eigen::Vector3d e = so3::Log(R_target.transpose() * R);
    residual.head<3>() = p - p_target;
    residual.tail<3>() = e;
    if (jacobian != nullptr) {
      const Eigen::Matrix3d A = so3::RightJacobianInverse(e) * R.transpose();
      jacobian->topRows<3>().noalias() = ws.J.topRows<3>();
      jacobian->bottomRows<3>().noalias() = A * ws.J.bottomRows<3>();
    }
    return;
  }

  // kPlanar.
  const Eigen::Vector3d v = R.transpose().col(2);  // Rᵀ e_z
  residual[0] = p.z() - p_target.z();
  residual[1] = vkc.planar_b.dot(v);
  residual[2] = -vkc.planar_a.dot(v);
  if (jacobian != nullptr) {
    // dv = Rᵀ [e_z]× J_ω; row vectors bᵀ Rᵀ [e_z]× and −aᵀ Rᵀ [e_z]×.
    const Eigen::Matrix3d B = R.transpose() * so3::Hat(Eigen::Vector3d::UnitZ());
    const Eigen::RowVector3d row_b = vkc.planar_b.transpose() * B;
    const Eigen::RowVector3d row_a = -vkc.planar_a.transpose() * B;
    jacobian->row(0) = ws.J.row(2);
    jacobian->row(1).noalias() = row_b * ws.J.bottomRows<3>();
    jacobian->row(2).noalias() = row_a * ws.J.bottomRows<3>();
  }
}

}  // namespace

void ChainResidualAfterFk(const Vkc& vkc, ChainWorkspace& ws,
                          Eigen::Ref<Eigen::VectorXd> residual) {
  Evaluate(vkc, ws, residual, nullptr);
}

void ChainResidualAfterFk(const Vkc& vkc, ChainWorkspace& ws, Eigen::Ref<Eigen::VectorXd> residual,
                          Eigen::Ref<Eigen::MatrixXd> jacobian) {
  Evaluate(vkc, ws, residual, &jacobian);
}

void ChainResidual(const Vkc& vkc, ChainWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> residual) {
  assert(x.size() == vkc.num_dofs());
  ForwardKinematics(vkc.model, ws.data, x, vkc.X_W_robot_root);
  Evaluate(vkc, ws, residual, nullptr);
}

void ChainResidual(const Vkc& vkc, ChainWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  assert(x.size() == vkc.num_dofs());
  ForwardKinematics(vkc.model, ws.data, x, vkc.X_W_robot_root);
  Evaluate(vkc, ws, residual, &jacobian);
}

namespace {

double Angle(const Eigen::Matrix3d& R) { return so3::Log(R).norm(); }

}  // namespace

ChainDrift ChainDriftAfterFk(const Vkc& vkc, const Data& data) {
  ChainDrift d;
  if (vkc.constraint == ChainConstraint::kFree) return d;
  const Eigen::Isometry3d X_WF = FixedLinkPose(vkc, data);
  const Eigen::Isometry3d& X_target = vkc.X_WF_target;
  Eigen::Isometry3d X_closed = X_target;  // X_WF', the nearest constraint-satisfying pose
  if (vkc.constraint == ChainConstraint::kFixed) {
    d.position = (X_WF.translation() - X_target.translation()).norm();
    d.rotation = Angle(X_target.linear().transpose() * X_WF.linear());
  } else {
    const Eigen::Vector3d v = X_WF.linear().transpose().col(2);      // world vertical seen from F
    const Eigen::Vector3d c = X_target.linear().transpose().col(2);  // ... as the plane wants it
    d.position = std::abs(X_WF.translation().z() - X_target.translation().z());
    d.rotation = std::acos(std::clamp(v.dot(c), -1.0, 1.0));
    // R' = R · Rot(c → v) has R'ᵀ e_z = Rot(v → c) v = c: the tilt removed.
    const Eigen::Matrix3d R_fix = Eigen::Quaterniond::FromTwoVectors(c, v).toRotationMatrix();
    X_closed.linear() = X_WF.linear() * R_fix;
    X_closed.translation() = X_WF.translation();
    X_closed.translation().z() = X_target.translation().z();
  }
  const Eigen::Isometry3d delta = X_closed * X_WF.inverse();
  const Eigen::Vector3d p_WE = data.X_WL[vkc.end_effector_link].translation();
  d.grasp_position = (delta * p_WE - p_WE).norm();
  d.grasp_rotation = Angle(delta.linear());
  return d;
}

ChainDrift ComputeChainDrift(const Vkc& vkc, const Eigen::VectorXd& x) {
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
  return ChainDriftAfterFk(vkc, data);
}

CloseChainResult CloseChain(const Vkc& vkc, ChainWorkspace& ws, Eigen::VectorXd& x,
                            std::span<const int> held, const Eigen::VectorXd& weights,
                            const CloseChainOptions& options) {
  CloseChainResult out;
  const int rows = vkc.num_residuals(), n = vkc.num_dofs();
  assert(x.size() == n);
  if (rows == 0) {
    out.converged = true;
    return out;
  }
  std::vector<char> free(static_cast<size_t>(n), 1);
  for (const int i : held) {
    if (i >= 0 && i < n) free[static_cast<size_t>(i)] = 0;
  }
  Eigen::VectorXd inv_w2 = Eigen::VectorXd::Ones(n);
  if (weights.size() == n) inv_w2 = weights.cwiseAbs2().cwiseInverse();
  Eigen::VectorXd h(rows);
  Eigen::MatrixXd J(rows, n);
  ChainResidual(vkc, ws, x, h, J);  // h and J at the current iterate, one FK each
  const double input_residual = h.lpNorm<Eigen::Infinity>();
  Eigen::VectorXd y = x;
  double residual = input_residual;
  for (int it = 0; it < options.max_iterations && residual > options.residual_tolerance; ++it) {
    for (int i = 0; i < n; ++i) {
      if (!free[static_cast<size_t>(i)]) J.col(i).setZero();  // held DoFs take no step
    }
    // δ = −W⁻¹ Jᵀ (J W⁻¹ Jᵀ + μ I)⁻¹ h.
    const Eigen::MatrixXd JWinv = J * inv_w2.asDiagonal();
    Eigen::MatrixXd A = JWinv * J.transpose();
    A.diagonal().array() += options.damping;
    const Eigen::VectorXd lambda = A.ldlt().solve(h);
    const Eigen::VectorXd step = -JWinv.transpose() * lambda;
    for (int i = 0; i < n; ++i) {
      if (!free[static_cast<size_t>(i)]) continue;
      const double v = y[i] + step[i];
      if (v < vkc.model.lower[i] || v > vkc.model.upper[i]) {
        y[i] = std::clamp(v, vkc.model.lower[i], vkc.model.upper[i]);
        free[static_cast<size_t>(i)] = 0;  // on its limit from now on
      } else {
        y[i] = v;
      }
    }
    ++out.iterations;
    ChainResidual(vkc, ws, y, h, J);
    residual = h.lpNorm<Eigen::Infinity>();
  }
  out.converged = residual <= options.residual_tolerance;
  if (residual < input_residual) {
    x = y;
    out.residual = residual;
  } else {
    out.residual = input_residual;
  }
  return out;
}

std::vector<int> ObjectAndPinnedDofs(const Vkc& vkc) {
  const int n = vkc.num_dofs();
  std::vector<int> held;
  for (int i = 0; i < n; ++i) {
    if (i >= n - vkc.num_object_dofs || vkc.model.lower[i] == vkc.model.upper[i]) held.push_back(i);
  }
  return held;
}

}  // namespace automoma
