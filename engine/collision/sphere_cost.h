#pragma once
// Sphere collision costs with configuration gradients (DESIGN.md §3):
// spheres against a scene ESDF (static and swept between two waypoints) and
// sphere pairs of the robot against each other (self-collision), as scalar
// costs with ∇_q and as residuals with Jacobians for Gauss–Newton / LM.
//
// Smooth hinge (cuRobo's collision cost), activation distance η > 0 (m):
//            ⎧ 0             d ≤ 0
//   h(d) =   ⎨ d² / (2η)     0 < d ≤ η            h'(d) = clamp(d/η, 0, 1)
//            ⎩ d − η/2       d > η
// C¹ in d (h and h' continuous at 0 and η). η ≤ 0 gives h(d) = max(d, 0).
//
// World cost. For sphere s (centre c_s = p_WoS_W(q), radius r_s, both from
// sphere_model.h) and the ESDF φ (m, negative inside, esdf_query.h):
//   d_s = r_s + η − φ(c_s)        penetration of the η-inflated sphere,
//   C_world(q) = Σ_s h(d_s),
//   ∇_q C = Σ_s J_sᵀ ∂h/∂c_s,  ∂h/∂c_s = −h'(d_s) ∇φ(c_s),
// with J_s the 3 × n sphere Jacobian. C = 0 exactly when every sphere is
// clear of obstacles by η: φ(c_s) − r_s ≥ η.
//
// Swept cost between waypoints q0, q1 (our choice, documented here): the
// sphere centres are interpolated linearly between their two waypoint
// positions, c_s(τ) = (1−τ) c_s(q0) + τ c_s(q1), at k interior samples
// τ_j = j/(k+1), j = 1..k, and
//   C_swept(q0, q1) = Σ_j Σ_s h(r_s + η − φ(c_s(τ_j))),
//   ∂C/∂c_s(q0) = Σ_j (1−τ_j) ∂h_j/∂c,  ∂C/∂c_s(q1) = Σ_j τ_j ∂h_j/∂c.
// It needs FK only at the waypoints (which the static cost computes anyway),
// so a trajectory costs T FKs and T·S·(k+1) ESDF lookups. The chord c(τ)
// deviates from the true sphere path by O(|Δq|²·reach) (for a rotation by
// Δθ at radius ρ, the sagitta ρ(1 − cos(Δθ/2)) ≈ ρΔθ²/8: 1.2 mm for
// ρ = 1 m, Δθ = 0.1 rad); the exact continuous check (exact_checker.h)
// bounds the true motion. Samples are summed, not averaged, so a wall
// crossed between waypoints costs as much as one hit at a waypoint.
//
// Self-collision cost. For each pair p = (i, j) of the SelfCollisionModel
// with buffer b_p (self_collision.h):
//   d_p = r_i + r_j + b_p − |c_i − c_j|,   C_self(q) = Σ_p h(d_p),
//   ∂h/∂c_i = −h'(d_p) n_p,  ∂h/∂c_j = +h'(d_p) n_p,  n_p = (c_i − c_j)/|c_i − c_j|
// (the activation η only smooths the hinge here; put clearance in the
// per-link buffers). Coincident centres get a zero gradient.
//
// Configuration gradient without Jacobians (O(S + links), the default): for
// every link i, F_i = Σ ∂C/∂c_s and M_i = Σ c_s × ∂C/∂c_s over the spheres of
// i's subtree (accumulated leaf to root, parent[i] < i), then for the joint
// of link i, driven by DoF d with multiplier m, world axis a and origin o:
//   ∂C/∂q_d += m a · (M_i − o × F_i)   (revolute, continuous)
//   ∂C/∂q_d += m a · F_i               (prismatic).
// This equals Σ_s J_sᵀ ∂C/∂c_s (tests compare it with PointJacobian and
// central differences).
//
// Residual form for Gauss–Newton / Levenberg–Marquardt. Each hinge term
// becomes one residual ρ = √(2 h(d)), so that ½‖ρ‖² = C exactly:
//   ρ = d/√η (0 < d ≤ η),  ρ = √(2d − η) (d > η),  ρ = 0 (d ≤ 0);
//   ∂ρ/∂d = 1/√η, resp. 1/ρ; the Jacobian row is (∂ρ/∂d)(∂d/∂c) J.
// Inside the activation band ρ is linear in d, so GN sees the exact
// quadratic. Only active terms (d > 0) are returned: zero rows add nothing
// to JᵀJ or Jᵀρ. A world or self residual touches one waypoint, a swept
// residual two consecutive ones (block-banded normal equations, §3).
//
// Trajectory use. Per waypoint t keep a SphereWorkspace ws[t]:
// UpdateSpheres(q_t, ws[t]); zero ws[t].dcost_dc; add the kernels
// (SphereEsdfCostKernel on ws[t], SweptSphereEsdfCostKernel on ws[t],
// ws[t+1], SelfCollisionCostKernel on ws[t]); then AccumulateSphereGradient
// once per waypoint. The convenience functions below do exactly that for one
// configuration or one segment.
//
// Everything below is allocation-free (workspaces are sized once); the
// kernels take raw pointers and sizes only.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/kinematics/model.h"
#include "engine/sdf/esdf_query.h"

namespace automoma::collision {

struct SphereCostOptions {
  /// η (m): world spheres are inflated by it; the hinge is quadratic in
  /// the first η of penetration.
  double activation_distance = 0.02;
  /// k ≥ 1 interior samples per segment for the swept cost.
  int swept_samples = 4;
};

// ---------------------------------------------------------------------------
// Kernels (raw pointers; host and device).

/// h(d) and, when slope is not null, h'(d). O(1).
AUTOMOMA_HOST_DEVICE inline double SmoothHinge(double d, double eta, double* slope) {
  if (d <= 0.0) {
    if (slope != nullptr) *slope = 0.0;
    return 0.0;
  }
  if (eta <= 0.0 || d > eta) {
    if (slope != nullptr) *slope = 1.0;
    return eta > 0.0 ? d - 0.5 * eta : d;
  }
  if (slope != nullptr) *slope = d / eta;
  return 0.5 * d * d / eta;
}

/// Residual ρ = √(2h(d)) and ∂ρ/∂d (0 for d ≤ 0). O(1).
AUTOMOMA_HOST_DEVICE inline double HingeResidual(double d, double eta, double* drho_dd) {
  if (d <= 0.0) {
    *drho_dd = 0.0;
    return 0.0;
  }
  if (eta > 0.0 && d <= eta) {
    const double s = 1.0 / std::sqrt(eta);
    *drho_dd = s;
    return d * s;
  }
  const double rho = std::sqrt(eta > 0.0 ? 2.0 * d - eta : 2.0 * d);
  *drho_dd = 1.0 / rho;
  return rho;
}

/// Σ_s h(r_s + η − φ(c_s)) over S spheres (centers 3S, radius S). When
/// sphere_cost is not null it receives each term (S); when dcost_dc is not
/// null, ∂h/∂c_s is ADDED to dcost_dc[3s..3s+2]. O(S) ESDF lookups.
AUTOMOMA_HOST_DEVICE inline double SphereEsdfCostKernel(const sdf::EsdfView& esdf,
                                                        const double* centers, const double* radius,
                                                        int num_spheres, double eta,
                                                        double* sphere_cost, double* dcost_dc) {
  double total = 0.0;
  for (int s = 0; s < num_spheres; ++s) {
    const double* c = centers + 3 * s;
    double g[3];
    const double phi = sdf::EsdfDistance(esdf, c[0], c[1], c[2], dcost_dc != nullptr ? g : nullptr);
    double slope = 0.0;
    const double h = SmoothHinge(radius[s] + eta - phi, eta, &slope);
    total += h;
    if (sphere_cost != nullptr) sphere_cost[s] = h;
    if (dcost_dc != nullptr && slope != 0.0) {
      for (int a = 0; a < 3; ++a) dcost_dc[3 * s + a] -= slope * g[a];
    }
  }
  return total;
}

/// The swept cost of one segment (see the header comment) for centres c0
/// (at q0) and c1 (at q1), k ≥ 1 interior samples. ∂C/∂c0 and ∂C/∂c1 are
/// ADDED to dcost_dc0 / dcost_dc1 when not null. O(S·k) ESDF lookups.
AUTOMOMA_HOST_DEVICE inline double SweptSphereEsdfCostKernel(const sdf::EsdfView& esdf,
                                                             const double* c0, const double* c1,
                                                             const double* radius, int num_spheres,
                                                             double eta, int k, double* dcost_dc0,
                                                             double* dcost_dc1) {
  double total = 0.0;
  const bool grad = dcost_dc0 != nullptr || dcost_dc1 != nullptr;
  for (int s = 0; s < num_spheres; ++s) {
    for (int j = 1; j <= k; ++j) {
      const double tau = static_cast<double>(j) / (k + 1);
      double p[3], g[3];
      for (int a = 0; a < 3; ++a) p[a] = (1.0 - tau) * c0[3 * s + a] + tau * c1[3 * s + a];
      const double phi = sdf::EsdfDistance(esdf, p[0], p[1], p[2], grad ? g : nullptr);
      double slope = 0.0;
      total += SmoothHinge(radius[s] + eta - phi, eta, &slope);
      if (!grad || slope == 0.0) continue;
      for (int a = 0; a < 3; ++a) {
        if (dcost_dc0 != nullptr) dcost_dc0[3 * s + a] -= (1.0 - tau) * slope * g[a];
        if (dcost_dc1 != nullptr) dcost_dc1[3 * s + a] -= tau * slope * g[a];
      }
    }
  }
  return total;
}

/// Σ_p h(r_i + r_j + b_p − |c_i − c_j|) over P pairs (pair_a, pair_b sphere
/// indices, pair_buffer b_p). ∂h/∂c is ADDED to dcost_dc when not null. O(P).
AUTOMOMA_HOST_DEVICE inline double SelfCollisionCostKernel(const int* pair_a, const int* pair_b,
                                                           const double* pair_buffer, int num_pairs,
                                                           const double* centers,
                                                           const double* radius, double eta,
                                                           double* dcost_dc) {
  double total = 0.0;
  for (int p = 0; p < num_pairs; ++p) {
    const int i = pair_a[p], j = pair_b[p];
    const double reach = radius[i] + radius[j] + pair_buffer[p];
    const double dx = centers[3 * i] - centers[3 * j], dy = centers[3 * i + 1] - centers[3 * j + 1],
                 dz = centers[3 * i + 2] - centers[3 * j + 2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 >= reach * reach) continue;  // d ≤ 0: no cost (cheap reject)
    const double dist = std::sqrt(d2);
    double slope = 0.0;
    total += SmoothHinge(reach - dist, eta, &slope);
    if (dcost_dc == nullptr || slope == 0.0 || dist < 1e-12) continue;
    const double f = slope / dist;
    dcost_dc[3 * i] -= f * dx, dcost_dc[3 * i + 1] -= f * dy, dcost_dc[3 * i + 2] -= f * dz;
    dcost_dc[3 * j] += f * dx, dcost_dc[3 * j + 1] += f * dy, dcost_dc[3 * j + 2] += f * dz;
  }
  return total;
}

// ---------------------------------------------------------------------------
// Configuration gradients.

/// grad_q += Σ_s J_sᵀ ws.dcost_dc[s] by the subtree accumulation of the
/// header comment, from ws.data (FK done) and ws.centers_W. grad: size
/// model.num_dofs (assert). O(S + links), no allocation.
void AccumulateSphereGradient(const Model& model, const SphereModel& spheres, SphereWorkspace& ws,
                              Eigen::Ref<Eigen::VectorXd> grad);

// ---------------------------------------------------------------------------
// One configuration / one segment. Each overwrites ws (FK, centres,
// dcost_dc) and, where given, sets grad (size num_dofs, not resized).

/// C_world(q). O(links + S).
double SphereEsdfCost(const Model& model, const SphereModel& spheres, const sdf::EsdfView& esdf,
                      const SphereCostOptions& options, const Eigen::Ref<const Eigen::VectorXd>& q,
                      SphereWorkspace& ws);
/// C_world(q) and grad = ∇_q C_world.
double SphereEsdfCost(const Model& model, const SphereModel& spheres, const sdf::EsdfView& esdf,
                      const SphereCostOptions& options, const Eigen::Ref<const Eigen::VectorXd>& q,
                      SphereWorkspace& ws, Eigen::Ref<Eigen::VectorXd> grad);

/// C_swept(q0, q1) and ∇_{q0}, ∇_{q1} (only the swept term; add the static
/// costs of the waypoints separately). ws0 ← q0, ws1 ← q1. O(links + S·k).
double SweptSphereEsdfCost(const Model& model, const SphereModel& spheres,
                           const sdf::EsdfView& esdf, const SphereCostOptions& options,
                           const Eigen::Ref<const Eigen::VectorXd>& q0,
                           const Eigen::Ref<const Eigen::VectorXd>& q1, SphereWorkspace& ws0,
                           SphereWorkspace& ws1, Eigen::Ref<Eigen::VectorXd> grad0,
                           Eigen::Ref<Eigen::VectorXd> grad1);

/// C_self(q) and grad = ∇_q C_self. O(links + P).
double SelfCollisionCost(const Model& model, const SphereModel& spheres,
                         const SelfCollisionModel& self, const SphereCostOptions& options,
                         const Eigen::Ref<const Eigen::VectorXd>& q, SphereWorkspace& ws,
                         Eigen::Ref<Eigen::VectorXd> grad);

/// Penetration of the deepest self-collision pair, max_p d_p (m; ≤ 0 when
/// free), and its pair index in *pair (may be null; −1 with no pairs).
/// Uses ws.centers_W (call UpdateSpheres first). O(P).
double MaxSelfPenetration(const SphereModel& spheres, const SelfCollisionModel& self,
                          const SphereWorkspace& ws, int* pair = nullptr);

/// Clearance of the worst world sphere, min_s φ(c_s) − r_s (m), and its
/// index in *sphere (may be null). Uses ws.centers_W. O(S).
double MinSphereClearance(const SphereModel& spheres, const sdf::EsdfView& esdf,
                          const SphereWorkspace& ws, int* sphere = nullptr);

// ---------------------------------------------------------------------------
// Residual form (see the header comment). Each returns the number m of
// active terms (d > 0) and writes the first min(m, capacity) of them:
// residual[i], Jacobian row i (J.row(i), num_dofs columns) and, if `index`
// is not null, the term's index (sphere s, pair p, or s·k + (j−1) for swept
// sample j). capacity = residual.size(); J needs ≥ capacity rows (assert).
// Rows at and beyond min(m, capacity) are left untouched.

/// World residuals at q (capacity S suffices). O(links + S·depth).
int SphereEsdfResiduals(const Model& model, const SphereModel& spheres, const sdf::EsdfView& esdf,
                        const SphereCostOptions& options,
                        const Eigen::Ref<const Eigen::VectorXd>& q, SphereWorkspace& ws,
                        Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> J,
                        int* index = nullptr);

/// Swept residuals of one segment, Jacobian blocks J0 = ∂ρ/∂q0 and J1 =
/// ∂ρ/∂q1 (capacity S·k suffices). O(links + S·k·depth).
int SweptSphereEsdfResiduals(const Model& model, const SphereModel& spheres,
                             const sdf::EsdfView& esdf, const SphereCostOptions& options,
                             const Eigen::Ref<const Eigen::VectorXd>& q0,
                             const Eigen::Ref<const Eigen::VectorXd>& q1, SphereWorkspace& ws0,
                             SphereWorkspace& ws1, Eigen::Ref<Eigen::VectorXd> residual,
                             Eigen::Ref<Eigen::MatrixXd> J0, Eigen::Ref<Eigen::MatrixXd> J1,
                             int* index = nullptr);

/// Self-collision residuals at q (capacity P suffices; usually far fewer
/// are active). O(links + P + m·depth).
int SelfCollisionResiduals(const Model& model, const SphereModel& spheres,
                           const SelfCollisionModel& self, const SphereCostOptions& options,
                           const Eigen::Ref<const Eigen::VectorXd>& q, SphereWorkspace& ws,
                           Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> J,
                           int* index = nullptr);

}  // namespace automoma::collision
