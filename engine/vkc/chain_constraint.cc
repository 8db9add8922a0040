#include "engine/vkc/chain_constraint.h"

#include <cassert>

#include "engine/vkc/so3.h"

namespace automoma {

ChainWorkspace::ChainWorkspace(const Vkc& vkc) : data(vkc.model), J(6, vkc.num_dofs()) { J.setZero(); }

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

void ChainResidualAfterFk(const Vkc& vkc, ChainWorkspace& ws, Eigen::Ref<Eigen::VectorXd> residual) {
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

}  // namespace automoma
