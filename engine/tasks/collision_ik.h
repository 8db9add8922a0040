#pragma once
// Collision-aware IK (DESIGN.md §3 step 1): IK goals on a robot
// Model or a VKC with world and self collision as a soft cost, then an exact
// FCL check of every returned solution.
//
// Costs (the same sphere model as the trajopt terms of collision_terms.h,
// notation there): sphere s on link l_s with centre c_s(x) and radius r_s,
// scene ESDF φ, activation η, weight W, residual hinge ρ.
//   world: one row per active sphere of the world set,
//          r_s = W ρ(r_s + η − φ(c_s(x))),  ∂r_s/∂x = −W ρ' ∇φ(c_s)ᵀ J_s
//   self:  one row per active sphere pair p = (i, j) of a SelfCollisionModel,
//          r_p = W ρ(r_i + r_j + b_p − |c_i − c_j|),
//          ∂r_p/∂x = W ρ' n_pᵀ (J_j − J_i),  n_p = (c_i − c_j)/|c_i − c_j|
//   floor: one row per active sphere of the floor set (the half-space
//          z ≤ z_f, IkFloorCollisionCost; the planner's contexts only),
//          r_s = W ρ(r_s + η − (c_s,z − z_f)),  ∂r_s/∂x = −W ρ' e_zᵀ J_s
// IK needs a fixed residual shape (ik_cost.h), so each term has R rows
// (IkCollisionModelOptions::ik_collision_rows): rows 0..R−2 take the first
// active terms in sphere/pair order, the last row folds the rest,
//   r_{R−1} = √(Σ_rest ρ_k²),  ∂r_{R−1}/∂x = Σ_rest ρ_k ∂ρ_k/∂x / r_{R−1}
// (½‖r‖² unchanged, so LM minimizes the same cost). Inactive rows are zero.
// Because of the folded row a per-row tolerance means nothing: both terms
// are soft costs (tolerance +∞) and feasibility is decided afterwards.
//
// Rounds (SolveCollisionFreeIk). Every round solves the goals still
// without a collision-free solution, with clustering off; every unique
// solution is then checked by the exact checkers (ExactChecker::CheckWorld
// on the world checker and the floor checker when there is one, CheckSelf
// on the self checker; FCL on the real
// collision geometry, independent of the spheres) and colliding solutions
// are dropped. Order kFilterFirst (default):
//   1. plain IK (the caller's options, no costs),
//   2. IK with the model's costs appended to IkOptions::costs (the same
//      seeds: so every goal kCostsFirst solves, kFilterFirst solves too),
//   3. plain IK, every seed run (enough_solutions = 0, a third stream).
// Order kCostsFirst runs 2 (on the caller's stream) then 3. Filter-first
// is the default by measurement (bench_ik, bench/RESULTS.md "IK"): away
// from obstacles plain IK's first answers are free and the sphere costs
// (O(S + P) per evaluation) only slow the solve: 5.3× faster than
// kCostsFirst on the Franka's "anywhere" targets, 2.8× among the clutter,
// where 22.8 % of plain first answers collide. Round 3 exists because the soft
// costs act inside the activation band η, so near obstacles they can hold
// the pose error above tolerance where a plain solution is free. A goal
// still without a free solution ends kIkFail, with the message "all N IK
// solutions collide (first: <pair>)" when solutions converged but collided.
// With IkOptions::max_clusters = K > 0 the free solutions are then
// clustered by k-means++ (ik_cluster.h) into K representatives.
// Results stay deterministic for any thread count (both IK calls are).
//
// Cost: the IK solve plus, per row evaluation, O(S_w) ESDF lookups and
// O(P) pair distances, O(active · depth · n) Jacobian work; per returned
// solution one FCL world + self check (broad phase on boxes, then narrow
// phase; allocates — this is the validation path).
//
// Thread safety: the cost terms and the model are immutable; every const
// function may run concurrently.

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/ik/ik.h"
#include "engine/ik/ik_cost.h"
#include "engine/kinematics/kinematic_tree.h"
#include "engine/sdf/esdf.h"
#include "engine/tasks/collision_terms.h"

namespace automoma::tasks {

struct PlanningContext;  // planner.h

/// World ESDF cost of the header comment on the spheres `world` (indices
/// into *spheres), at most `rows` rows (≥ 1; fewer when there are fewer
/// spheres). A soft cost.
class IkWorldCollisionCost final : public IkCostTerm {
 public:
  IkWorldCollisionCost(std::shared_ptr<const collision::SphereModel> spheres,
                       std::shared_ptr<const sdf::Esdf> esdf, std::vector<int> world,
                       const CollisionTermOptions& options, int rows);
  std::string_view name() const override { return "world_collision"; }
  int num_residuals(const Model&) const override { return rows_; }
  std::unique_ptr<Workspace> NewWorkspace(const Model& model) const override;
  void Evaluate(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                Workspace* workspace, Eigen::Ref<Eigen::VectorXd> residual,
                Eigen::Ref<Eigen::MatrixXd>* jacobian) const override;

 private:
  std::shared_ptr<const collision::SphereModel> spheres_;
  std::shared_ptr<const sdf::Esdf> esdf_;
  sdf::EsdfView view_;
  std::vector<int> world_;
  CollisionTermOptions options_;
  int rows_;
};

/// Floor half-space cost (collision_terms.h, FloorCollisionTerm): per sphere
/// s of `floor` (FloorSphereIndices), ρ = W ρ_h(r_s + η − (c_s,z − z_f)),
/// gradient −W ρ_h' e_zᵀ J_s; at most `rows` rows (packed as the world
/// cost). A soft cost.
class IkFloorCollisionCost final : public IkCostTerm {
 public:
  IkFloorCollisionCost(std::shared_ptr<const collision::SphereModel> spheres, double floor_z,
                       std::vector<int> floor, const CollisionTermOptions& options, int rows);
  std::string_view name() const override { return "floor_collision"; }
  int num_residuals(const Model&) const override { return rows_; }
  std::unique_ptr<Workspace> NewWorkspace(const Model& model) const override;
  void Evaluate(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                Workspace* workspace, Eigen::Ref<Eigen::VectorXd> residual,
                Eigen::Ref<Eigen::MatrixXd>* jacobian) const override;

 private:
  std::shared_ptr<const collision::SphereModel> spheres_;
  double floor_z_;
  std::vector<int> floor_;
  CollisionTermOptions options_;
  int rows_;
};

/// Self-collision cost of the header comment over the pairs of *self, at
/// most `rows` rows. A soft cost.
class IkSelfCollisionCost final : public IkCostTerm {
 public:
  IkSelfCollisionCost(std::shared_ptr<const collision::SphereModel> spheres,
                      std::shared_ptr<const collision::SelfCollisionModel> self,
                      const CollisionTermOptions& options, int rows);
  std::string_view name() const override { return "self_collision"; }
  int num_residuals(const Model&) const override { return rows_; }
  std::unique_ptr<Workspace> NewWorkspace(const Model& model) const override;
  void Evaluate(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                Workspace* workspace, Eigen::Ref<Eigen::VectorXd> residual,
                Eigen::Ref<Eigen::MatrixXd>* jacobian) const override;

 private:
  std::shared_ptr<const collision::SphereModel> spheres_;
  std::shared_ptr<const collision::SelfCollisionModel> self_;
  CollisionTermOptions options_;
  int rows_;
};

/// Everything collision-aware IK needs for one model in one world.
struct IkCollisionModel {
  std::shared_ptr<const collision::SphereModel> spheres;
  std::shared_ptr<const collision::SelfCollisionModel> self;
  std::shared_ptr<const sdf::Esdf> esdf;  // null: no world cost (self only)
  /// The IK cost terms (world when esdf is set, self when it has pairs).
  std::vector<std::shared_ptr<const IkCostTerm>> costs;
  /// Exact checks of the returned solutions; null = that check is skipped.
  std::shared_ptr<const collision::ExactChecker> world_checker;
  std::shared_ptr<const collision::ExactChecker> self_checker;
  /// The validator's floor checker (floor elements vs the links that do not
  /// rest on the floor); null = none.
  std::shared_ptr<const collision::ExactChecker> floor_checker;
};

struct IkCollisionModelOptions {
  CollisionTermOptions collision;  // W, η (swept_samples and tolerance unused)
  int ik_collision_rows = 24;      // R of the header comment, ≥ 1
  /// Spheres for links the sphere config does not cover (the planner's
  /// defaults: covering fits); config links missing from the model are
  /// skipped (cuRobo's attached_object).
  collision::SphereModelOptions spheres = DefaultSphereOptions();
  /// Self mask of the exact check: adjacent pairs, the config's
  /// self_collision_ignore, pairs whose spheres touch in all these random
  /// samples (0 = off). The COST also ignores link pairs within
  /// self_ignore_joint_distance movable joints (fitted spheres of near
  /// neighbours overlap where the meshes do not; the planner's rule); the
  /// exact check still tests them.
  int always_colliding_samples = 300;
  int self_ignore_joint_distance = 2;

  static collision::SphereModelOptions DefaultSphereOptions() {
    collision::SphereModelOptions o;
    o.skip_unknown_config_links = true;
    o.fitter = collision::SphereFitter::kCovering;
    o.covering.max_spheres = 12;
    o.covering.max_overshoot = 0.04;
    return o;
  }
};

/// The collision model of a robot Model (fixed or mobile base) compiled from
/// `tree`: spheres from `sphere_config` (may be null: every link fitted),
/// the self mask of IkCollisionModelOptions, a world cost on every sphere
/// when `esdf` is set, and one ExactChecker (world = `world`, may be null
/// for self only; the same mask) as both checkers. Errors: InvalidArgument
/// (options), BuildSphereModel's and ExactChecker::Create's errors.
absl::StatusOr<IkCollisionModel> BuildIkCollisionModel(const KinematicTree& tree,
                                                       const Model& model,
                                                       const collision::SphereConfig* sphere_config,
                                                       const collision::CollisionWorld* world,
                                                       std::shared_ptr<const sdf::Esdf> esdf,
                                                       const IkCollisionModelOptions& options = {});

/// The VKC's collision model from a planning context (the planner's own IK
/// costs and its validator's world and self checkers).
IkCollisionModel IkCollisionModelFromPlanning(const PlanningContext& context);

/// Which round comes first (header comment, "Rounds").
enum class CollisionIkOrder { kFilterFirst, kCostsFirst };

struct CollisionIkOptions {
  CollisionIkOrder order = CollisionIkOrder::kFilterFirst;
};

/// IK with collision (header comment). `vkc` null: pose IK (SolveIk) on
/// `model`; else VKC IK (SolveVkcIk) and `model` must be vkc->model. Same
/// errors as SolveIk / SolveVkcIk.
absl::StatusOr<std::vector<IkResult>> SolveCollisionFreeIk(
    const Model& model, const Vkc* vkc, const IkCollisionModel& collision,
    std::span<const IkGoal> goals, const IkOptions& options, const StopCondition& stop = {},
    const CollisionIkOptions& collision_options = {});

/// Movable joints on the tree path between links a and b (int max when
/// they are not connected). O(depth).
int MovableJointsBetween(const Model& model, int a, int b);

/// True when q collides by the exact checkers of `collision` (world, then
/// self); `why` (may be null) gets the colliding pair.
bool CollidesExactly(const IkCollisionModel& collision, const Eigen::VectorXd& q, Data& data,
                     std::string* why = nullptr);

}  // namespace automoma::tasks
