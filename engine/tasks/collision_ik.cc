#include "engine/tasks/collision_ik.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "engine/collision/sphere_cost.h"
#include "engine/common/random.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik_cluster.h"
#include "engine/sdf/esdf_query.h"
#include "engine/tasks/planner.h"

namespace automoma::tasks {
namespace {

struct IkSphereWorkspace final : IkCostTerm::Workspace {
  IkSphereWorkspace(const Model& model, int num_spheres)
      : centers(3 * static_cast<size_t>(num_spheres)),
        J(6, model.num_dofs),
        overflow(model.num_dofs) {}
  std::vector<double> centers;
  Matrix6Xd J;
  Eigen::VectorXd overflow;  // Σ ρ ∂ρ/∂x of the rows folded into the last one
};

// Packs active residuals ρ_k (gradient g_k = ∂ρ_k/∂x) into R rows: rows
// 0..R−2 take the first active terms, the last row takes
// √(Σ_{rest} ρ_k²) with gradient Σ ρ_k g_k / √(Σ ρ_k²) (½‖r‖² unchanged).
class RowPacker {
 public:
  RowPacker(Eigen::Ref<Eigen::VectorXd>& residual, Eigen::Ref<Eigen::MatrixXd>* jacobian,
            IkSphereWorkspace& ws)
      : r_(residual), J_(jacobian), ws_(ws), rows_(static_cast<int>(residual.size())) {
    r_.setZero();
    if (J_ != nullptr) J_->setZero();
    ws_.overflow.setZero();
  }
  // Adds ρ; `add_gradient(scale, row_or_overflow)` must add scale·∂ρ/∂x.
  template <typename AddGradient>
  void Add(double rho, AddGradient&& add_gradient) {
    if (next_ < rows_ - 1) {
      r_[next_] = rho;
      if (J_ != nullptr) {
        auto row = J_->row(next_);
        add_gradient(1.0, row);
      }
      ++next_;
      return;
    }
    overflow_sq_ += rho * rho;
    if (J_ != nullptr) {
      auto v = ws_.overflow.transpose();
      add_gradient(rho, v);
    }
  }
  void Finish() {
    if (rows_ == 0 || overflow_sq_ == 0.0) return;
    const double r = std::sqrt(overflow_sq_);
    r_[rows_ - 1] = r;
    if (J_ != nullptr) J_->row(rows_ - 1) = ws_.overflow.transpose() / r;
  }

 private:
  Eigen::Ref<Eigen::VectorXd>& r_;
  Eigen::Ref<Eigen::MatrixXd>* J_;
  IkSphereWorkspace& ws_;
  int rows_;
  int next_ = 0;
  double overflow_sq_ = 0.0;
};

// row += uᵀ J_s, J_s the linear rows of the point Jacobian at sphere s.
template <typename Row>
void AddRow(const Model& model, const collision::SphereModel& sp, const Data& data, int s,
            const Eigen::Vector3d& u, Matrix6Xd& J, Row& row) {
  const Eigen::Vector3d p(sp.center_L[3 * s], sp.center_L[3 * s + 1], sp.center_L[3 * s + 2]);
  PointJacobian(model, data, sp.link[s], p, J);
  row.noalias() += u.transpose() * J.topRows<3>();
}

std::string PairName(const collision::CheckResult& c) {
  const collision::GeometryPair& p = c.pair;
  return absl::StrCat(p.link_a_name, " vs ", p.self ? "link " : "world ", p.name_b);
}

}  // namespace

// The IK form of the clearance rows (collision_terms.cc): one hinge row per
// active sphere s against d(c) with gradient ∇d, packed into the cost's
// fixed rows. The world and floor costs.
template <typename Clearance>
void EvaluateIkSphereClearance(const Model& model, const Data& data, IkSphereWorkspace& ws,
                               const collision::SphereModel& sp, const std::vector<int>& indices,
                               const CollisionTermOptions& options, Clearance clearance,
                               Eigen::Ref<Eigen::VectorXd> residual,
                               Eigen::Ref<Eigen::MatrixXd>* jacobian) {
  collision::ComputeSphereCenters(sp, data, ws.centers.data());
  RowPacker pack(residual, jacobian, ws);
  const double eta = options.activation_distance;
  for (const int s : indices) {
    Eigen::Vector3d g;
    const double d = clearance(ws.centers.data() + 3 * s, g);
    double drho = 0.0;
    const double rho = collision::HingeResidual(sp.radius[s] + eta - d, eta, &drho);
    if (drho == 0.0) continue;
    const Eigen::Vector3d u = -options.weight * drho * g;
    pack.Add(options.weight * rho,
             [&](double scale, auto& row) { AddRow(model, sp, data, s, scale * u, ws.J, row); });
  }
  pack.Finish();
}

// ---------------------------------------------------------------------------
IkWorldCollisionCost::IkWorldCollisionCost(std::shared_ptr<const collision::SphereModel> spheres,
                                           std::shared_ptr<const sdf::Esdf> esdf,
                                           std::vector<int> world,
                                           const CollisionTermOptions& options, int rows)
    : spheres_(std::move(spheres)),
      esdf_(std::move(esdf)),
      view_(esdf_->view()),
      world_(std::move(world)),
      options_(options),
      rows_(std::max(1, std::min<int>(rows, static_cast<int>(world_.size())))) {}

std::unique_ptr<IkCostTerm::Workspace> IkWorldCollisionCost::NewWorkspace(
    const Model& model) const {
  return std::make_unique<IkSphereWorkspace>(model, spheres_->num_spheres);
}

void IkWorldCollisionCost::Evaluate(const Model& model, const Data& data,
                                    const Eigen::Ref<const Eigen::VectorXd>&, Workspace* workspace,
                                    Eigen::Ref<Eigen::VectorXd> residual,
                                    Eigen::Ref<Eigen::MatrixXd>* jacobian) const {
  auto esdf = [this](const double* c, Eigen::Vector3d& g) {
    return sdf::EsdfDistance(view_, c[0], c[1], c[2], g.data());
  };
  EvaluateIkSphereClearance(model, data, *static_cast<IkSphereWorkspace*>(workspace), *spheres_,
                            world_, options_, esdf, residual, jacobian);
}

IkFloorCollisionCost::IkFloorCollisionCost(std::shared_ptr<const collision::SphereModel> spheres,
                                           double floor_z, std::vector<int> floor,
                                           const CollisionTermOptions& options, int rows)
    : spheres_(std::move(spheres)),
      floor_z_(floor_z),
      floor_(std::move(floor)),
      options_(options),
      rows_(std::max(1, std::min<int>(rows, static_cast<int>(floor_.size())))) {}

std::unique_ptr<IkCostTerm::Workspace> IkFloorCollisionCost::NewWorkspace(
    const Model& model) const {
  return std::make_unique<IkSphereWorkspace>(model, spheres_->num_spheres);
}

void IkFloorCollisionCost::Evaluate(const Model& model, const Data& data,
                                    const Eigen::Ref<const Eigen::VectorXd>&, Workspace* workspace,
                                    Eigen::Ref<Eigen::VectorXd> residual,
                                    Eigen::Ref<Eigen::MatrixXd>* jacobian) const {
  auto plane = [this](const double* c, Eigen::Vector3d& g) {
    g = Eigen::Vector3d::UnitZ();
    return c[2] - floor_z_;
  };
  EvaluateIkSphereClearance(model, data, *static_cast<IkSphereWorkspace*>(workspace), *spheres_,
                            floor_, options_, plane, residual, jacobian);
}

IkSelfCollisionCost::IkSelfCollisionCost(std::shared_ptr<const collision::SphereModel> spheres,
                                         std::shared_ptr<const collision::SelfCollisionModel> self,
                                         const CollisionTermOptions& options, int rows)
    : spheres_(std::move(spheres)),
      self_(std::move(self)),
      options_(options),
      rows_(std::max(1, std::min(rows, self_->num_pairs()))) {}

std::unique_ptr<IkCostTerm::Workspace> IkSelfCollisionCost::NewWorkspace(const Model& model) const {
  return std::make_unique<IkSphereWorkspace>(model, spheres_->num_spheres);
}

void IkSelfCollisionCost::Evaluate(const Model& model, const Data& data,
                                   const Eigen::Ref<const Eigen::VectorXd>&, Workspace* workspace,
                                   Eigen::Ref<Eigen::VectorXd> residual,
                                   Eigen::Ref<Eigen::MatrixXd>* jacobian) const {
  auto& ws = *static_cast<IkSphereWorkspace*>(workspace);
  const collision::SphereModel& sp = *spheres_;
  const collision::SelfCollisionModel& self = *self_;
  collision::ComputeSphereCenters(sp, data, ws.centers.data());
  RowPacker pack(residual, jacobian, ws);
  const double* c = ws.centers.data();
  for (int p = 0; p < self.num_pairs(); ++p) {
    const int i = self.pair_a[p], j = self.pair_b[p];
    const double reach = sp.radius[i] + sp.radius[j] + self.pair_buffer[p];
    const Eigen::Vector3d delta(c[3 * i] - c[3 * j], c[3 * i + 1] - c[3 * j + 1],
                                c[3 * i + 2] - c[3 * j + 2]);
    const double d2 = delta.squaredNorm();
    if (d2 >= reach * reach) continue;
    const double dist = std::sqrt(d2);
    double drho = 0.0;
    const double rho = collision::HingeResidual(reach - dist, options_.activation_distance, &drho);
    if (drho == 0.0) continue;
    const Eigen::Vector3d u = dist >= 1e-12 ? Eigen::Vector3d(options_.weight * drho * delta / dist)
                                            : Eigen::Vector3d::Zero();
    pack.Add(options_.weight * rho, [&](double scale, auto& row) {
      AddRow(model, sp, data, i, -scale * u, ws.J, row);
      AddRow(model, sp, data, j, scale * u, ws.J, row);
    });
  }
  pack.Finish();
}

int MovableJointsBetween(const Model& model, int a, int b) {
  int count = 0;
  while (a != b) {
    int& deeper = a > b ? a : b;  // parent[i] < i
    if (model.joint_type[deeper] != JointType::kFixed) ++count;
    deeper = model.parent[deeper];
    if (deeper < 0) return std::numeric_limits<int>::max();
  }
  return count;
}

// ---------------------------------------------------------------------------
absl::StatusOr<IkCollisionModel> BuildIkCollisionModel(const KinematicTree& tree,
                                                       const Model& model,
                                                       const collision::SphereConfig* sphere_config,
                                                       const collision::CollisionWorld* world,
                                                       std::shared_ptr<const sdf::Esdf> esdf,
                                                       const IkCollisionModelOptions& options) {
  if (options.ik_collision_rows < 1)
    return absl::InvalidArgumentError("BuildIkCollisionModel: ik_collision_rows must be ≥ 1");
  if (!(options.collision.activation_distance > 0.0) || !(options.collision.weight > 0.0)) {
    return absl::InvalidArgumentError(
        "BuildIkCollisionModel: collision needs activation_distance > 0 and weight > 0");
  }
  if (options.always_colliding_samples < 0 || options.self_ignore_joint_distance < 0) {
    return absl::InvalidArgumentError(
        "BuildIkCollisionModel: always_colliding_samples and self_ignore_joint_distance must be ≥ "
        "0");
  }
  IkCollisionModel out;
  AUTOMOMA_ASSIGN_OR_RETURN(
      collision::SphereModel spheres,
      collision::BuildSphereModel(model, &tree, sphere_config, options.spheres));
  out.spheres = std::make_shared<const collision::SphereModel>(std::move(spheres));

  // Exact mask: adjacent + config ignores + always touching.
  collision::LinkPairMask exact_mask = collision::AdjacentLinkMask(model);
  if (sphere_config != nullptr) {
    collision::IgnoreNamedPairs(model, sphere_config->self_collision_ignore,
                                collision::IgnoreReason::kConfig, exact_mask);
  }
  if (options.always_colliding_samples > 0) {
    collision::AlwaysCollidingOptions ao;
    ao.num_samples = options.always_colliding_samples;
    collision::IgnoreAlwaysColliding(model, *out.spheres, ao, exact_mask);
  }
  // Cost mask: also near neighbours.
  collision::LinkPairMask cost_mask = exact_mask;
  if (options.self_ignore_joint_distance > 0) {
    for (int a = 0; a < model.num_links; ++a) {
      for (int b = a + 1; b < model.num_links; ++b) {
        if (!cost_mask.ignored(a, b) &&
            MovableJointsBetween(model, a, b) <= options.self_ignore_joint_distance) {
          cost_mask.Ignore(a, b, collision::IgnoreReason::kUser);
        }
      }
    }
  }
  out.self = std::make_shared<const collision::SelfCollisionModel>(
      collision::MakeSelfCollisionModel(*out.spheres, std::move(cost_mask)));

  const collision::CollisionWorld empty;
  AUTOMOMA_ASSIGN_OR_RETURN(
      collision::ExactChecker checker,
      collision::ExactChecker::Create(tree, model, world ? *world : empty, &exact_mask));
  auto shared = std::make_shared<const collision::ExactChecker>(std::move(checker));
  if (world != nullptr) out.world_checker = shared;
  out.self_checker = shared;

  out.esdf = std::move(esdf);
  if (out.esdf != nullptr && out.spheres->num_spheres > 0) {
    std::vector<int> all(out.spheres->num_spheres);
    for (int s = 0; s < out.spheres->num_spheres; ++s) all[s] = s;
    out.costs.push_back(std::make_shared<IkWorldCollisionCost>(
        out.spheres, out.esdf, std::move(all), options.collision, options.ik_collision_rows));
  }
  if (out.self->num_pairs() > 0) {
    out.costs.push_back(std::make_shared<IkSelfCollisionCost>(
        out.spheres, out.self, options.collision, options.ik_collision_rows));
  }
  return out;
}

IkCollisionModel IkCollisionModelFromPlanning(const PlanningContext& context) {
  IkCollisionModel out;
  out.spheres = context.spheres;
  out.self = context.self;
  out.esdf = context.esdf;
  out.costs = context.ik_costs;
  if (context.validation != nullptr) {
    out.world_checker = context.validation->checker;
    out.self_checker = context.validation->self_checker;
    out.floor_checker = context.validation->floor_checker;
  }
  return out;
}

bool CollidesExactly(const IkCollisionModel& collision, const Eigen::VectorXd& q, Data& data,
                     std::string* why) {
  // The two checkers may be one object (BuildIkCollisionModel): world from
  // the first, self from the second, each asked explicitly.
  collision::CheckResult c;
  if (collision.world_checker != nullptr) c = collision.world_checker->CheckWorld(q, data);
  if (!c.in_collision && collision.floor_checker != nullptr)
    c = collision.floor_checker->CheckWorld(q, data);
  if (!c.in_collision && collision.self_checker != nullptr)
    c = collision.self_checker->CheckSelf(q, data);
  if (c.in_collision && why != nullptr) *why = PairName(c);
  return c.in_collision;
}

absl::StatusOr<std::vector<IkResult>> SolveCollisionFreeIk(
    const Model& model, const Vkc* vkc, const IkCollisionModel& collision,
    std::span<const IkGoal> goals, const IkOptions& options, const StopCondition& stop,
    const CollisionIkOptions& collision_options) {
  if (vkc != nullptr && &vkc->model != &model) {
    return absl::InvalidArgumentError("SolveCollisionFreeIk: model must be vkc->model");
  }
  // Every goal carries its stream key, so a re-solve of a subset draws the
  // same seeds as the goal would in the full call.
  std::vector<IkGoal> keyed(goals.begin(), goals.end());
  for (size_t g = 0; g < keyed.size(); ++g) {
    if (keyed[g].stream_index < 0) keyed[g].stream_index = static_cast<int>(g);
  }
  auto solve = [&](std::span<const IkGoal> gs, const IkOptions& io) {
    return vkc != nullptr ? SolveVkcIk(*vkc, gs, io, stop) : SolveIk(model, gs, io, stop);
  };
  // The rounds of the header comment: which IK options each uses.
  IkOptions plain = options;
  plain.max_clusters = 0;  // clustered after the exact filter
  IkOptions with_costs = plain;
  with_costs.costs.insert(with_costs.costs.end(), collision.costs.begin(), collision.costs.end());
  IkOptions plain_all_seeds = plain;
  plain_all_seeds.enough_solutions = 0;
  plain_all_seeds.random_seed = MixSeed(options.random_seed, 23);
  std::vector<const IkOptions*> rounds;
  if (collision_options.order == CollisionIkOrder::kFilterFirst) {
    // Round 2 draws the caller's stream, as round 1 of kCostsFirst does: a
    // goal either order solves, filter-first solves too.
    rounds = {&plain, &with_costs, &plain_all_seeds};
  } else {
    rounds = {&with_costs, &plain_all_seeds};
  }
  if (collision.costs.empty()) rounds = {&plain, &plain_all_seeds};  // no costs: the filter alone

  Data data(model);
  std::vector<IkResult> results(keyed.size());
  std::vector<std::string> first_pair(results.size());
  std::vector<int> num_colliding(results.size(), 0);
  auto filter = [&](IkResult& r, size_t g) {
    std::vector<IkSolution> kept;
    for (IkSolution& s : r.solutions) {
      std::string why;
      if (CollidesExactly(collision, s.q, data, &why)) {
        ++num_colliding[g];
        if (first_pair[g].empty()) first_pair[g] = why;
      } else {
        kept.push_back(std::move(s));
      }
    }
    r.solutions = std::move(kept);
  };
  std::vector<size_t> pending(keyed.size());
  for (size_t g = 0; g < pending.size(); ++g) pending[g] = g;
  for (size_t round = 0; round < rounds.size() && !pending.empty(); ++round) {
    std::vector<IkGoal> subset;
    for (size_t g : pending) subset.push_back(keyed[g]);
    AUTOMOMA_ASSIGN_OR_RETURN(std::vector<IkResult> solved, solve(subset, *rounds[round]));
    std::vector<size_t> still;
    for (size_t k = 0; k < pending.size(); ++k) {
      const size_t g = pending[k];
      const double earlier_time = results[g].solve_time_s;
      results[g] = std::move(solved[k]);
      results[g].solve_time_s += earlier_time;
      IkResult& r = results[g];
      if (r.outcome == IkOutcome::kSuccess) filter(r, g);
      const bool retryable = r.outcome == IkOutcome::kSuccess || r.outcome == IkOutcome::kIkFail;
      if (retryable && r.solutions.empty() && !r.interrupted) still.push_back(g);
    }
    pending = std::move(still);
  }
  for (size_t g = 0; g < results.size(); ++g) {
    IkResult& r = results[g];
    if (r.outcome != IkOutcome::kSuccess) continue;
    if (r.solutions.empty()) {
      r.outcome = IkOutcome::kIkFail;
      r.message = absl::StrCat("all ", num_colliding[g],
                               " IK solutions collide (first: ", first_pair[g], ")");
      continue;
    }
    if (options.max_clusters > 0 && static_cast<int>(r.solutions.size()) > options.max_clusters) {
      Eigen::MatrixXd Q(model.num_dofs, static_cast<int>(r.solutions.size()));
      for (size_t k = 0; k < r.solutions.size(); ++k) Q.col(static_cast<int>(k)) = r.solutions[k].q;
      const JointMetric metric = options.joint_weights.size() == model.num_dofs
                                     ? JointMetric::ForModel(model, options.joint_weights)
                                     : JointMetric::ForModel(model);
      const Clustering c = KMeansPlusPlus(
          metric, Q, options.max_clusters,
          MixSeed(options.cluster_seed, static_cast<uint64_t>(keyed[g].stream_index)));
      std::vector<IkSolution> reps;
      for (size_t k = 0; k < c.representatives.size(); ++k) {
        IkSolution s = r.solutions[c.representatives[k]];
        s.cluster_size = c.cluster_size[k];
        reps.push_back(std::move(s));
      }
      r.solutions = std::move(reps);
    }
  }
  return results;
}

}  // namespace automoma::tasks
