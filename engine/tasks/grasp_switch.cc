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
absl::StatusOr<FreeHandContext> BuildTransitionWorld(
    std::shared_ptr<const Vkc> free_hand, const RobotDescription& robot, const GraspSwitchWorld& w,
    const std::map<std::string, double>& object_values, const GraspSwitchOptions& so) {
  FreeHandWorld fw;
  fw.object = w.object;
  fw.X_WO = w.X_WO;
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
                                          const Eigen::VectorXd& r_b, double sample_dt,
                                          const PlanOptions& o, const GraspSwitchOptions& so,
                                          const StopCondition& stop) {
  const PlanningContext& ctx = *tw.context;
  const Vkc& hand = *ctx.vkc;
  Transition out;
  StraightLineOptions lo;
  lo.distance = so.retreat_distance;
  lo.steps = so.retreat_steps;
  lo.tcp_approach = TcpApproachAxis(*ctx.robot);
  lo.max_ik_step = so.max_ik_step;
  AUTOMOMA_ASSIGN_OR_RETURN(StraightLine ret_a,
                            StraightTcpRetreat(hand, ctx.dof, r_a, lo, o.random_seed));
  if (!ret_a.ok) {
    out.message = "grasp A: " + ret_a.message;
    return out;
  }
  AUTOMOMA_ASSIGN_OR_RETURN(StraightLine ret_b,
                            StraightTcpRetreat(hand, ctx.dof, r_b, lo, o.random_seed + 1));
  if (!ret_b.ok) {
    out.message = "grasp B: " + ret_b.message;
    return out;
  }
  AUTOMOMA_ASSIGN_OR_RETURN(
      FreeHandMove move,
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
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandPiece p1,
                            ScaleAndValidatePiece(tw, ret_a.path, o.dt, sample_dt,
                                                  PieceRule::kGripperMayTouch, o.validation));
  AUTOMOMA_ASSIGN_OR_RETURN(
      FreeHandPiece p2,
      ScaleAndValidatePiece(tw, move.waypoints, o.dt, sample_dt, PieceRule::kStrict, o.validation));
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandPiece p3,
                            ScaleAndValidatePiece(tw, approach, o.dt, sample_dt,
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
  out.robot_samples.middleCols(c, p2.samples.cols() - 1) =
      p2.samples.rightCols(p2.samples.cols() - 1);
  c += p2.samples.cols() - 1;
  out.robot_samples.middleCols(c, p3.samples.cols() - 1) =
      p3.samples.rightCols(p3.samples.cols() - 1);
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
  if (v0.num_object_dofs < 1)
    return absl::InvalidArgumentError("PlanWithGraspSwitch: the VKC has no object DoFs");
  for (const PlanningContext* c : ctxs) {
    const Vkc& v = *c->vkc;
    bool same = v.model.dof_names == v0.model.dof_names &&
                v.num_object_dofs == v0.num_object_dofs && v.num_base_dofs == v0.num_base_dofs &&
                v.dofs.size() == v0.dofs.size();
    for (size_t i = 0; same && i < v.dofs.size(); ++i) same = v.dofs[i].sign == v0.dofs[i].sign;
    if (!same)
      return absl::InvalidArgumentError(
          "PlanWithGraspSwitch: contexts differ in their state layout");
  }
  return absl::OkStatus();
}

}  // namespace

namespace {

// One PlanWithGraspSwitch call (the header's steps): first each grasp alone
// (try_single_grasp), then per split fraction f the segments A (start → φ_mid)
// and B (φ_mid → goal) with every grasp, and a transition for each pair of
// grasps (a, b ≠ a) whose segments both succeeded, until one splices.
class GraspSwitchPlanner {
 public:
  GraspSwitchPlanner(std::span<const PlanningContext* const> ctxs, const PlanItem& item,
                     const GraspSwitchWorld& world, const PlanOptions& options,
                     const GraspSwitchOptions& so, const StopCondition& stop)
      : ctxs_(ctxs),
        item_(item),
        world_(world),
        options_(options),
        so_(so),
        stop_(stop),
        v0_(*ctxs[0]->vkc) {}

  absl::StatusOr<GraspSwitchResult> Run() {
    AUTOMOMA_ASSIGN_OR_RETURN(const bool done, TrySingleGrasps());
    if (done) return std::move(res_);
    AUTOMOMA_ASSIGN_OR_RETURN(hand_, BuildFreeHandVkc(*ctxs_[0]->robot, v0_.X_W_robot_root));
    for (const double f : so_.split_fractions) {
      if (stop_.Cancelled()) return Finish(PlanStatus::kCancelled, "cancelled");
      if (res_.transitions_tried >= so_.max_transitions) break;
      AUTOMOMA_ASSIGN_OR_RETURN(const bool spliced, TrySplit(f));
      if (spliced) return Finish(PlanStatus::kSuccess, "");
    }
    return Finish(last_status_, last_message_);
  }

  // The item's object values at the start and the goal (VKC convention).
  absl::Status CheckInputs() {
    const int m = v0_.num_object_dofs, n = v0_.num_dofs();
    if (world_.object == nullptr)
      return absl::InvalidArgumentError("PlanWithGraspSwitch: world.object is null");
    if (so_.retreat_steps < 1 || !(so_.retreat_distance >= 0.0) || so_.transition_waypoints < 3 ||
        !(so_.max_ik_step > 0.0)) {
      return absl::InvalidArgumentError("PlanWithGraspSwitch: bad GraspSwitchOptions");
    }
    for (const double f : so_.split_fractions) {
      if (!(f > 0.0 && f < 1.0)) {
        return absl::InvalidArgumentError(
            "PlanWithGraspSwitch: split fractions must lie in (0, 1)");
      }
    }
    if ((item_.start_state && item_.start_state->size() != n) ||
        (item_.goal_state && item_.goal_state->size() != n)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("PlanWithGraspSwitch: start/goal state size must be %d", n));
    }
    if (item_.start_state) {
      phi0_ = item_.start_state->tail(m);
    } else if (item_.start_object) {
      phi0_ = *item_.start_object;
    }
    if (item_.goal_state) {
      phiT_ = item_.goal_state->tail(m);
    } else if (item_.goal_object) {
      phiT_ = *item_.goal_object;
    }
    if (phi0_.size() != m || phiT_.size() != m) {
      return absl::InvalidArgumentError(
          "PlanWithGraspSwitch: the item needs a start and a goal of the object joints");
    }
    return absl::OkStatus();
  }

 private:
  GraspSwitchResult Finish(PlanStatus s, std::string message) {
    res_.plan.status = s;
    res_.plan.message = std::move(message);
    res_.plan.timings.total_s = Seconds(t0_);
    return std::move(res_);
  }

  absl::StatusOr<PlanResult> PlanOne(const PlanningContext& c, const PlanItem& it) {
    AUTOMOMA_ASSIGN_OR_RETURN(std::vector<PlanResult> r,
                              PlanTasks(c, std::span(&it, 1), options_, stop_));
    res_.plan.timings.ik_s += r[0].timings.ik_s;
    res_.plan.timings.trajopt_s += r[0].timings.trajopt_s;
    res_.plan.timings.validate_s += r[0].timings.validate_s;
    return r[0];
  }

  // True (result finished) when one grasp plans the whole item.
  absl::StatusOr<bool> TrySingleGrasps() {
    if (!so_.try_single_grasp) return false;
    for (size_t g = 0; g < ctxs_.size(); ++g) {
      AUTOMOMA_ASSIGN_OR_RETURN(PlanResult r, PlanOne(*ctxs_[g], item_));
      if (r.status == PlanStatus::kSuccess) {
        const auto timings = res_.plan.timings;
        res_.plan = std::move(r);
        res_.plan.timings = timings;
        auto [X, dt] = ValidatedSamples(res_.plan);
        res_.plan.waypoints = X;
        res_.plan.dt = dt;
        res_.plan.grasp_schedule.assign(X.cols(), static_cast<int>(g));
        res_.grasp_a = res_.grasp_b = static_cast<int>(g);
        res_ = Finish(PlanStatus::kSuccess, "");
        return true;
      }
      if (stop_.Cancelled()) {
        res_ = Finish(PlanStatus::kCancelled, "cancelled");
        return true;
      }
    }
    return false;
  }

  // Segments A and B at f with every grasp, then the transitions; true once
  // one splices into res_.
  absl::StatusOr<bool> TrySplit(double f) {
    ++res_.splits_tried;
    const Eigen::VectorXd mid = phi0_ + f * (phiT_ - phi0_);
    PlanItem ia;
    ia.start_state = item_.start_state;
    ia.start_object = item_.start_state ? std::nullopt : std::optional<Eigen::VectorXd>(phi0_);
    ia.goal_object = mid;
    PlanItem ib;
    ib.start_object = mid;
    ib.goal_state = item_.goal_state;
    ib.goal_object = item_.goal_state ? std::nullopt : std::optional<Eigen::VectorXd>(phiT_);
    std::vector<PlanResult> seg_a(ctxs_.size()), seg_b(ctxs_.size());
    bool any_a = false, any_b = false;
    for (size_t g = 0; g < ctxs_.size(); ++g) {
      AUTOMOMA_ASSIGN_OR_RETURN(seg_a[g], PlanOne(*ctxs_[g], ia));
      any_a |= seg_a[g].status == PlanStatus::kSuccess;
    }
    std::string line = absl::StrFormat("f = %.2f, φ_mid = %.3f: A", f, mid[0]);
    for (const PlanResult& r : seg_a) line += " " + std::string(PlanStatusName(r.status));
    if (!any_a) {
      res_.attempts.push_back(line);
      last_status_ = seg_a.back().status;
      last_message_ = absl::StrFormat("f = %.2f: no grasp plans segment A", f);
      return false;
    }
    for (size_t g = 0; g < ctxs_.size(); ++g) {
      AUTOMOMA_ASSIGN_OR_RETURN(seg_b[g], PlanOne(*ctxs_[g], ib));
      any_b |= seg_b[g].status == PlanStatus::kSuccess;
    }
    line += "; B";
    for (const PlanResult& r : seg_b) line += " " + std::string(PlanStatusName(r.status));
    res_.attempts.push_back(line);
    if (!any_b) {
      last_status_ = seg_b.back().status;
      last_message_ = absl::StrFormat("f = %.2f: no grasp plans segment B", f);
      return false;
    }
    return TryTransitions(f, mid, seg_a, seg_b);
  }

  absl::StatusOr<bool> TryTransitions(double f, const Eigen::VectorXd& mid,
                                      const std::vector<PlanResult>& seg_a,
                                      const std::vector<PlanResult>& seg_b) {
    const int nr = v0_.num_dofs() - v0_.num_object_dofs;
    using ObjectValues = std::map<std::string, double>;
    AUTOMOMA_ASSIGN_OR_RETURN(ObjectValues mid_values, VkcToObjectValues(v0_, mid));
    std::optional<FreeHandContext> tw;
    for (size_t a = 0; a < ctxs_.size(); ++a) {
      if (seg_a[a].status != PlanStatus::kSuccess) continue;
      for (size_t b = 0; b < ctxs_.size(); ++b) {
        if (b == a || seg_b[b].status != PlanStatus::kSuccess) continue;
        if (res_.transitions_tried >= so_.max_transitions || stop_.Cancelled()) break;
        if (!tw) {
          const auto tbuild = std::chrono::steady_clock::now();
          AUTOMOMA_ASSIGN_OR_RETURN(
              FreeHandContext built,
              BuildTransitionWorld(hand_, *ctxs_[0]->robot, world_, mid_values, so_));
          tw = std::move(built);
          res_.transition_world_s += Seconds(tbuild);
        }
        ++res_.transitions_tried;
        const auto [XA, dtA] = ValidatedSamples(seg_a[a]);
        const auto [XB, dtB] = ValidatedSamples(seg_b[b]);
        if (std::abs(dtA - dtB) > 1e-12) {
          return absl::InternalError("PlanWithGraspSwitch: segments sampled at different spacings");
        }
        const auto tstart = std::chrono::steady_clock::now();
        AUTOMOMA_ASSIGN_OR_RETURN(
            Transition tr, PlanTransition(*tw, XA.col(XA.cols() - 1).head(nr), XB.col(0).head(nr),
                                          dtA, options_, so_, stop_));
        res_.transition_s += Seconds(tstart);
        if (!tr.ok) {
          last_status_ = tr.robot_samples.cols() > 0 ? PlanStatus::kConstraintViolated
                                                     : PlanStatus::kTrajoptFail;
          last_message_ = absl::StrFormat("f = %.2f, grasps %d → %d: %s", f, a, b, tr.message);
          res_.transition_validation = tr.report;
          res_.attempts.push_back(last_message_);
          continue;
        }
        Splice(XA, XB, dtA, tr, mid, static_cast<int>(a), static_cast<int>(b), seg_a[a], seg_b[b]);
        res_.transition_context = tw->context;
        return true;
      }
    }
    return false;
  }

  // A, the transition (q_O held at φ_mid), B; shared ends once.
  void Splice(const Eigen::MatrixXd& XA, const Eigen::MatrixXd& XB, double dt, const Transition& tr,
              const Eigen::VectorXd& mid, int a, int b, const PlanResult& seg_a,
              const PlanResult& seg_b) {
    const int n = v0_.num_dofs(), m = v0_.num_object_dofs, nr = n - m;
    const Eigen::Index TA = XA.cols(), TT = tr.robot_samples.cols(), TB = XB.cols();
    Eigen::MatrixXd X(n, TA + TT - 2 + TB);
    X.leftCols(TA) = XA;
    for (Eigen::Index k = 1; k + 1 < TT; ++k) {
      X.col(TA - 1 + k).head(nr) = tr.robot_samples.col(k);
      X.col(TA - 1 + k).tail(m) = mid;
    }
    X.rightCols(TB) = XB;
    UnwrapContinuousDofs(v0_.model, X);
    res_.plan.waypoints = std::move(X);
    res_.plan.dt = dt;
    res_.plan.status = PlanStatus::kSuccess;
    res_.plan.validation = tr.report;
    res_.plan.timed.reset();
    res_.plan.num_starts = seg_a.num_starts;
    res_.plan.num_goals = seg_b.num_goals;
    res_.plan.pairs_tried = seg_a.pairs_tried + seg_b.pairs_tried;
    res_.plan.cost = seg_a.cost + seg_b.cost;
    res_.grasp_a = a;
    res_.grasp_b = b;
    res_.object_mid = mid;
    res_.transition_begin = static_cast<int>(TA - 1);
    res_.switch_index = static_cast<int>(TA - 1 + TT - 1);
    res_.plan.grasp_schedule.assign(res_.plan.waypoints.cols(), b);
    std::fill(res_.plan.grasp_schedule.begin(),
              res_.plan.grasp_schedule.begin() + res_.switch_index, a);
    res_.segment_a = seg_a;
    res_.segment_b = seg_b;
    res_.transition_validation = tr.report;
    res_.transition_touch_free = tr.touch_free;
  }

  std::span<const PlanningContext* const> ctxs_;
  const PlanItem& item_;
  const GraspSwitchWorld& world_;
  const PlanOptions& options_;
  const GraspSwitchOptions& so_;
  const StopCondition& stop_;
  const Vkc& v0_;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  Eigen::VectorXd phi0_, phiT_;
  std::shared_ptr<const Vkc> hand_;
  PlanStatus last_status_ = PlanStatus::kTrajoptFail;
  std::string last_message_ = "no split candidate";
  GraspSwitchResult res_;
};

}  // namespace

absl::StatusOr<GraspSwitchResult> PlanWithGraspSwitch(std::span<const PlanningContext* const> ctxs,
                                                      const PlanItem& item,
                                                      const GraspSwitchWorld& world,
                                                      const PlanOptions& options,
                                                      const GraspSwitchOptions& so,
                                                      const StopCondition& stop) {
  AUTOMOMA_RETURN_IF_ERROR(CheckContexts(ctxs));
  GraspSwitchPlanner planner(ctxs, item, world, options, so, stop);
  AUTOMOMA_RETURN_IF_ERROR(planner.CheckInputs());
  return planner.Run();
}

}  // namespace automoma::tasks
