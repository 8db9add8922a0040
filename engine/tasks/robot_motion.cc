#include "engine/tasks/robot_motion.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "engine/common/random.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik.h"
#include "engine/ik/ik_cluster.h"
#include "engine/tasks/collision_terms.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/geometric_path.h"
#include "engine/tasks/spline_repair.h"
#include "engine/trajopt/time_scaling.h"
#include "engine/trajopt/trajopt.h"

namespace automoma::tasks {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Largest max_spline_repairs: each repair doubles the knots (32 → 2049 at 6).
constexpr int kMaxSplineRepairs = 6;

bool IsRobotMotionContext(const PlanningContext& ctx) {
  if (ctx.vkc == nullptr || ctx.spheres == nullptr || ctx.self == nullptr ||
      ctx.validation == nullptr || ctx.robot == nullptr) {
    return false;
  }
  const Vkc& v = *ctx.vkc;
  return v.constraint == ChainConstraint::kFree && v.num_object_dofs == 0 &&
         v.object_links.size() == 1 && v.grasp_link >= 0 &&
         v.model.link_names[v.grasp_link] == kFreeHandDummyLink;
}

absl::Status CheckMotionOptions(const RobotMotionOptions& m) {
  if (!(m.geometric_time_budget_s > 0.0) || !std::isfinite(m.geometric_time_budget_s)) {
    return absl::InvalidArgumentError(
        "RobotMotionOptions.geometric_time_budget_s must be > 0 and finite");
  }
  if (m.ramp_waypoints < 1)
    return absl::InvalidArgumentError("RobotMotionOptions.ramp_waypoints must be ≥ 1");
  if (m.max_spline_repairs < 0 || m.max_spline_repairs > kMaxSplineRepairs) {
    return absl::InvalidArgumentError(absl::StrCat(
        "RobotMotionOptions.max_spline_repairs must be in [0, ", kMaxSplineRepairs, "]"));
  }
  return absl::OkStatus();
}

// The fixed-base copy of the robot VKC: base DoFs pinned at x's values
// (PinnedBaseVkc), a continuous base yaw made revolute so that its pinned
// bounds hold everywhere (the geometric planner bounds continuous DoFs by
// start ± π, not by their limits).
std::shared_ptr<const Vkc> FixedBaseVkc(const Vkc& vkc, const Eigen::VectorXd& x) {
  auto pinned = std::make_shared<Vkc>(*PinnedBaseVkc(vkc, x));
  for (int d = 0; d < vkc.num_base_dofs; ++d) {
    if (pinned->model.dof_type[d] == JointType::kContinuous)
      pinned->model.dof_type[d] = JointType::kRevolute;
  }
  return pinned;
}

// "" or why x is not a state of `model` (size, finite, limits).
std::string CheckRobotState(const Model& model, const Eigen::VectorXd& x, const char* what) {
  if (x.size() != model.num_dofs) {
    return absl::StrFormat("%s has size %d, the robot has %d DoFs", what, x.size(), model.num_dofs);
  }
  if (!x.allFinite()) return absl::StrFormat("%s is not finite", what);
  for (int i = 0; i < model.num_dofs; ++i) {
    if (x[i] < model.lower[i] - 1e-9 || x[i] > model.upper[i] + 1e-9) {
      return absl::StrFormat("%s: %s = %g outside [%g, %g]", what, model.dof_names[i], x[i],
                             model.lower[i], model.upper[i]);
    }
  }
  return "";
}

// The collision terms trajopt sees for one call. Fixed base: the spheres
// of the links only the base DoFs move (chassis, wheels, the arm's mount)
// cannot move, so their terms are constants — and where their fitted
// spheres overshoot into a nearby obstacle that the exact checker finds
// clear, a constant violation trajopt could never clear. They are left
// out (world, swept, floor terms: those spheres; self: pairs of two such
// spheres); the exact validator still checks those links at every sample.
// The terms mirror BuildPlanningContext's for a robot-only context.
std::vector<std::shared_ptr<const trajopt::ResidualTerm>> FixedBaseTerms(
    const PlanningContext& ctx) {
  const Vkc& vkc = *ctx.vkc;
  const Model& model = vkc.model;
  std::vector<char> moving(model.num_links, 0);
  for (int l = 0; l < model.num_links; ++l) {
    for (int a = l; a >= 0 && !moving[l]; a = model.parent[a])
      moving[l] = model.dof_of_link[a] >= vkc.num_base_dofs;
  }
  const collision::SphereModel& sp = *ctx.spheres;
  auto moving_only = [&](const std::vector<int>& indices) {
    std::vector<int> out;
    for (const int k : indices) {
      if (moving[sp.link[k]]) out.push_back(k);
    }
    return out;
  };
  const CollisionTermOptions& o = ctx.collision_options;
  std::vector<std::shared_ptr<const trajopt::ResidualTerm>> terms;
  if (ctx.esdf != nullptr) {
    const std::vector<int> world = moving_only(ctx.world_spheres);
    if (!world.empty()) {
      terms.push_back(std::make_shared<WorldCollisionTerm>(ctx.spheres, ctx.esdf, world, o));
      terms.push_back(std::make_shared<SweptCollisionTerm>(ctx.spheres, ctx.esdf, world, o));
    }
  }
  if (ctx.floor_z) {
    const std::vector<int> floor = moving_only(ctx.floor_spheres);
    if (!floor.empty()) {
      terms.push_back(std::make_shared<FloorCollisionTerm>(ctx.spheres, *ctx.floor_z, floor, o));
    }
  }
  auto self = std::make_shared<collision::SelfCollisionModel>(*ctx.self);
  size_t kept = 0;
  for (size_t p = 0; p < self->pair_a.size(); ++p) {
    if (!moving[sp.link[self->pair_a[p]]] && !moving[sp.link[self->pair_b[p]]]) continue;
    self->pair_a[kept] = self->pair_a[p];
    self->pair_b[kept] = self->pair_b[p];
    self->pair_buffer[kept] = self->pair_buffer[p];
    ++kept;
  }
  self->pair_a.resize(kept);
  self->pair_b.resize(kept);
  self->pair_buffer.resize(kept);
  if (kept > 0) terms.push_back(std::make_shared<SelfCollisionTerm>(ctx.spheres, self, o));
  return terms;
}

// The worst violation (m) of `terms` (span ≤ 2) at the constant
// trajectory x: what trajopt's success test sees at a fixed endpoint.
double TermsPenetration(const Vkc& vkc,
                        const std::vector<std::shared_ptr<const trajopt::ResidualTerm>>& terms,
                        const Eigen::VectorXd& x, double dt) {
  ChainWorkspace ws(vkc);
  ForwardKinematics(vkc.model, ws.data, x, vkc.X_W_robot_root);
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& term : terms) {
    if (term->span() > 2) continue;
    trajopt::BlockInput in;
    in.vkc = &vkc;
    in.num_waypoints = 3;
    in.dt = dt;
    in.first = 0;
    in.span = term->span();
    for (int k = 0; k < in.span; ++k) {
      in.x[k] = x.data();
      in.kinematics[k] = &ws;
    }
    const std::unique_ptr<trajopt::TermScratch> scratch = term->MakeScratch(vkc);
    Eigen::VectorXd residual(std::max(term->max_rows(vkc), 1));
    double violation = -std::numeric_limits<double>::infinity();
    term->Evaluate(in, scratch.get(), residual, nullptr, &violation);
    worst = std::max(worst, violation);
  }
  return worst;
}

// One item through the stages of the header comment. Every stage returns
// false once it has finished the result.
class MotionPlanner {
 public:
  MotionPlanner(const PlanningContext& ctx, const RobotMotionItem& item, int index,
                const PlanOptions& plan, const RobotMotionOptions& motion,
                const std::vector<std::shared_ptr<const trajopt::ResidualTerm>>& terms,
                const StopCondition& stop)
      : ctx_(ctx),
        terms_(terms),
        vkc_(*ctx.vkc),
        item_(item),
        o_(plan),
        m_(motion),
        stop_(stop.WithBudget(plan.time_budget_s)),
        n_(vkc_.num_dofs()),
        item_seed_(
            MixSeed(plan.random_seed,
                    static_cast<uint64_t>(item.stream_index >= 0 ? item.stream_index : index))),
        sample_dt_(plan.interpolation_dt > 0.0 ? plan.interpolation_dt
                                               : trajopt::TimeScalingOptions{}.sample_dt) {
    res_.dt = plan.dt;
    res_.num_starts = 1;
  }

  PlanResult Run() {
    if (CheckInputs() && CheckStart() && FindGoals()) Optimize();
    return std::move(res_);
  }

 private:
  bool Finish(PlanStatus status, std::string message) {
    res_.status = status;
    res_.message = std::move(message);
    res_.timings.total_s = Seconds(t0_, Clock::now());
    return false;
  }
  bool FinishStopped(std::string_view when_timed_out) {
    return stop_.Cancelled() ? Finish(PlanStatus::kCancelled, "cancelled")
                             : Finish(PlanStatus::kTimedOut, std::string(when_timed_out));
  }
  bool NotStopped(std::string_view where) {
    return !stop_.ShouldStop() ||
           FinishStopped(absl::StrCat("time budget or deadline reached ", std::string(where)));
  }

  // ---- Inputs (kInvalidInput).
  bool CheckInputs() {
    const Model& model = vkc_.model;
    if (std::string e = CheckRobotState(model, item_.start, "start"); !e.empty())
      return Finish(PlanStatus::kInvalidInput, e);
    const RobotMotionGoal& g = item_.goal;
    if (g.kind == RobotMotionGoal::Kind::kJoints) {
      if (std::string e = CheckRobotState(model, g.joints, "goal joints"); !e.empty())
        return Finish(PlanStatus::kInvalidInput, e);
      if (o_.fixed_base) {
        for (int d = 0; d < vkc_.num_base_dofs; ++d) {
          const double diff = model.dof_type[d] == JointType::kContinuous
                                  ? std::remainder(g.joints[d] - item_.start[d], 2.0 * M_PI)
                                  : g.joints[d] - item_.start[d];
          if (std::abs(diff) > 1e-6) {
            return Finish(PlanStatus::kInvalidInput,
                          absl::StrFormat("fixed_base: the goal's %s = %g differs from the "
                                          "start's %g",
                                          model.dof_names[d], g.joints[d], item_.start[d]));
          }
        }
      }
    } else {
      link_ = g.link.empty() ? vkc_.end_effector_link : model.LinkIndex(g.link);
      if (link_ < 0 || model.link_names[link_] == kFreeHandDummyLink) {
        return Finish(PlanStatus::kInvalidInput,
                      absl::StrCat("goal link '", g.link, "' is not a link of the robot"));
      }
      if (!g.X_WL.matrix().allFinite())
        return Finish(PlanStatus::kInvalidInput, "goal pose X_WL is not finite");
      const Eigen::Matrix3d R = g.X_WL.linear();
      if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
          R.determinant() < 0.0) {
        return Finish(PlanStatus::kInvalidInput, "goal pose X_WL has no rotation matrix");
      }
      int rotation_flags = 0, flags = 0;
      for (int k = 0; k < 6; ++k) {
        const double a = g.axis_mask[k];
        if (a != 0.0 && a != 1.0) {
          return Finish(PlanStatus::kInvalidInput,
                        absl::StrFormat("axis_mask[%d] = %g: each entry is 0 or 1", k, a));
        }
        mask_[k] = a == 1.0;
        flags += mask_[k];
        if (k >= 3) rotation_flags += mask_[k];
      }
      if (flags == 0) return Finish(PlanStatus::kInvalidInput, "axis_mask constrains nothing");
      if (rotation_flags == 1) {
        return Finish(PlanStatus::kInvalidInput,
                      "axis_mask with one rotation axis does not define a set of orientations "
                      "(constrain 0, 2 or 3)");
      }
    }
    const Eigen::MatrixXd& W = item_.initial_trajectory;
    if (W.size() != 0) {
      if (W.rows() != n_ || W.cols() != o_.num_waypoints) {
        return Finish(PlanStatus::kInvalidInput,
                      absl::StrFormat("initial_trajectory must be %d × %d, not %d × %d", n_,
                                      o_.num_waypoints, W.rows(), W.cols()));
      }
      if (!W.allFinite())
        return Finish(PlanStatus::kInvalidInput, "initial_trajectory is not finite");
    }
    if (o_.fixed_base && vkc_.num_base_dofs > 0) {
      pinned_ = FixedBaseVkc(vkc_, item_.start);
      validate::ValidationContext v = *ctx_.validation;
      v.vkc = pinned_.get();
      v.vkc_owner = pinned_;
      pinned_validation_ = std::make_shared<const validate::ValidationContext>(std::move(v));
    }
    return true;
  }

  const Vkc& TrajoptVkc() const { return pinned_ ? *pinned_ : vkc_; }
  const validate::ValidationContext& Validation() const {
    return pinned_validation_ ? *pinned_validation_ : *ctx_.validation;
  }

  // The collision rule of an endpoint (header, 1.): the exact checker
  // decides, both ways: −1 = collides exactly (`why` gets its report; also
  // when the spheres miss it, e.g. a contact inside a near-neighbour pair
  // the sphere mask skips), 0 = free by both, 1 = free by the exact checker
  // only (override). One exact check (~0.1 ms) per endpoint.
  int EndpointRule(const Eigen::VectorXd& x, validate::ValidationReport* why) {
    const Clock::time_point a = Clock::now();
    Data data(TrajoptVkc().model);
    validate::ValidationReport r = validate::ValidateState(Validation(), x, data, o_.validation);
    res_.timings.validate_s += Seconds(a, Clock::now());
    if (!r.valid) {
      if (why != nullptr) *why = std::move(r);
      return -1;
    }
    return SpherePenetration(ctx_, x) <= ctx_.collision_options.tolerance ? 0 : 1;
  }

  // ---- 1. Start.
  bool CheckStart() {
    validate::ValidationReport why;
    const int rule = EndpointRule(item_.start, &why);
    if (rule < 0) {
      res_.validation = why;
      return Finish(PlanStatus::kStartInCollision, "start collides: " + why.message);
    }
    res_.start_exact_override = rule == 1;
    return true;
  }

  // ---- 2. Goals.
  bool FindGoals() {
    if (!NotStopped("before the goal")) return false;
    if (item_.goal.kind == RobotMotionGoal::Kind::kJoints) {
      validate::ValidationReport why;
      const int rule = EndpointRule(item_.goal.joints, &why);
      if (rule < 0) {
        res_.validation = why;
        return Finish(PlanStatus::kGoalInCollision, "goal collides: " + why.message);
      }
      goals_.push_back({item_.goal.joints, rule == 1});
      res_.goal_exact_override = rule == 1;
    } else if (!PoseGoals()) {
      return false;
    }
    res_.num_goals = static_cast<int>(goals_.size());
    return true;
  }

  struct Goal {
    Eigen::VectorXd x;
    bool exact_override = false;
  };

  // Pose IK (header, 2.): plain IK first, the sphere costs only when no
  // answer passes the collision rule; answers clustered, nearest first.
  bool PoseGoals() {
    auto vkc_goal = MakeVkcGoal(vkc_, Eigen::VectorXd());
    if (!vkc_goal.ok())
      return Finish(PlanStatus::kInvalidInput, std::string(vkc_goal.status().message()));
    IkGoal goal = *std::move(vkc_goal);
    PoseTarget target;
    target.link = link_;
    target.X_WT = item_.goal.X_WL;
    target.mask = mask_;
    goal.poses.push_back(target);
    if (o_.fixed_base) {
      for (int d = 0; d < vkc_.num_base_dofs; ++d) goal.fixed_dofs.emplace_back(d, item_.start[d]);
    }
    goal.seeds = item_.start;
    IkOptions io;
    io.tolerance = IkTolerance::Strict();
    io.num_seeds = o_.ik_seeds + 1;  // the start + ik_seeds (perturbations, then uniform)
    io.seeds_per_wave = 8;
    io.enough_solutions = 4 * o_.ik_clusters;
    io.max_iterations = o_.ik_iterations;
    io.perturbations_per_seed = 3;
    io.seed_perturbation = 0.15;
    io.joint_weights = ctx_.dof.joint_weights;
    io.max_clusters = 0;  // filtered for collision first, then clustered below
    io.num_threads = 1;

    std::vector<Goal> feasible;
    int rejected = 0, answers = 0;
    validate::ValidationReport last_collision;
    IkOutcome outcome = IkOutcome::kIkFail;
    const Clock::time_point a = Clock::now();
    for (int round = 0; round < 2 && feasible.empty(); ++round) {
      io.costs = round == 0 ? std::vector<std::shared_ptr<const IkCostTerm>>{} : ctx_.ik_costs;
      io.random_seed = MixSeed(item_seed_, 10 + round);
      io.cluster_seed = MixSeed(item_seed_, 20 + round);
      if (round == 1) io.enough_solutions = 0;  // every seed, with the costs
      const double remaining = stop_.RemainingSeconds();
      io.time_budget_s = std::isfinite(remaining) ? std::max(remaining, 1e-6)
                                                  : std::numeric_limits<double>::infinity();
      auto r = SolveVkcIk(vkc_, {&goal, 1}, io, stop_);
      if (!r.ok()) {
        res_.timings.ik_s += Seconds(a, Clock::now());
        return Finish(PlanStatus::kInvalidInput, std::string(r.status().message()));
      }
      const IkResult& ik = (*r)[0];
      outcome = ik.outcome;
      if (ik.outcome == IkOutcome::kInvalid) {
        res_.timings.ik_s += Seconds(a, Clock::now());
        return Finish(PlanStatus::kInvalidInput, "goal IK: " + ik.message);
      }
      for (const IkSolution& s : ik.solutions) {
        ++answers;
        Eigen::VectorXd q = s.q;
        // Fixed base: the held DoFs exactly at the start's (IK wraps a
        // continuous yaw into (−π, π]).
        if (o_.fixed_base) q.head(vkc_.num_base_dofs) = item_.start.head(vkc_.num_base_dofs);
        validate::ValidationReport why;
        const int rule = EndpointRule(q, &why);
        if (rule < 0) {
          ++rejected;
          last_collision = std::move(why);
          continue;
        }
        feasible.push_back({std::move(q), rule == 1});
      }
      if (ik.interrupted) break;
    }
    res_.timings.ik_s += Seconds(a, Clock::now());
    if (feasible.empty()) {
      if (stop_.ShouldStop()) return FinishStopped("goal IK timed out");
      if (answers > 0) {
        res_.validation = last_collision;
        return Finish(PlanStatus::kGoalInCollision,
                      absl::StrFormat("all %d IK answers at the goal pose collide (last: %s)",
                                      rejected, last_collision.message));
      }
      return Finish(PlanStatus::kIkFail, absl::StrCat("no IK answer at the goal pose (",
                                                      std::string(IkOutcomeName(outcome)), ")"));
    }
    const JointMetric metric = JointMetric::ForModel(vkc_.model, ctx_.dof.joint_weights);
    if (static_cast<int>(feasible.size()) > o_.ik_clusters) {
      Eigen::MatrixXd Q(n_, static_cast<int>(feasible.size()));
      for (size_t k = 0; k < feasible.size(); ++k) Q.col(static_cast<int>(k)) = feasible[k].x;
      const Clustering c = KMeansPlusPlus(metric, Q, o_.ik_clusters, MixSeed(item_seed_, 30));
      std::vector<Goal> chosen;
      for (const int k : c.representatives) chosen.push_back(feasible[k]);
      feasible = std::move(chosen);
    }
    // Sphere-free goals first (trajopt's easier case), each group nearest
    // the start first.
    std::vector<std::pair<std::pair<bool, double>, int>> order;
    for (size_t k = 0; k < feasible.size(); ++k) {
      order.push_back({{feasible[k].exact_override, metric.Distance(item_.start, feasible[k].x)},
                       static_cast<int>(k)});
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& l, const auto& r) { return l.first < r.first; });
    for (const auto& [key, k] : order) goals_.push_back(feasible[k]);
    return true;
  }

  // ---- 3.–5.
  trajopt::TrajoptOptions TrajoptOptionsFor(const Goal& goal) const {
    trajopt::TrajoptOptions to;
    to.num_waypoints = o_.num_waypoints;
    to.dt = o_.dt;
    trajopt::SetDofVectors(ctx_.dof, to);
    to.num_seeds = o_.trajopt_seeds;
    to.lm.max_iterations = o_.trajopt_iterations;
    to.lbfgs.max_iterations = o_.trajopt_iterations;
    to.num_threads = 1;
    // Velocity/acceleration limits are met by the time scaling
    // (trajopt.h); the resampling and validation are ours (5.).
    to.time_scale = true;
    to.time_scaling.sample_dt = 0.0;
    // An endpoint the exact checker accepted where the terms see a
    // penetration A: allowed at the endpoint, ramped out over
    // ramp_waypoints (RampedCollisionTerm).
    const double tol = ctx_.collision_options.tolerance;
    const double a_start = res_.start_exact_override
                               ? TermsPenetration(TrajoptVkc(), terms_, item_.start, o_.dt)
                               : -1.0;
    const double a_goal =
        goal.exact_override ? TermsPenetration(TrajoptVkc(), terms_, goal.x, o_.dt) : -1.0;
    if (!(a_start > tol) && !(a_goal > tol)) {
      to.terms = terms_;
      return to;
    }
    const int R = m_.ramp_waypoints;
    for (const auto& term : terms_) {
      to.terms.push_back(
          std::make_shared<RampedCollisionTerm>(term, a_start > tol ? R : 0, std::max(a_start, 0.0),
                                                a_goal > tol ? R : 0, std::max(a_goal, 0.0)));
    }
    return to;
  }

  void Optimize() {
    const int tried_goals = std::min<int>(static_cast<int>(goals_.size()), o_.max_pairs);
    for (int j = 0; j < tried_goals; ++j) {
      if (!NotStopped("before trajopt")) return;
      const Eigen::MatrixXd& warm = j == 0 ? item_.initial_trajectory : Eigen::MatrixXd();
      if (!Trajopt(goals_[j], warm, MixSeed(item_seed_, 1000 + j), PlanSource::kTrajopt)) return;
    }
    if (m_.geometric_seeds) {
      for (int j = 0; j < tried_goals; ++j) {
        if (!NotStopped("before the geometric planner")) return;
        if (!Geometric(goals_[j], j)) return;
      }
    }
    if (any_trajectory_) {
      Finish(PlanStatus::kConstraintViolated, "no trajectory validated: " + res_.message);
    } else {
      Finish(PlanStatus::kTrajoptFail, "no trajectory: " + res_.message);
    }
  }

  // Trajopt to `goal` from `seed` (empty: the line); false once finished.
  bool Trajopt(const Goal& goal, const Eigen::MatrixXd& seed, uint64_t random_seed,
               PlanSource source) {
    trajopt::TrajoptOptions to = TrajoptOptionsFor(goal);
    to.random_seed = random_seed;
    trajopt::TrajoptProblem p = trajopt::TrajoptProblem::ToConfiguration(item_.start, goal.x);
    if (seed.size() != 0) {
      p.initial_trajectory = seed;
      // Fixed base: a warm start's base rows held where the start has them.
      if (pinned_) {
        for (int d = 0; d < vkc_.num_base_dofs; ++d)
          p.initial_trajectory.row(d).setConstant(item_.start[d]);
      }
    }
    ++res_.pairs_tried;
    const Clock::time_point a = Clock::now();
    auto rs = trajopt::OptimizeTrajectories(TrajoptVkc(), {&p, 1}, to, stop_);
    res_.timings.trajopt_s += Seconds(a, Clock::now());
    if (!rs.ok()) return Finish(PlanStatus::kInvalidInput, std::string(rs.status().message()));
    trajopt::TrajoptResult& r = (*rs)[0];
    switch (r.outcome) {
      case trajopt::TrajoptOutcome::kCancelled:
        return Finish(PlanStatus::kCancelled, "cancelled");
      case trajopt::TrajoptOutcome::kTimedOut:
        return Finish(PlanStatus::kTimedOut, "time budget spent in trajopt");
      case trajopt::TrajoptOutcome::kSuccess:
        break;
      default:
        if (!any_trajectory_ && res_.waypoints.size() == 0) {
          res_.waypoints = r.waypoints;
          res_.cost = r.evaluation.cost;
        }
        if (res_.message.empty()) {
          res_.message =
              absl::StrCat(std::string(trajopt::TrajoptOutcomeName(r.outcome)), " ", r.message);
        }
        return true;
    }
    any_trajectory_ = true;
    res_.waypoints = std::move(r.waypoints);
    res_.dt = o_.dt;
    res_.cost = r.evaluation.cost;
    res_.goal_exact_override = goal.exact_override;
    return Accept(res_.waypoints, o_.dt, source);
  }

  // 5.: time scaling, validation and repair of waypoints at dt; false once
  // finished (success or stop).
  bool Accept(const Eigen::MatrixXd& W, double dt, PlanSource source) {
    const Clock::time_point a = Clock::now();
    if (!o_.validate) {
      trajopt::TimeScalingOptions ts;
      ts.sample_dt = sample_dt_;
      auto t = trajopt::TimeScaleAndResample(
          W, dt, ctx_.dof.velocity_limits, ctx_.dof.acceleration_limits, ctx_.dof.jerk_limits, ts);
      res_.timings.validate_s += Seconds(a, Clock::now());
      if (!t.ok()) return Finish(PlanStatus::kInvalidInput, std::string(t.status().message()));
      for (int i = 0; i < n_; ++i) {
        t->samples.row(i) =
            t->samples.row(i).cwiseMax(vkc_.model.lower[i]).cwiseMin(vkc_.model.upper[i]);
      }
      res_.timed = *std::move(t);
      res_.source = source;
      return Finish(PlanStatus::kSuccess, "");
    }
    SplineRepairOptions ro;
    ro.sample_dt = sample_dt_;
    ro.max_repairs = m_.max_spline_repairs;
    ro.straight_fallback = true;
    auto rep = TimeScaleAndValidate(Validation(), ctx_.dof, W, dt, ro, o_.validation, stop_);
    res_.timings.validate_s += Seconds(a, Clock::now());
    if (!rep.ok()) return Finish(PlanStatus::kInvalidInput, std::string(rep.status().message()));
    res_.validation = rep->report;
    res_.spline_repairs = rep->repairs + (rep->straight_segments ? 1 : 0);
    if (rep->valid) {
      res_.timed = std::move(rep->timed);
      res_.source = source;
      return Finish(PlanStatus::kSuccess, "");
    }
    if (rep->report.stop_reason != StopReason::kNone)
      return FinishStopped("time budget spent in validation");
    res_.message = absl::StrCat(std::string(PlanSourceName(source)), ": ", rep->report.message);
    return true;
  }

  // 4.: the geometric path to `goal`, as trajopt's seed, then itself.
  bool Geometric(const Goal& goal, int j) {
    GeometricPathOptions go;
    const double remaining = stop_.RemainingSeconds();
    go.time_budget_s = std::min(m_.geometric_time_budget_s, std::max(remaining, 1e-3));
    go.seed = MixSeed(item_seed_, 2000 + j);
    go.validation = o_.validation;
    const Clock::time_point a = Clock::now();
    auto path = PlanGeometricPath(Validation(), item_.start, goal.x, go, stop_);
    res_.timings.trajopt_s += Seconds(a, Clock::now());
    if (!path.ok()) return Finish(PlanStatus::kInvalidInput, std::string(path.status().message()));
    if (!path->ok) {
      if (stop_.ShouldStop()) return FinishStopped("time budget spent in the geometric planner");
      res_.message = absl::StrCat(res_.message, "; geometric: ", path->message);
      return true;
    }
    auto seed = ResamplePath(path->path, o_.num_waypoints, ctx_.dof.joint_weights);
    if (!seed.ok()) return Finish(PlanStatus::kInvalidInput, std::string(seed.status().message()));
    if (!Trajopt(goal, *seed, MixSeed(item_seed_, 3000 + j), PlanSource::kTrajoptGeometricSeed))
      return false;
    // Trajopt could not smooth it: the path itself, at rest at every vertex.
    const Clock::time_point v = Clock::now();
    auto timed =
        TimeStraightSegments(path->path, ctx_.dof.velocity_limits, ctx_.dof.acceleration_limits,
                             ctx_.dof.jerk_limits, sample_dt_);
    if (!timed.ok()) {
      res_.timings.validate_s += Seconds(v, Clock::now());
      return Finish(PlanStatus::kInvalidInput, std::string(timed.status().message()));
    }
    for (int i = 0; i < n_; ++i) {
      timed->samples.row(i) =
          timed->samples.row(i).cwiseMax(vkc_.model.lower[i]).cwiseMin(vkc_.model.upper[i]);
    }
    timed->waypoints = timed->samples;
    any_trajectory_ = true;
    res_.goal_exact_override = goal.exact_override;
    res_.waypoints = timed->samples;
    res_.dt = timed->sample_dt;
    res_.cost = 0.0;
    res_.spline_repairs = 0;
    if (o_.validate) {
      res_.validation = validate::ValidateTrajectory(Validation(), timed->samples, timed->sample_dt,
                                                     o_.validation, stop_);
    }
    res_.timings.validate_s += Seconds(v, Clock::now());
    if (!o_.validate || res_.validation.valid) {
      res_.timed = *std::move(timed);
      res_.source = PlanSource::kGeometricPath;
      return Finish(PlanStatus::kSuccess, "");
    }
    if (res_.validation.stop_reason != StopReason::kNone)
      return FinishStopped("time budget spent in validation");
    res_.message = absl::StrCat(res_.message, "; geometric path: ", res_.validation.message);
    return true;
  }

  const PlanningContext& ctx_;
  const std::vector<std::shared_ptr<const trajopt::ResidualTerm>>& terms_;
  const Vkc& vkc_;
  const RobotMotionItem& item_;
  const PlanOptions& o_;
  const RobotMotionOptions& m_;
  const StopCondition stop_;
  const Clock::time_point t0_ = Clock::now();
  const int n_;
  const uint64_t item_seed_;
  const double sample_dt_;
  int link_ = -1;
  PoseMask mask_ = kFullPose;
  std::shared_ptr<const Vkc> pinned_;
  std::shared_ptr<const validate::ValidationContext> pinned_validation_;
  std::vector<Goal> goals_;
  bool any_trajectory_ = false;
  PlanResult res_;
};

}  // namespace

absl::StatusOr<std::shared_ptr<const PlanningContext>> BuildRobotMotionContext(
    const RobotDescription& robot, const SceneDescription* scene,
    const PlanningContextOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const Vkc> vkc,
                            BuildFreeHandVkc(robot, Eigen::Isometry3d::Identity()));
  return BuildPlanningContext(std::move(vkc), robot, scene, "", options);
}

absl::StatusOr<std::vector<PlanResult>> PlanRobotMotion(const PlanningContext& context,
                                                        std::span<const RobotMotionItem> items,
                                                        const PlanOptions& plan,
                                                        const RobotMotionOptions& motion,
                                                        const StopCondition& stop) {
  if (!IsRobotMotionContext(context)) {
    return absl::InvalidArgumentError(
        "PlanRobotMotion: not a robot-motion context (use BuildRobotMotionContext)");
  }
  AUTOMOMA_RETURN_IF_ERROR(CheckPlanOptions(plan));
  AUTOMOMA_RETURN_IF_ERROR(CheckMotionOptions(motion));
  const std::vector<std::shared_ptr<const trajopt::ResidualTerm>> terms =
      plan.fixed_base && context.vkc->num_base_dofs > 0 ? FixedBaseTerms(context)
                                                        : context.collision_terms;
  std::vector<PlanResult> results(items.size());
  ForEachItem(static_cast<int>(items.size()), plan.num_threads, [&](int k) {
    results[k] = MotionPlanner(context, items[k], k, plan, motion, terms, stop).Run();
  });
  return results;
}

}  // namespace automoma::tasks
