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
#include <span>
#include <vector>

#include "engine/kinematics/model.h"
#include "engine/vkc/vkc.h"

namespace automoma {

/// Per-thread scratch for the chain constraint. Sized once from the VKC.
struct ChainWorkspace {
  explicit ChainWorkspace(const Vkc& vkc);
  Data data;    // FK workspace of vkc.model
  Matrix6Xd J;  // 6 × num_dofs point Jacobian of F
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

/// How far a state is from closing the chain, measured at two places.
///
/// Root: the world-fixed link's frame F against its target (kFixed: ‖p − p*‖
/// and ‖Log(R*ᵀR)‖; kPlanar: |p_z − p*_z| and the angle between the world
/// vertical seen from F and its target, i.e. the part the plane constrains).
///
/// Grasp: where the hand holds the object. Let X_WF' be the closest pose of
/// F that satisfies the constraint (kFixed: X_WF*; kPlanar: X_WF with z set
/// to p*_z and the tilt removed by the shortest rotation about F's origin).
/// The object, put back there, moves rigidly by δ = X_WF' · X_WF(x)⁻¹, and
/// its grasp frame G (= the TCP frame E when the chain is closed) moves to
/// δ · X_WE. So the grasp drift is the TCP's displacement under δ:
///   grasp_position = ‖R_δ p_WE + t_δ − p_WE‖   (m)
///   grasp_rotation = angle(R_δ)                (rad, = the root rotation)
/// This is what an independent check sees when it computes the robot's TCP
/// by FK and the object's grasp frame by FK from the scene placement: a
/// small root rotation error θ shows up at a handle a lever arm ℓ away as
/// ≈ θ·ℓ (0.01 rad at 0.5 m = 5 mm). kFree: all zero (the object rides on E).
struct ChainDrift {
  double position = 0.0;        // m, at F's origin
  double rotation = 0.0;        // rad, of F
  double grasp_position = 0.0;  // m, at the TCP / grasp frame origin
  double grasp_rotation = 0.0;  // rad, of the grasp frame
};

/// ChainDrift after ForwardKinematics on `data` at the state of interest. O(1).
ChainDrift ChainDriftAfterFk(const Vkc& vkc, const Data& data);
/// The same, running FK on a fresh Data (allocates; for checks, not loops).
ChainDrift ComputeChainDrift(const Vkc& vkc, const Eigen::VectorXd& x);

struct CloseChainOptions {
  /// Stop when ‖h‖∞ ≤ this (m for position rows, rad for rotation rows):
  /// 1e-9 is far inside any validation threshold and well above rounding.
  double residual_tolerance = 1e-9;
  int max_iterations = 20;
  /// Tikhonov term μ of the minimum-norm step (keeps it bounded near a
  /// singular chain); small enough not to slow quadratic convergence.
  double damping = 1e-12;
};

struct CloseChainResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // ‖h‖∞ at the returned x
};

/// Projects x onto the chain manifold h_chain(x) = 0 (a Newton polish for IK
/// solutions that converged to a loose tolerance). The DoFs in `held` (the
/// object joints at φ, a pinned base) do not move. Each iteration takes the
/// weighted minimum-norm Gauss–Newton step over the free DoFs,
///   δ = −W⁻¹ Jᵀ (J W⁻¹ Jᵀ + μ I)⁻¹ h,   W = diag(w²)  (w: `weights`, empty = 1),
/// so heavy DoFs (the base) move least; a DoF that would leave its limits is
/// clamped there and held for the rest of the solve. Near the manifold this
/// converges quadratically (2–3 iterations from a 1 mm / 0.01 rad IK
/// answer). x is changed only when the result's ‖h‖∞ is below the input's.
/// kFree VKCs: nothing to do (converged). Cost per iteration: FK + one
/// PointJacobian + a 6×6 solve.
CloseChainResult CloseChain(const Vkc& vkc, ChainWorkspace& ws, Eigen::VectorXd& x,
                            std::span<const int> held, const Eigen::VectorXd& weights = {},
                            const CloseChainOptions& options = {});

/// What a polish of a VKC state holds: the object DoFs (the task's φ, the
/// last num_object_dofs) and every pinned DoF (lower = upper: a fixed base).
std::vector<int> ObjectAndPinnedDofs(const Vkc& vkc);

}  // namespace automoma
