#include "engine/tasks/grasp_switch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"
#include "engine/common/status_macros.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/validate/validator.h"

namespace automoma::tasks {
namespace {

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

// The free-hand world at φ_mid (free_hand_motion.h).
absl::StatusOr<FreeHandContext> BuildTransitionWorld(std::shared_ptr<const Vkc> free_hand, const RobotDescription& robot,
                                                     const GraspSwitchWorld& w,
                                                     const std::map<std::string, double>& object_values,
                                                     const GraspSwitchOptions& so) {
  FreeHandWorld fw;
  fw.object = w.object;
  fw.X_W_object = w.X_W_object;
  fw.object_joint_values = object_values;
  fw.scene = w.scene;
  fw.object_element = w.object_element;
  return BuildFreeHandContext(std::move(free_hand), robot, fw, so.transition_world);
}

struct Transition {
  bool ok = false;
  std::string message;
  Eigen::MatrixXd robot_samples;  // free-hand states, spacing sample_dt
  validate::ValidationReport report;
  bool touch_free = false;  // retreat/approach valid with the gripper in the world check too
};

absl::StatusOr<Transition> PlanTransition(const FreeHandContext& tw, const Eigen::VectorXd& r_a,
                                          const Eigen::VectorXd& r_b, double sample_dt, const PlanOptions& o,
                                          const GraspSwitchOptions& so, const StopCondition& stop) {
  const PlanningContext& ctx = *tw.context;
  const Vkc& hand = *ctx.vkc;
  Transition out;
  StraightLineOptions lo;
  lo.distance = so.retreat_distance;
  lo.steps = so.retreat_steps;
  lo.tcp_approach = TcpApproachAxis(*ctx.robot);
  lo.max_ik_step = so.max_ik_step;
  AUTOMOMA_ASSIGN_OR_RETURN(StraightLine ret_a, StraightTcpRetreat(hand, ctx.dof, r_a, lo, o.random_seed));
  if (!ret_a.ok) {
    out.message = "grasp A: " + ret_a.message;
    return out;
  }
  AUTOMOMA_ASSIGN_OR_RETURN(StraightLine ret_b, StraightTcpRetreat(hand, ctx.dof, r_b, lo, o.random_seed + 1));
  if (!ret_b.ok) {
    out.message = "grasp B: " + ret_b.message;
    return out;
  }
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandMove move,
                            PlanFreeHandMove(ctx, ret_a.path.col(ret_a.path.cols() - 1),
                                             ret_b.path.col(ret_b.path.cols() - 1), so.transition_waypoints, o, stop));
  if (!move.ok) {
    out.message = "transition trajopt: " + move.message;
    return out;
  }
  // Approach of B = B's retreat reversed; the move's goal may be unwrapped in
  // yaw (nearest the start): keep its columns as they are, they end where
  // ret_b ends up to 2π on continuous DoFs, which the validator's Δ wraps.
  const Eigen::MatrixXd approach = ret_b.path.rowwise().reverse();
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandPiece p1, ScaleAndValidatePiece(tw, ret_a.path, o.dt, sample_dt,
                                                                    PieceRule::kGripperMayTouch, o.validation));
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandPiece p2, ScaleAndValidatePiece(tw, move.waypoints, o.dt, sample_dt,
                                                                    PieceRule::kStrict, o.validation));
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandPiece p3, ScaleAndValidatePiece(tw, approach, o.dt, sample_dt,
                                                                    PieceRule::kGripperMayTouch, o.validation));
  const char* names[] = {"retreat", "move", "approach"};
  const FreeHandPiece* pieces[] = {&p1, &p2, &p3};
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
  out.touch_free = p1.touch_free && p3.touch_free;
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
                                                      const GraspSwitchOptions& so, const StopCondition& stop) {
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
    AUTOMOMA_ASSIGN_OR_RETURN(std::vector<PlanResult> r, PlanTasks(c, std::span(&it, 1), options, stop));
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
      if (stop.Cancelled()) return finish(PlanStatus::kCancelled, "cancelled");
    }
  }

  AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const Vkc> hand, BuildFreeHandVkc(*ctxs[0]->robot, v0.X_W_robot_root));
  PlanStatus last_status = PlanStatus::kTrajoptFail;
  std::string last_message = "no split candidate";
  for (const double f : so.split_fractions) {
    if (stop.Cancelled()) return finish(PlanStatus::kCancelled, "cancelled");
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
    std::optional<FreeHandContext> tw;
    for (size_t a = 0; a < ctxs.size(); ++a) {
      if (seg_a[a].status != PlanStatus::kSuccess) continue;
      for (size_t b = 0; b < ctxs.size(); ++b) {
        if (b == a || seg_b[b].status != PlanStatus::kSuccess) continue;
        if (res.transitions_tried >= so.max_transitions || stop.Cancelled()) break;
        if (!tw) {
          const auto tbuild = std::chrono::steady_clock::now();
          AUTOMOMA_ASSIGN_OR_RETURN(FreeHandContext built,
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
                                                                dtA, options, so, stop));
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
        UnwrapContinuousDofs(v0.model, X);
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
