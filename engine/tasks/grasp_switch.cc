#include "engine/tasks/grasp_switch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <utility>

#include "absl/strings/str_format.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/trajopt/time_scaling.h"
#include "engine/trajopt/trajopt.h"
#include "engine/validate/collision_world.h"
#include "engine/validate/validator.h"

namespace automoma::tasks {
namespace {

bool Cancelled(const std::atomic<bool>* cancel) { return cancel != nullptr && cancel->load(); }

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The validated trajectory of a PlanTasks success: its resampled samples
// (what PlanTasks validated), else the scaled waypoints, else the optimizer's.
std::pair<Eigen::MatrixXd, double> ValidatedSamples(const PlanResult& r) {
  if (r.timed && r.timed->samples.cols() > 0) return {r.timed->samples, r.timed->sample_dt};
  if (r.timed) return {r.timed->waypoints, r.timed->dt};
  return {r.waypoints, r.dt};
}

// The robot side alone: the robot VKC with a link-only dummy object held
// by the TCP under ChainConstraint::kFree (no chain rows, no object DoFs).
absl::StatusOr<std::shared_ptr<const Vkc>> BuildFreeHandVkc(const RobotDescription& robot,
                                                             const Eigen::Isometry3d& X_W_robot_root) {
  AUTOMOMA_ASSIGN_OR_RETURN(
      KinematicTree dummy,
      LoadUrdfString("<robot name=\"grasp_switch_free_hand\"><link name=\"grasp_switch_free_hand\"/></robot>", ""));
  VkcTask task;
  task.grasp_link = "grasp_switch_free_hand";
  task.constraint = ChainConstraint::kFree;
  VkcOptions vo;
  vo.X_W_robot_root = X_W_robot_root;
  AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc, BuildVkc(MakeVkcRobot(robot), dummy, task, vo));
  return std::make_shared<const Vkc>(std::move(vkc));
}

// Links rigid with link `e` (same rigid body: no movable joint between).
std::vector<std::string> RigidWith(const Model& model, int e) {
  auto body_root = [&](int l) {
    while (l > 0 && model.dof_of_link[l] < 0) l = model.parent[l];
    return l;
  };
  const int root = body_root(e);
  std::vector<std::string> out;
  for (int l = 0; l < model.num_links; ++l) {
    if (body_root(l) == root) out.push_back(model.link_names[l]);
  }
  return out;
}

// Everything of one free-hand transition world at φ_mid.
struct TransitionWorld {
  std::shared_ptr<const PlanningContext> context;  // full world (object at φ_mid)
  std::shared_ptr<const validate::ValidationContext> gripper_free;  // gripper links out of the world check
  std::shared_ptr<const validate::SceneCollisionWorld> world;       // owned for gripper_free's checker
};

absl::StatusOr<TransitionWorld> BuildTransitionWorld(std::shared_ptr<const Vkc> free_hand, const RobotDescription& robot,
                                                     const GraspSwitchWorld& w,
                                                     const std::map<std::string, double>& object_values,
                                                     const GraspSwitchOptions& so) {
  SceneDescription scene;
  if (w.scene != nullptr) {
    scene = *w.scene;
    std::erase_if(scene.elements, [&](const SceneElement& e) { return e.name == w.object_element; });
  } else {
    scene.name = "grasp_switch_free_space";
    const Eigen::Vector3d c = w.X_W_object.translation();
    const double r = so.free_space_extent;
    scene.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(c.x() - r, c.y() - r, -0.1), Eigen::Vector3d(c.x() + r, c.y() + r, 2.3));
  }
  SceneElement e;
  e.name = w.object_element.empty() ? std::string("grasp_switch_object") : w.object_element;
  e.type = SceneElement::Type::kObject;
  e.X_WE = w.X_W_object;
  e.object = w.object;
  e.joint_values = w.object->default_joint_values;
  for (const auto& [name, value] : object_values) e.joint_values[name] = value;
  e.file = w.object->source_path;
  scene.elements.push_back(std::move(e));

  TransitionWorld out;
  AUTOMOMA_ASSIGN_OR_RETURN(out.context, BuildPlanningContext(free_hand, robot, &scene, "", so.transition_context));
  std::set<std::string> exclude;
  for (const SceneElement& el : scene.elements) {
    for (const std::string& tag : el.tags) {
      const auto& ig = so.transition_context.ignore_tags;
      if (std::find(ig.begin(), ig.end(), tag) != ig.end()) exclude.insert(el.name);
    }
  }
  AUTOMOMA_ASSIGN_OR_RETURN(validate::SceneCollisionWorld world, validate::BuildCollisionWorld(scene, exclude));
  out.world = std::make_shared<const validate::SceneCollisionWorld>(std::move(world));
  validate::ValidationContextOptions vo = so.transition_context.validation;
  for (const std::string& l : RigidWith(free_hand->model, free_hand->end_effector_link)) {
    if (l != "grasp_switch_free_hand") vo.world_excluded_links.push_back(l);
  }
  AUTOMOMA_ASSIGN_OR_RETURN(validate::ValidationContext v,
                            validate::MakeValidationContext(*free_hand, &robot, &out.world->world, vo));
  v.vkc_owner = free_hand;
  out.gripper_free = std::make_shared<const validate::ValidationContext>(std::move(v));
  return out;
}

// The straight retreat of the TCP along its −z from robot configuration r0
// (free-hand VKC state): K+1 columns, column 0 = r0. Empty on failure.
absl::StatusOr<Eigen::MatrixXd> Retreat(const Vkc& hand, const trajopt::VkcDofVectors& dof, const Eigen::VectorXd& r0,
                                        const GraspSwitchOptions& so, uint64_t seed, std::string& why) {
  Data data(hand.model);
  ForwardKinematics(hand.model, data, r0, hand.X_W_robot_root);
  const Eigen::Isometry3d X_WE0 = data.X_WL[hand.end_effector_link];
  const int K = so.retreat_steps;
  Eigen::MatrixXd path(r0.size(), K + 1);
  path.col(0) = r0;
  IkOptions io;
  io.tolerance = IkTolerance::Strict();
  io.num_seeds = 4;
  io.perturbations_per_seed = 3;
  io.seed_perturbation = 0.02;
  io.enough_solutions = 4;
  io.max_iterations = 100;
  io.joint_weights = dof.joint_weights;
  io.random_seed = seed;
  for (int k = 1; k <= K; ++k) {
    const double s = so.retreat_distance * 0.5 * (1.0 - std::cos(M_PI * k / K));
    IkGoal goal;
    PoseTarget target;
    target.link = hand.end_effector_link;
    target.X_WT = X_WE0 * Eigen::Translation3d(0.0, 0.0, -s);
    goal.poses.push_back(target);
    goal.seeds = path.col(k - 1);
    AUTOMOMA_ASSIGN_OR_RETURN(std::vector<IkResult> r, SolveIk(hand.model, std::span<const IkGoal>(&goal, 1), io));
    double best = std::numeric_limits<double>::infinity();
    for (const IkSolution& sol : r[0].solutions) {
      const double step = (sol.q - path.col(k - 1)).cwiseAbs().maxCoeff();
      if (step < best) {
        best = step;
        path.col(k) = sol.q;
      }
    }
    if (!(best <= so.max_ik_step)) {
      why = r[0].solutions.empty() ? absl::StrFormat("retreat IK failed at %.3f m", s)
                                   : absl::StrFormat("retreat IK jumps %.3f at %.3f m", best, s);
      return Eigen::MatrixXd();
    }
  }
  return path;
}

struct Piece {
  Eigen::MatrixXd samples;
  validate::ValidationReport report;
};

absl::StatusOr<Piece> ScaleAndValidate(const Eigen::MatrixXd& waypoints, const PlanningContext& ctx,
                                       const validate::ValidationContext& vctx, double dt, double sample_dt,
                                       const PlanOptions& o) {
  trajopt::TimeScalingOptions ts;
  ts.sample_dt = sample_dt;
  AUTOMOMA_ASSIGN_OR_RETURN(trajopt::TimedTrajectory t,
                            trajopt::TimeScaleAndResample(waypoints, dt, ctx.dof.velocity_limits,
                                                          ctx.dof.acceleration_limits, ctx.dof.jerk_limits, ts));
  Piece p;
  p.samples = std::move(t.samples);
  // Clamp into the limits (the spline may overshoot a bound a waypoint touches by ~1e-5), as PlanTasks does.
  for (int i = 0; i < p.samples.rows(); ++i) {
    const double lo = ctx.vkc->model.lower[i], hi = ctx.vkc->model.upper[i];
    p.samples.row(i) = p.samples.row(i).cwiseMax(lo).cwiseMin(hi);
  }
  p.report = validate::ValidateTrajectory(vctx, p.samples, sample_dt, o.validation);
  return p;
}

// Continuous DoFs (the base yaw) made continuous from column to column:
// each step wrapped into (−π, π] and accumulated (the move's goal is
// unwrapped nearest its start by trajopt, the approach starts wrapped).
void UnwrapContinuous(const Model& model, Eigen::MatrixXd& X) {
  for (int i = 0; i < model.num_dofs && i < X.rows(); ++i) {
    if (model.dof_type[i] != JointType::kContinuous) continue;
    for (Eigen::Index t = 1; t < X.cols(); ++t) {
      const double d = std::remainder(X(i, t) - X(i, t - 1), 2.0 * M_PI);
      X(i, t) = X(i, t - 1) + d;
    }
  }
}

struct Transition {
  bool ok = false;
  std::string message;
  Eigen::MatrixXd robot_samples;  // free-hand states, spacing sample_dt
  validate::ValidationReport report;
  bool touch_free = false;  // retreat/approach valid with the gripper in the world check too
};

absl::StatusOr<Transition> PlanTransition(const TransitionWorld& tw, const Eigen::VectorXd& r_a,
                                          const Eigen::VectorXd& r_b, double sample_dt, const PlanOptions& o,
                                          const GraspSwitchOptions& so, const std::atomic<bool>* cancel) {
  const PlanningContext& ctx = *tw.context;
  const Vkc& hand = *ctx.vkc;
  Transition out;
  std::string why;
  AUTOMOMA_ASSIGN_OR_RETURN(Eigen::MatrixXd ret_a, Retreat(hand, ctx.dof, r_a, so, o.random_seed, why));
  if (ret_a.cols() == 0) {
    out.message = "grasp A: " + why;
    return out;
  }
  AUTOMOMA_ASSIGN_OR_RETURN(Eigen::MatrixXd ret_b, Retreat(hand, ctx.dof, r_b, so, o.random_seed + 1, why));
  if (ret_b.cols() == 0) {
    out.message = "grasp B: " + why;
    return out;
  }
  trajopt::TrajoptOptions to;
  to.num_waypoints = so.transition_waypoints;
  to.dt = o.dt;
  trajopt::SetDofVectors(ctx.dof, to);
  to.num_seeds = std::max(o.trajopt_seeds, 1);
  to.lm.max_iterations = o.trajopt_iterations;
  to.lbfgs.max_iterations = o.trajopt_iterations;
  to.terms = ctx.collision_terms;
  to.random_seed = o.random_seed;
  to.deadline = o.deadline;
  const trajopt::TrajoptProblem problem =
      trajopt::TrajoptProblem::ToConfiguration(ret_a.col(ret_a.cols() - 1), ret_b.col(ret_b.cols() - 1));
  AUTOMOMA_ASSIGN_OR_RETURN(std::vector<trajopt::TrajoptResult> tr,
                            trajopt::OptimizeTrajectories(hand, std::span(&problem, 1), to, cancel));
  if (tr[0].outcome != trajopt::TrajoptOutcome::kSuccess) {
    out.message = "transition trajopt: " + std::string(trajopt::TrajoptOutcomeName(tr[0].outcome)) + " " + tr[0].message;
    return out;
  }
  // Approach of B = B's retreat reversed; the move's goal may be unwrapped in
  // yaw (nearest the start): keep its columns as they are, they end where
  // ret_b ends up to 2π on continuous DoFs, which the validator's Δ wraps.
  Eigen::MatrixXd approach = ret_b.rowwise().reverse();
  AUTOMOMA_ASSIGN_OR_RETURN(Piece p1, ScaleAndValidate(ret_a, ctx, *tw.gripper_free, o.dt, sample_dt, o));
  AUTOMOMA_ASSIGN_OR_RETURN(Piece p2, ScaleAndValidate(tr[0].waypoints, ctx, *ctx.validation, o.dt, sample_dt, o));
  AUTOMOMA_ASSIGN_OR_RETURN(Piece p3, ScaleAndValidate(approach, ctx, *tw.gripper_free, o.dt, sample_dt, o));
  const char* names[] = {"retreat", "move", "approach"};
  const Piece* pieces[] = {&p1, &p2, &p3};
  out.ok = true;
  out.report = p2.report;
  for (int i = 0; i < 3; ++i) {
    if (!pieces[i]->report.valid) {
      out.ok = false;
      out.report = pieces[i]->report;
      out.message = std::string("transition ") + names[i] + ": " + pieces[i]->report.message;
      break;
    }
  }
  out.touch_free = validate::ValidateTrajectory(*ctx.validation, p1.samples, sample_dt, o.validation).valid &&
                   validate::ValidateTrajectory(*ctx.validation, p3.samples, sample_dt, o.validation).valid;
  const Eigen::Index n = r_a.size();
  out.robot_samples.resize(n, p1.samples.cols() + p2.samples.cols() + p3.samples.cols() - 2);
  Eigen::Index c = 0;
  out.robot_samples.middleCols(c, p1.samples.cols()) = p1.samples;
  c += p1.samples.cols();
  out.robot_samples.middleCols(c, p2.samples.cols() - 1) = p2.samples.rightCols(p2.samples.cols() - 1);
  c += p2.samples.cols() - 1;
  out.robot_samples.middleCols(c, p3.samples.cols() - 1) = p3.samples.rightCols(p3.samples.cols() - 1);
  return out;
}

absl::Status CheckContexts(std::span<const PlanningContext* const> ctxs) {
  if (ctxs.empty()) return absl::InvalidArgumentError("PlanWithGraspSwitch: no contexts");
  for (const PlanningContext* c : ctxs) {
    if (c == nullptr || c->vkc == nullptr || c->robot == nullptr) {
      return absl::InvalidArgumentError("PlanWithGraspSwitch: null context");
    }
  }
  const Vkc& v0 = *ctxs[0]->vkc;
  if (v0.num_object_dofs < 1) return absl::InvalidArgumentError("PlanWithGraspSwitch: the VKC has no object DoFs");
  for (const PlanningContext* c : ctxs) {
    const Vkc& v = *c->vkc;
    bool same = v.model.dof_names == v0.model.dof_names && v.num_object_dofs == v0.num_object_dofs &&
                v.num_base_dofs == v0.num_base_dofs && v.dofs.size() == v0.dofs.size();
    for (size_t i = 0; same && i < v.dofs.size(); ++i) same = v.dofs[i].sign == v0.dofs[i].sign;
    if (!same) return absl::InvalidArgumentError("PlanWithGraspSwitch: contexts differ in their state layout");
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<GraspSwitchResult> PlanWithGraspSwitch(std::span<const PlanningContext* const> ctxs, const PlanItem& item,
                                                      const GraspSwitchWorld& world, const PlanOptions& options,
                                                      const GraspSwitchOptions& so, const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  AUTOMOMA_RETURN_IF_ERROR(CheckContexts(ctxs));
  if (world.object == nullptr) return absl::InvalidArgumentError("PlanWithGraspSwitch: world.object is null");
  if (so.retreat_steps < 1 || !(so.retreat_distance >= 0.0) || so.transition_waypoints < 3 || !(so.max_ik_step > 0.0)) {
    return absl::InvalidArgumentError("PlanWithGraspSwitch: bad GraspSwitchOptions");
  }
  for (const double f : so.split_fractions) {
    if (!(f > 0.0 && f < 1.0)) return absl::InvalidArgumentError("PlanWithGraspSwitch: split fractions must lie in (0, 1)");
  }
  const Vkc& v0 = *ctxs[0]->vkc;
  const int m = v0.num_object_dofs;
  const int n = v0.num_dofs();
  const int nr = n - m;
  if ((item.start_state && item.start_state->size() != n) || (item.goal_state && item.goal_state->size() != n)) {
    return absl::InvalidArgumentError(absl::StrFormat("PlanWithGraspSwitch: start/goal state size must be %d", n));
  }
  Eigen::VectorXd phi0, phiT;
  if (item.start_state) phi0 = item.start_state->tail(m);
  else if (item.start_object) phi0 = *item.start_object;
  if (item.goal_state) phiT = item.goal_state->tail(m);
  else if (item.goal_object) phiT = *item.goal_object;
  if (phi0.size() != m || phiT.size() != m) {
    return absl::InvalidArgumentError("PlanWithGraspSwitch: the item needs a start and a goal of the object joints");
  }

  GraspSwitchResult res;
  auto add_timings = [&](const PlanResult& r) {
    res.plan.timings.ik_s += r.timings.ik_s;
    res.plan.timings.trajopt_s += r.timings.trajopt_s;
    res.plan.timings.validate_s += r.timings.validate_s;
  };
  auto plan_one = [&](const PlanningContext& c, const PlanItem& it) -> absl::StatusOr<PlanResult> {
    AUTOMOMA_ASSIGN_OR_RETURN(std::vector<PlanResult> r, PlanTasks(c, std::span(&it, 1), options, cancel));
    add_timings(r[0]);
    return r[0];
  };
  auto finish = [&](PlanStatus s, std::string msg) {
    res.plan.status = s;
    res.plan.message = std::move(msg);
    res.plan.timings.total_s = Seconds(t0);
    return res;
  };

  if (so.try_single_grasp) {
    for (size_t g = 0; g < ctxs.size(); ++g) {
      AUTOMOMA_ASSIGN_OR_RETURN(PlanResult r, plan_one(*ctxs[g], item));
      if (r.status == PlanStatus::kSuccess) {
        const auto timings = res.plan.timings;
        res.plan = std::move(r);
        res.plan.timings = timings;
        auto [X, dt] = ValidatedSamples(res.plan);
        res.plan.waypoints = X;
        res.plan.dt = dt;
        res.plan.grasp_schedule.assign(X.cols(), static_cast<int>(g));
        res.grasp_a = res.grasp_b = static_cast<int>(g);
        return finish(PlanStatus::kSuccess, "");
      }
      if (Cancelled(cancel)) return finish(PlanStatus::kCancelled, "cancelled");
    }
  }

  AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const Vkc> hand, BuildFreeHandVkc(*ctxs[0]->robot, v0.X_W_robot_root));
  PlanStatus last_status = PlanStatus::kTrajoptFail;
  std::string last_message = "no split candidate";
  for (const double f : so.split_fractions) {
    if (Cancelled(cancel)) return finish(PlanStatus::kCancelled, "cancelled");
    if (res.transitions_tried >= so.max_transitions) break;
    ++res.splits_tried;
    const Eigen::VectorXd mid = phi0 + f * (phiT - phi0);
    PlanItem ia;
    ia.start_state = item.start_state;
    ia.start_object = item.start_state ? std::nullopt : std::optional<Eigen::VectorXd>(phi0);
    ia.goal_object = mid;
    PlanItem ib;
    ib.start_object = mid;
    ib.goal_state = item.goal_state;
    ib.goal_object = item.goal_state ? std::nullopt : std::optional<Eigen::VectorXd>(phiT);
    std::vector<PlanResult> seg_a(ctxs.size()), seg_b(ctxs.size());
    bool any_a = false, any_b = false;
    for (size_t g = 0; g < ctxs.size(); ++g) {
      AUTOMOMA_ASSIGN_OR_RETURN(seg_a[g], plan_one(*ctxs[g], ia));
      any_a |= seg_a[g].status == PlanStatus::kSuccess;
    }
    std::string line = absl::StrFormat("f = %.2f, φ_mid = %.3f: A", f, mid[0]);
    for (const PlanResult& r : seg_a) line += " " + std::string(PlanStatusName(r.status));
    if (!any_a) {
      res.attempts.push_back(line);
      last_status = seg_a.back().status;
      last_message = absl::StrFormat("f = %.2f: no grasp plans segment A", f);
      continue;
    }
    for (size_t g = 0; g < ctxs.size(); ++g) {
      AUTOMOMA_ASSIGN_OR_RETURN(seg_b[g], plan_one(*ctxs[g], ib));
      any_b |= seg_b[g].status == PlanStatus::kSuccess;
    }
    line += "; B";
    for (const PlanResult& r : seg_b) line += " " + std::string(PlanStatusName(r.status));
    res.attempts.push_back(line);
    if (!any_b) {
      last_status = seg_b.back().status;
      last_message = absl::StrFormat("f = %.2f: no grasp plans segment B", f);
      continue;
    }
    using ObjectValues = std::map<std::string, double>;
    AUTOMOMA_ASSIGN_OR_RETURN(ObjectValues mid_values, VkcToObjectValues(v0, mid));
    std::optional<TransitionWorld> tw;
    for (size_t a = 0; a < ctxs.size(); ++a) {
      if (seg_a[a].status != PlanStatus::kSuccess) continue;
      for (size_t b = 0; b < ctxs.size(); ++b) {
        if (b == a || seg_b[b].status != PlanStatus::kSuccess) continue;
        if (res.transitions_tried >= so.max_transitions || Cancelled(cancel)) break;
        if (!tw) {
          const auto tbuild = std::chrono::steady_clock::now();
          AUTOMOMA_ASSIGN_OR_RETURN(TransitionWorld built,
                                    BuildTransitionWorld(hand, *ctxs[0]->robot, world, mid_values, so));
          tw = std::move(built);
          res.transition_world_s += Seconds(tbuild);
        }
        ++res.transitions_tried;
        const auto [XA, dtA] = ValidatedSamples(seg_a[a]);
        const auto [XB, dtB] = ValidatedSamples(seg_b[b]);
        if (std::abs(dtA - dtB) > 1e-12) {
          return absl::InternalError("PlanWithGraspSwitch: segments sampled at different spacings");
        }
        const auto tstart = std::chrono::steady_clock::now();
        AUTOMOMA_ASSIGN_OR_RETURN(Transition tr, PlanTransition(*tw, XA.col(XA.cols() - 1).head(nr), XB.col(0).head(nr),
                                                                dtA, options, so, cancel));
        res.transition_s += Seconds(tstart);
        if (!tr.ok) {
          last_status = tr.robot_samples.cols() > 0 ? PlanStatus::kConstraintViolated : PlanStatus::kTrajoptFail;
          last_message = absl::StrFormat("f = %.2f, grasps %d → %d: %s", f, a, b, tr.message);
          res.transition_validation = tr.report;
          res.attempts.push_back(last_message);
          continue;
        }
        // Splice: A, transition (q_O held at φ_mid), B; shared ends once.
        const Eigen::Index TA = XA.cols(), TT = tr.robot_samples.cols(), TB = XB.cols();
        Eigen::MatrixXd X(n, TA + TT - 2 + TB);
        X.leftCols(TA) = XA;
        for (Eigen::Index k = 1; k + 1 < TT; ++k) {
          X.col(TA - 1 + k).head(nr) = tr.robot_samples.col(k);
          X.col(TA - 1 + k).tail(m) = mid;
        }
        X.rightCols(TB) = XB;
        UnwrapContinuous(v0.model, X);
        res.plan.waypoints = std::move(X);
        res.plan.dt = dtA;
        res.plan.status = PlanStatus::kSuccess;
        res.plan.validation = tr.report;
        res.plan.timed.reset();
        res.plan.num_starts = seg_a[a].num_starts;
        res.plan.num_goals = seg_b[b].num_goals;
        res.plan.pairs_tried = seg_a[a].pairs_tried + seg_b[b].pairs_tried;
        res.plan.cost = seg_a[a].cost + seg_b[b].cost;
        res.grasp_a = static_cast<int>(a);
        res.grasp_b = static_cast<int>(b);
        res.object_mid = mid;
        res.transition_begin = static_cast<int>(TA - 1);
        res.switch_index = static_cast<int>(TA - 1 + TT - 1);
        res.plan.grasp_schedule.assign(res.plan.waypoints.cols(), static_cast<int>(b));
        std::fill(res.plan.grasp_schedule.begin(), res.plan.grasp_schedule.begin() + res.switch_index,
                  static_cast<int>(a));
        res.segment_a = seg_a[a];
        res.segment_b = seg_b[b];
        res.transition_validation = tr.report;
        res.transition_touch_free = tr.touch_free;
        res.transition_context = tw->context;
        return finish(PlanStatus::kSuccess, "");
      }
    }
  }
  return finish(last_status, last_message);
}

}  // namespace automoma::tasks
