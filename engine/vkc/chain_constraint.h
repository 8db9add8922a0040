#pragma once
// The chain constraint h_chain(x) = 0 of a VKC (DESIGN.md §2, §3 eq. 2): the
// object's world-fixed link stays at its world pose.
//
// Let F be the original frame of the object's world-fixed link (vkc.h), with
// world pose X_WF(x) = X_WR · FK(x)[O'] · X_LF, and target X_WF* =
// vkc.X_WF_target. With p = p_WF, R = R_WF and their targets p*, R*:
//
//   kFixed (6 rows):   h = [ p − p*                 (m, world axes)
//                            Log(R*ᵀ R) ]           (rad, axis·angle in F*)
//   kPlanar (3 rows):  h = [ p_z − p*_z             (m)
//                            b · v                   (≈ roll error, rad)
//                           −a · v ]                 (≈ pitch error, rad)
//       where v = Rᵀ e_z is the world vertical seen from F, and a, b
//       (vkc.planar_a/b) span the plane ⊥ c = R*ᵀ e_z. h = 0 iff the height
//       matches and v = c (or v = −c, a flipped object, excluded in practice):
//       exactly the planar motions (x, y, yaw about world z) of F* are free.
//       For an upright target (c = e_z, a = e_x, b = e_y) and a small tilt
//       R = R* Exp(θ), the rows are (θ_x, θ_y) to first order.
//   kFree (0 rows).
//
// Jacobians are analytic and exact (they match central finite differences to
// rounding). With J_v, J_ω the linear rows of PointJacobian at F's origin and
// its angular rows (world):
//   d(p)/dx          = J_v
//   d(Log(R*ᵀR))/dx  = J_r⁻¹(Log(R*ᵀR)) · Rᵀ J_ω   (so3.h; valid for angle < π)
//   d(v)/dx          = Rᵀ [e_z]× J_ω.
// The rotation error is discontinuous at angle π (Log's cut); the solvers
// start near the constraint manifold, far from it.
//
// Cost: one ForwardKinematics (O(links)) + one PointJacobian (O(depth · DoF)),
// no allocation (all buffers live in ChainWorkspace).

#include <Eigen/Core>

#include "engine/kinematics/model.h"
#include "engine/vkc/vkc.h"

namespace automoma {

/// Per-thread scratch for the chain constraint. Sized once from the VKC.
struct ChainWorkspace {
  explicit ChainWorkspace(const Vkc& vkc);
  Data data;     // FK workspace of vkc.model
  Matrix6Xd J;   // 6 × num_dofs point Jacobian of F
};

/// h_chain(x): runs ForwardKinematics(vkc.model, ws.data, x, X_WR) and writes
/// the vkc.num_residuals() rows into `residual`. Sizes checked by assert:
/// x.size() == vkc.num_dofs(), residual.size() == vkc.num_residuals().
void ChainResidual(const Vkc& vkc, ChainWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> residual);

/// h_chain(x) and its Jacobian ∂h/∂x (num_residuals × num_dofs).
void ChainResidual(const Vkc& vkc, ChainWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> jacobian);

/// As above, for callers that already ran ForwardKinematics on ws.data at the
/// state of interest (e.g. trajectory optimization evaluating several costs).
void ChainResidualAfterFk(const Vkc& vkc, ChainWorkspace& ws, Eigen::Ref<Eigen::VectorXd> residual);
void ChainResidualAfterFk(const Vkc& vkc, ChainWorkspace& ws, Eigen::Ref<Eigen::VectorXd> residual,
                          Eigen::Ref<Eigen::MatrixXd> jacobian);

/// X_WF(x) after ForwardKinematics on `data`: the world pose of the
/// world-fixed link's original frame. O(1).
inline Eigen::Isometry3d FixedLinkPose(const Vkc& vkc, const Data& data) {
  return data.X_WL[vkc.fixed_link] * vkc.X_LF;
}

}  // namespace automoma
