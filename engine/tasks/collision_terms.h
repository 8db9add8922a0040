#pragma once
// Collision residual terms for trajectory optimization on a VKC
// (DESIGN.md §3 "no robot/object/scene collision, no self-collision";
// trajopt/residual_term.h for the interface). They turn the sphere kernels
// of engine/collision/sphere_cost.h into trajopt::ResidualTerms that read
// the solver's forward kinematics (BlockInput::kinematics, the VKC's X_WR
// applied), so no term repeats FK.
//
// Notation (sphere_cost.h): sphere s on VKC link l_s, centre
// c_s(x) = X_WL_s(x) · p_LoS_L, radius r_s (buffer included), ESDF φ (m,
// negative inside), activation η > 0, weight W (1/√m), smooth hinge h(d) and
// its residual form ρ(d) = √(2 h(d)) (½ρ² = h):
//   ρ = d/√η (0 < d ≤ η),  ρ = √(2d − η) (d > η),  ρ = 0 (d ≤ 0).
// Every term returns only ACTIVE rows (d > 0). Jacobian rows use the
// 3 × n linear rows J_s of PointJacobian(l_s, p_LoS_L) at the waypoint.
//
// WorldCollisionTerm (span 1, one block per waypoint t, one row per active
// sphere of the world set):
//   d_s = r_s + η − φ(c_s(x_t)),      r = W ρ(d_s),
//   ∂r/∂x_t = −W ρ'(d_s) ∇φ(c_s)ᵀ J_s.
//   Violation: max_s (r_s − φ(c_s)) — penetration of the UN-inflated sphere
//   (m); passes when ≤ tolerance (default 0).
// SweptCollisionTerm (span 2, blocks t = 0..T−2; one row per active
// interior sample j = 1..k of each world sphere, τ_j = j/(k+1)):
//   p = (1−τ) c_s(x_t) + τ c_s(x_{t+1}),  d = r_s + η − φ(p),  r = W ρ(d),
//   ∂r/∂x_t = −W ρ'(d)(1−τ) ∇φ(p)ᵀ J_s(x_t),
//   ∂r/∂x_{t+1} = −W ρ'(d) τ ∇φ(p)ᵀ J_s(x_{t+1}).
//   (The chord between the two waypoint centres, sphere_cost.h explains the
//   approximation.) Violation: max (r_s − φ(p)) over samples.
// SelfCollisionTerm (span 1, one row per active sphere pair p = (i, j) of a
// SelfCollisionModel, buffer b_p):
//   d_p = r_i + r_j + b_p − |c_i − c_j|,  r = W ρ(d_p),
//   ∂r/∂x = W ρ'(d_p) n_pᵀ (J_j − J_i),  n_p = (c_i − c_j)/|c_i − c_j|
//   (zero row for coincident centres). Violation: max_p d_p (m).
// FloorCollisionTerm (span 1, one row per active sphere of its set): the
// floor as the analytic half-space z ≤ z_f (z_f = the floor's top; it is not
// in the ESDF: the base's spheres would overshoot into it),
//   d_s = r_s + η − (c_s,z(x_t) − z_f),  r = W ρ(d_s),
//   ∂r/∂x_t = −W ρ'(d_s) e_zᵀ J_s  (the z row of the point Jacobian).
//   Violation: max_s (r_s − (c_s,z − z_f)) (m). Its set is the world set
//   minus the floor-resting links' spheres (validate::FloorRestingLinks:
//   base body and wheels, a pushed object's body) and, in a kFixed VKC, the
//   object's links (a fridge door 2 cm above the floor moves by q_O only;
//   its covering spheres overshoot into the floor whatever the robot does,
//   so they are left to the exact validator, which checks them): arm, hand,
//   fingers and a carried object's links.
//
// World set. The world terms take the indices of the spheres they check
// (WorldSphereIndices): in a kFixed VKC the object's world-fixed body O' and
// everything rigidly below it never move (the chain holds them), and the
// scene ESDF leaves the manipulated object out, so those spheres are left to
// the self-collision term (robot vs. cabinet body) instead. Under kPlanar
// (a pushed chair) and kFree (a carried box) the whole object moves with the
// robot: every sphere is a world sphere.
//
// Cost per block: world O(S_w + active·depth·n); swept O(S_w·k + active·
// depth·n); self O(S + P + active·depth·n). No allocation in Evaluate.
// Terms are immutable and thread-safe; the sphere models and ESDF are held
// by shared_ptr.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/sdf/esdf.h"
#include "engine/trajopt/residual_term.h"
#include "engine/vkc/vkc.h"

namespace automoma::tasks {

struct CollisionTermOptions {
  double weight = 10.0;               // W (1/√m): r = W ρ, cost W² h
  double activation_distance = 0.02;  // η (m), > 0
  int swept_samples = 4;              // k ≥ 1 (swept term only)
  double tolerance = 0.0;             // violation allowed (m)
};

/// Indices of the spheres of `spheres` (bound to vkc.model) that can move
/// relative to the world: every sphere except, for ChainConstraint::kFixed,
/// those on O' (vkc.fixed_link) and the links rigidly below it; all of them
/// for kPlanar and kFree. O(S + links).
std::vector<int> WorldSphereIndices(const Vkc& vkc, const collision::SphereModel& spheres);

/// World ESDF term (see the header comment). `world_spheres` empty = all.
class WorldCollisionTerm final : public trajopt::ResidualTerm {
 public:
  WorldCollisionTerm(std::shared_ptr<const collision::SphereModel> spheres,
                     std::shared_ptr<const sdf::Esdf> esdf, std::vector<int> world_spheres,
                     const CollisionTermOptions& options);
  std::string_view name() const override { return "world_collision"; }
  int span() const override { return 1; }
  int max_rows(const Vkc&) const override { return static_cast<int>(world_.size()); }
  double tolerance() const override { return options_.tolerance; }
  std::unique_ptr<trajopt::TermScratch> MakeScratch(const Vkc& vkc) const override;
  int Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
               Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
               double* violation) const override;

 private:
  std::shared_ptr<const collision::SphereModel> spheres_;
  std::shared_ptr<const sdf::Esdf> esdf_;
  sdf::EsdfView view_;
  std::vector<int> world_;
  CollisionTermOptions options_;
};

/// Swept world ESDF term between consecutive waypoints.
class SweptCollisionTerm final : public trajopt::ResidualTerm {
 public:
  SweptCollisionTerm(std::shared_ptr<const collision::SphereModel> spheres,
                     std::shared_ptr<const sdf::Esdf> esdf, std::vector<int> world_spheres,
                     const CollisionTermOptions& options);
  std::string_view name() const override { return "swept_collision"; }
  int span() const override { return 2; }
  int max_rows(const Vkc&) const override {
    return static_cast<int>(world_.size()) * options_.swept_samples;
  }
  double tolerance() const override { return options_.tolerance; }
  std::unique_ptr<trajopt::TermScratch> MakeScratch(const Vkc& vkc) const override;
  int Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
               Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
               double* violation) const override;

 private:
  std::shared_ptr<const collision::SphereModel> spheres_;
  std::shared_ptr<const sdf::Esdf> esdf_;
  sdf::EsdfView view_;
  std::vector<int> world_;
  CollisionTermOptions options_;
};

/// Indices of the spheres of `world_spheres` on links that do not rest on
/// the floor (validate::FloorRestingLinks(vkc)) and, under kFixed, are not
/// object links (see the header comment): the floor term's set.
std::vector<int> FloorSphereIndices(const Vkc& vkc, const collision::SphereModel& spheres,
                                    const std::vector<int>& world_spheres);

/// Floor half-space term (see the header comment): z_f = floor_z (m).
/// `floor_spheres` are indices into *spheres (FloorSphereIndices).
class FloorCollisionTerm final : public trajopt::ResidualTerm {
 public:
  FloorCollisionTerm(std::shared_ptr<const collision::SphereModel> spheres, double floor_z,
                     std::vector<int> floor_spheres, const CollisionTermOptions& options);
  std::string_view name() const override { return "floor_collision"; }
  int span() const override { return 1; }
  int max_rows(const Vkc&) const override { return static_cast<int>(floor_.size()); }
  double tolerance() const override { return options_.tolerance; }
  std::unique_ptr<trajopt::TermScratch> MakeScratch(const Vkc& vkc) const override;
  int Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
               Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
               double* violation) const override;
  double floor_z() const { return floor_z_; }

 private:
  std::shared_ptr<const collision::SphereModel> spheres_;
  double floor_z_;
  std::vector<int> floor_;
  CollisionTermOptions options_;
};

/// Self-collision term (robot, object and robot–object sphere pairs).
class SelfCollisionTerm final : public trajopt::ResidualTerm {
 public:
  SelfCollisionTerm(std::shared_ptr<const collision::SphereModel> spheres,
                    std::shared_ptr<const collision::SelfCollisionModel> self,
                    const CollisionTermOptions& options);
  std::string_view name() const override { return "self_collision"; }
  int span() const override { return 1; }
  int max_rows(const Vkc&) const override { return self_->num_pairs(); }
  double tolerance() const override { return options_.tolerance; }
  std::unique_ptr<trajopt::TermScratch> MakeScratch(const Vkc& vkc) const override;
  int Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
               Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
               double* violation) const override;

 private:
  std::shared_ptr<const collision::SphereModel> spheres_;
  std::shared_ptr<const collision::SelfCollisionModel> self_;
  CollisionTermOptions options_;
};

/// Endpoint ramp of any collision term (robot_motion.h: a start or goal the
/// sphere model rejects but the exact checker accepts). A fixed endpoint
/// that the spheres see penetrating by A ≥ 0 (m) cannot pass the term's
/// success test, and pulls hard on its neighbours; within R waypoints of it
/// the wrapped term is faded in. Per waypoint t (T waypoints):
///   s_start(t) = min(1, t / R_start),  s_goal(t) = min(1, (T−1−t) / R_goal)
/// (≡ 1 for an end without a ramp, R = 0), and for block f of span k
///   s = min over t ∈ [f, f+k−1] of min(s_start(t), s_goal(t)),
///   r' = s · r,  ∂r'/∂x = s · ∂r/∂x          (the weight fades: cost s²·h)
///   v' = v − max((1 − s_start) A_start, (1 − s_goal) A_goal)
/// with s_start, s_goal taken at the same minimizing waypoints as s. So the
/// endpoint's own block passes with its imagined penetration, the allowance
/// shrinks linearly to 0 at R waypoints, and from there on the term is the
/// original. The exact validator still judges the result. Span, rows,
/// tolerance and scratch are the wrapped term's; no allocation.
class RampedCollisionTerm final : public trajopt::ResidualTerm {
 public:
  /// ramp_start / ramp_goal: R (waypoints, ≥ 0; 0 = no ramp at that end);
  /// allowance_*: A (m, ≥ 0).
  RampedCollisionTerm(std::shared_ptr<const trajopt::ResidualTerm> inner, int ramp_start,
                      double allowance_start, int ramp_goal, double allowance_goal);
  std::string_view name() const override { return name_; }
  int span() const override { return inner_->span(); }
  int max_rows(const Vkc& vkc) const override { return inner_->max_rows(vkc); }
  bool Applies(int first, int num_waypoints) const override {
    return inner_->Applies(first, num_waypoints);
  }
  double tolerance() const override { return inner_->tolerance(); }
  std::unique_ptr<trajopt::TermScratch> MakeScratch(const Vkc& vkc) const override {
    return inner_->MakeScratch(vkc);
  }
  int Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
               Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
               double* violation) const override;
  /// (s, allowance) of block `first` of a T-waypoint trajectory (header).
  std::pair<double, double> Ramp(int first, int num_waypoints) const;

 private:
  std::shared_ptr<const trajopt::ResidualTerm> inner_;
  int ramp_start_, ramp_goal_;
  double allowance_start_, allowance_goal_;
  std::string name_;
};

}  // namespace automoma::tasks
