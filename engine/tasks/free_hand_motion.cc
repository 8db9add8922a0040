#include "engine/tasks/free_hand_motion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "absl/strings/str_format.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/trajopt/time_scaling.h"
#include "engine/trajopt/trajopt.h"

namespace automoma::tasks {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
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

absl::Status CheckLineOptions(const StraightLineOptions& o) {
  if (o.steps < 1 || !(o.distance >= 0.0) || !std::isfinite(o.distance) || !(o.max_ik_step > 0.0)) {
    return absl::InvalidArgumentError(
        "StraightLineOptions: need steps ≥ 1, distance ≥ 0, max_ik_step > 0");
  }
  return absl::OkStatus();
}

// First DoF of x outside [lower, upper] (−1: none).
int OutsideLimits(const Model& model, const Eigen::VectorXd& x) {
  for (int i = 0; i < model.num_dofs; ++i) {
    if (!std::isfinite(x[i]) || x[i] < model.lower[i] - 1e-9 || x[i] > model.upper[i] + 1e-9)
      return i;
  }
  return -1;
}

}  // namespace

absl::StatusOr<std::shared_ptr<const Vkc>> BuildFreeHandVkc(
    const RobotDescription& robot, const Eigen::Isometry3d& X_W_robot_root) {
  AUTOMOMA_ASSIGN_OR_RETURN(
      KinematicTree dummy,
      LoadUrdfString(absl::StrFormat("<robot name=\"%s\"><link name=\"%s\"/></robot>",
                                     kFreeHandDummyLink, kFreeHandDummyLink),
                     ""));
  VkcTask task;
  task.grasp_link = kFreeHandDummyLink;
  task.constraint = ChainConstraint::kFree;
  VkcOptions vo;
  vo.X_W_robot_root = X_W_robot_root;
  AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc, BuildVkc(MakeVkcRobot(robot), dummy, task, vo));
  return std::make_shared<const Vkc>(std::move(vkc));
}

absl::StatusOr<FreeHandContext> BuildFreeHandContext(std::shared_ptr<const Vkc> free_hand,
                                                     const RobotDescription& robot,
                                                     const FreeHandWorld& w,
                                                     const FreeHandContextOptions& options) {
  if (free_hand == nullptr)
    return absl::InvalidArgumentError("BuildFreeHandContext: null free-hand VKC");
  if (w.object == nullptr)
    return absl::InvalidArgumentError("BuildFreeHandContext: world.object is null");
  if (w.scene == nullptr && !(options.free_space_extent > 0.0)) {
    return absl::InvalidArgumentError("BuildFreeHandContext: free_space_extent must be > 0");
  }
  FreeHandContext out;
  SceneDescription& scene = out.scene;
  if (w.scene != nullptr) {
    scene = *w.scene;
    std::erase_if(scene.elements,
                  [&](const SceneElement& e) { return e.name == w.object_element; });
  } else {
    scene.name = "free_hand_free_space";
    const Eigen::Vector3d c = w.X_WO.translation();
    const double r = options.free_space_extent;
    scene.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(c.x() - r, c.y() - r, -0.1),
                                       Eigen::Vector3d(c.x() + r, c.y() + r, 2.3));
  }
  SceneElement e;
  e.name = w.object_element.empty() ? std::string("free_hand_object") : w.object_element;
  e.type = SceneElement::Type::kObject;
  e.X_WE = w.X_WO;
  e.object = w.object;
  e.joint_values = w.object->default_joint_values;
  for (const auto& [name, value] : w.object_joint_values) e.joint_values[name] = value;
  e.file = w.object->source_path;
  const std::string object_name = e.name;
  scene.elements.push_back(std::move(e));

  AUTOMOMA_ASSIGN_OR_RETURN(out.context,
                            BuildPlanningContext(free_hand, robot, &scene, "", options.context));
  std::set<std::string> ignored;
  for (const SceneElement& el : scene.elements) {
    for (const std::string& tag : el.tags) {
      const auto& ig = options.context.ignore_tags;
      if (std::find(ig.begin(), ig.end(), tag) != ig.end()) ignored.insert(el.name);
    }
  }
  AUTOMOMA_ASSIGN_OR_RETURN(validate::SceneCollisionWorld world,
                            validate::BuildCollisionWorld(scene, ignored));
  out.world = std::make_shared<const validate::SceneCollisionWorld>(std::move(world));
  std::set<std::string> ignored_and_object = ignored;
  ignored_and_object.insert(object_name);
  AUTOMOMA_ASSIGN_OR_RETURN(validate::SceneCollisionWorld rest,
                            validate::BuildCollisionWorld(scene, ignored_and_object));
  out.world_without_object = std::make_shared<const validate::SceneCollisionWorld>(std::move(rest));

  for (const std::string& l : RigidWith(free_hand->model, free_hand->end_effector_link)) {
    if (l != kFreeHandDummyLink) out.gripper_links.push_back(l);
  }
  // Both touch-rule validators check the floor as the strict one does:
  // against every link but those resting on it (floor_tags).
  auto with_floor = [&](const validate::SceneCollisionWorld& w) {
    validate::ValidationContextOptions o = options.context.validation;
    for (const std::string& tag : options.context.floor_tags) {
      for (std::string& name : w.ElementsTagged(scene, tag))
        o.floor_elements.push_back(std::move(name));
    }
    return o;
  };
  validate::ValidationContextOptions vo = with_floor(*out.world);
  vo.world_excluded_links.insert(vo.world_excluded_links.end(), out.gripper_links.begin(),
                                 out.gripper_links.end());
  AUTOMOMA_ASSIGN_OR_RETURN(
      validate::ValidationContext a,
      validate::MakeValidationContext(*free_hand, &robot, &out.world->world, vo));
  a.vkc_owner = free_hand;
  out.gripper_free = std::make_shared<const validate::ValidationContext>(std::move(a));
  AUTOMOMA_ASSIGN_OR_RETURN(
      validate::ValidationContext b,
      validate::MakeValidationContext(*free_hand, &robot, &out.world_without_object->world,
                                      with_floor(*out.world_without_object)));
  b.vkc_owner = free_hand;
  out.without_object = std::make_shared<const validate::ValidationContext>(std::move(b));
  return out;
}

absl::StatusOr<StraightLine> StraightTcpRetreat(const Vkc& hand, const VkcDofVectors& dof,
                                                const Eigen::VectorXd& r0,
                                                const StraightLineOptions& so, uint64_t seed) {
  AUTOMOMA_RETURN_IF_ERROR(CheckLineOptions(so));
  if (r0.size() != hand.num_dofs()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("StraightTcpRetreat: r0 has size %d, not %d", r0.size(), hand.num_dofs()));
  }
  Data data(hand.model);
  ForwardKinematics(hand.model, data, r0, hand.X_W_robot_root);
  const Eigen::Isometry3d X_WE0 = data.X_WL[hand.end_effector_link];
  const int K = so.steps;
  StraightLine out;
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
    const double s = so.distance * 0.5 * (1.0 - std::cos(M_PI * k / K));
    IkGoal goal;
    PoseTarget target;
    target.link = hand.end_effector_link;
    target.X_WT = X_WE0 * Eigen::Translation3d(-s * so.tcp_approach);
    goal.poses.push_back(target);
    goal.seeds = path.col(k - 1);
    AUTOMOMA_ASSIGN_OR_RETURN(std::vector<IkResult> r,
                              SolveIk(hand.model, std::span<const IkGoal>(&goal, 1), io));
    double best = std::numeric_limits<double>::infinity();
    for (const IkSolution& sol : r[0].solutions) {
      const double step = (sol.q - path.col(k - 1)).cwiseAbs().maxCoeff();
      if (step < best) {
        best = step;
        path.col(k) = sol.q;
      }
    }
    if (!(best <= so.max_ik_step)) {
      out.message = r[0].solutions.empty()
                        ? absl::StrFormat("retreat IK failed at %.3f m", s)
                        : absl::StrFormat("retreat IK jumps %.3f at %.3f m", best, s);
      return out;
    }
  }
  out.ok = true;
  out.path = std::move(path);
  return out;
}

absl::StatusOr<FreeHandMove> PlanFreeHandMove(const PlanningContext& ctx,
                                              const Eigen::VectorXd& from,
                                              const Eigen::VectorXd& to, int num_waypoints,
                                              const PlanOptions& o, const StopCondition& stop) {
  if (ctx.vkc == nullptr) return absl::InvalidArgumentError("PlanFreeHandMove: null VKC");
  trajopt::TrajoptOptions to_options;
  to_options.num_waypoints = num_waypoints;
  to_options.dt = o.dt;
  trajopt::SetDofVectors(ctx.dof, to_options);
  to_options.num_seeds = std::max(o.trajopt_seeds, 1);
  to_options.lm.max_iterations = o.trajopt_iterations;
  to_options.lbfgs.max_iterations = o.trajopt_iterations;
  to_options.terms = ctx.collision_terms;
  to_options.random_seed = o.random_seed;
  const trajopt::TrajoptProblem problem = trajopt::TrajoptProblem::ToConfiguration(from, to);
  AUTOMOMA_ASSIGN_OR_RETURN(
      std::vector<trajopt::TrajoptResult> tr,
      trajopt::OptimizeTrajectories(*ctx.vkc, std::span(&problem, 1), to_options, stop));
  FreeHandMove out;
  out.outcome = tr[0].outcome;
  out.cost = tr[0].evaluation.cost;
  if (tr[0].outcome != trajopt::TrajoptOutcome::kSuccess) {
    out.message = std::string(trajopt::TrajoptOutcomeName(tr[0].outcome)) + " " + tr[0].message;
    return out;
  }
  out.ok = true;
  out.waypoints = std::move(tr[0].waypoints);
  return out;
}

validate::ValidationReport ValidateFreeHandSamples(const FreeHandContext& c,
                                                   const Eigen::MatrixXd& samples, double sample_dt,
                                                   PieceRule rule,
                                                   const validate::ValidationOptions& validation) {
  if (rule == PieceRule::kStrict)
    return validate::ValidateTrajectory(*c.context->validation, samples, sample_dt, validation);
  validate::ValidationReport a =
      validate::ValidateTrajectory(*c.gripper_free, samples, sample_dt, validation);
  if (!a.valid) return a;
  validate::ValidationReport b =
      validate::ValidateTrajectory(*c.without_object, samples, sample_dt, validation);
  return b.valid ? a : b;
}

absl::StatusOr<FreeHandPiece> ScaleAndValidatePiece(const FreeHandContext& c,
                                                    const Eigen::MatrixXd& waypoints, double dt,
                                                    double sample_dt, PieceRule rule,
                                                    const validate::ValidationOptions& validation) {
  const PlanningContext& ctx = *c.context;
  trajopt::TimeScalingOptions ts;
  ts.sample_dt = sample_dt;
  AUTOMOMA_ASSIGN_OR_RETURN(
      trajopt::TimedTrajectory t,
      trajopt::TimeScaleAndResample(waypoints, dt, ctx.dof.velocity_limits,
                                    ctx.dof.acceleration_limits, ctx.dof.jerk_limits, ts));
  FreeHandPiece p;
  p.samples = std::move(t.samples);
  for (int i = 0; i < p.samples.rows(); ++i) {
    const double lo = ctx.vkc->model.lower[i], hi = ctx.vkc->model.upper[i];
    p.samples.row(i) = p.samples.row(i).cwiseMax(lo).cwiseMin(hi);
  }
  p.report = ValidateFreeHandSamples(c, p.samples, sample_dt, rule, validation);
  p.touch_free =
      rule == PieceRule::kStrict
          ? p.report.valid
          : validate::ValidateTrajectory(*ctx.validation, p.samples, sample_dt, validation).valid;
  return p;
}

void UnwrapContinuousDofs(const Model& model, Eigen::MatrixXd& X) {
  for (int i = 0; i < model.num_dofs && i < X.rows(); ++i) {
    if (model.dof_type[i] != JointType::kContinuous) continue;
    for (Eigen::Index t = 1; t < X.cols(); ++t) {
      const double d = std::remainder(X(i, t) - X(i, t - 1), 2.0 * M_PI);
      X(i, t) = X(i, t - 1) + d;
    }
  }
}

absl::StatusOr<ApproachResult> PlanApproach(const FreeHandContext& c, const Eigen::VectorXd& start,
                                            const Eigen::VectorXd& grasp,
                                            const PlanOptions& options, const ApproachOptions& ao,
                                            const StopCondition& caller_stop) {
  const auto t0 = std::chrono::steady_clock::now();
  if (c.context == nullptr || c.context->vkc == nullptr || c.gripper_free == nullptr ||
      c.without_object == nullptr) {
    return absl::InvalidArgumentError("PlanApproach: incomplete free-hand context");
  }
  const Vkc& hand = *c.context->vkc;
  const int n = hand.num_dofs();
  if (start.size() != n || grasp.size() != n) {
    return absl::InvalidArgumentError(
        absl::StrFormat("PlanApproach: start/grasp size must be %d", n));
  }
  AUTOMOMA_RETURN_IF_ERROR(CheckLineOptions(ao.approach));
  if (ao.move_waypoints < 3)
    return absl::InvalidArgumentError("PlanApproach: move_waypoints must be ≥ 3");
  if (!(options.dt > 0.0)) return absl::InvalidArgumentError("PlanApproach: dt must be > 0");
  const double sample_dt = options.interpolation_dt > 0.0 ? options.interpolation_dt
                                                          : trajopt::TimeScalingOptions{}.sample_dt;

  ApproachResult res;
  auto finish = [&](PlanStatus s, std::string msg) {
    res.status = s;
    res.message = std::move(msg);
    res.total_s = Seconds(t0);
    return res;
  };
  const StopCondition stop = caller_stop.WithBudget(options.time_budget_s);
  const PlanOptions& o = options;

  for (const auto& [x, what] : {std::pair{&start, "start"}, std::pair{&grasp, "grasp"}}) {
    const int i = OutsideLimits(hand.model, *x);
    if (i >= 0) {
      return finish(PlanStatus::kInvalidInput,
                    absl::StrFormat("%s: %s = %g outside its limits", what, hand.model.dof_names[i],
                                    (*x)[i]));
    }
  }
  auto tv = std::chrono::steady_clock::now();
  const validate::ValidationReport rs = ValidateFreeHandSamples(
      c, Eigen::MatrixXd(start), sample_dt, PieceRule::kStrict, options.validation);
  const validate::ValidationReport rg = ValidateFreeHandSamples(
      c, Eigen::MatrixXd(grasp), sample_dt, PieceRule::kGripperMayTouch, options.validation);
  res.validate_s += Seconds(tv);
  if (!rs.valid) {
    res.move_validation = rs;
    return finish(PlanStatus::kStartInCollision, "start: " + rs.message);
  }
  if (!rg.valid) {
    res.approach_validation = rg;
    return finish(PlanStatus::kGoalInCollision, "grasp: " + rg.message);
  }

  auto tik = std::chrono::steady_clock::now();
  StraightLineOptions line_options = ao.approach;
  line_options.tcp_approach = TcpApproachAxis(*c.context->robot);
  AUTOMOMA_ASSIGN_OR_RETURN(
      StraightLine line,
      StraightTcpRetreat(hand, c.context->dof, grasp, line_options, options.random_seed));
  res.ik_s += Seconds(tik);
  if (!line.ok) return finish(PlanStatus::kIkFail, "pre-grasp line: " + line.message);
  res.pre_grasp = line.path.col(line.path.cols() - 1);
  tv = std::chrono::steady_clock::now();
  const validate::ValidationReport rp = ValidateFreeHandSamples(
      c, Eigen::MatrixXd(res.pre_grasp), sample_dt, PieceRule::kStrict, options.validation);
  res.validate_s += Seconds(tv);
  if (!rp.valid) {
    res.move_validation = rp;
    return finish(PlanStatus::kGoalInCollision, "pre-grasp: " + rp.message);
  }
  if (stop.Cancelled()) return finish(PlanStatus::kCancelled, "cancelled");
  if (stop.Expired()) return finish(PlanStatus::kTimedOut, "deadline before the move");

  const auto tt = std::chrono::steady_clock::now();
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandMove move, PlanFreeHandMove(*c.context, start, res.pre_grasp,
                                                                ao.move_waypoints, o, stop));
  res.trajopt_s += Seconds(tt);
  if (!move.ok) {
    const PlanStatus s = move.outcome == trajopt::TrajoptOutcome::kTimedOut ? PlanStatus::kTimedOut
                         : move.outcome == trajopt::TrajoptOutcome::kCancelled
                             ? PlanStatus::kCancelled
                             : PlanStatus::kTrajoptFail;
    return finish(s, "move: " + move.message);
  }

  tv = std::chrono::steady_clock::now();
  const Eigen::MatrixXd approach = line.path.rowwise().reverse();
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandPiece pm,
                            ScaleAndValidatePiece(c, move.waypoints, o.dt, sample_dt,
                                                  PieceRule::kStrict, options.validation));
  AUTOMOMA_ASSIGN_OR_RETURN(FreeHandPiece pa,
                            ScaleAndValidatePiece(c, approach, o.dt, sample_dt,
                                                  PieceRule::kGripperMayTouch, options.validation));
  res.validate_s += Seconds(tv);
  res.move_validation = pm.report;
  res.approach_validation = pa.report;
  res.approach_touch_free = pa.touch_free;

  const Eigen::Index TM = pm.samples.cols(), TA = pa.samples.cols();
  res.waypoints.resize(n, TM + TA - 1);
  res.waypoints.leftCols(TM) = pm.samples;
  res.waypoints.rightCols(TA - 1) = pa.samples.rightCols(TA - 1);
  UnwrapContinuousDofs(hand.model, res.waypoints);
  res.dt = sample_dt;
  res.approach_begin = static_cast<int>(TM - 1);
  if (!pm.report.valid)
    return finish(PlanStatus::kConstraintViolated, "move: " + pm.report.message);
  if (!pa.report.valid)
    return finish(PlanStatus::kConstraintViolated, "approach: " + pa.report.message);
  return finish(PlanStatus::kSuccess, "");
}

absl::StatusOr<RelocationResult> PlanRelocation(
    const PlanningContext& carry, int grasp_index, const FreeHandContext& world,
    const Eigen::VectorXd& start, const Eigen::Isometry3d& X_WF_goal, const PlanOptions& options,
    const ApproachOptions& approach_options, const StopCondition& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  if (carry.vkc == nullptr || world.context == nullptr || world.context->vkc == nullptr) {
    return absl::InvalidArgumentError("PlanRelocation: null context");
  }
  const Vkc& v = *carry.vkc;
  const Vkc& hand = *world.context->vkc;
  if (v.constraint != ChainConstraint::kFree || v.num_object_dofs != 0) {
    return absl::InvalidArgumentError(
        "PlanRelocation: the carry VKC must be a rigid object under kFree");
  }
  if (v.model.dof_names != hand.model.dof_names) {
    return absl::InvalidArgumentError(
        "PlanRelocation: the carry VKC's robot DoFs differ from the free hand's");
  }
  if (grasp_index < 0) return absl::InvalidArgumentError("PlanRelocation: grasp_index must be ≥ 0");

  RelocationResult res;
  auto finish = [&](PlanStatus s, std::string msg) {
    res.plan.status = s;
    res.plan.message = std::move(msg);
    res.plan.timings.total_s = Seconds(t0);
    return res;
  };
  PlanItem item;
  item.goal_object_pose = X_WF_goal;
  AUTOMOMA_ASSIGN_OR_RETURN(std::vector<PlanResult> carried,
                            PlanTasks(carry, std::span(&item, 1), options, stop));
  res.carry = std::move(carried[0]);
  res.plan.timings = res.carry.timings;
  res.plan.validation = res.carry.validation;
  if (res.carry.status != PlanStatus::kSuccess)
    return finish(res.carry.status, "carry: " + res.carry.message);
  if (!res.carry.timed || res.carry.timed->samples.cols() < 1) {
    return absl::InternalError("PlanRelocation: the carry has no validated samples");
  }
  const Eigen::MatrixXd& C = res.carry.timed->samples;
  const double carry_dt = res.carry.timed->sample_dt;
  const Eigen::VectorXd grasp = C.col(0);

  AUTOMOMA_ASSIGN_OR_RETURN(res.approach,
                            PlanApproach(world, start, grasp, options, approach_options, stop));
  res.plan.timings.ik_s += res.approach.ik_s;
  res.plan.timings.trajopt_s += res.approach.trajopt_s;
  res.plan.timings.validate_s += res.approach.validate_s;
  if (res.approach.status != PlanStatus::kSuccess) {
    res.plan.validation = !res.approach.move_validation.valid ? res.approach.move_validation
                                                              : res.approach.approach_validation;
    return finish(res.approach.status, "approach: " + res.approach.message);
  }
  if (std::abs(res.approach.dt - carry_dt) > 1e-12) {
    return absl::InternalError("PlanRelocation: approach and carry sampled at different spacings");
  }
  const Eigen::MatrixXd& A = res.approach.waypoints;
  const Eigen::Index TA = A.cols(), TC = C.cols();
  Eigen::MatrixXd X(A.rows(), TA + TC - 1);
  X.leftCols(TA) = A;
  X.rightCols(TC - 1) = C.rightCols(TC - 1);
  UnwrapContinuousDofs(v.model, X);
  res.carry_begin = static_cast<int>(TA - 1);
  res.plan.waypoints = std::move(X);
  res.plan.dt = carry_dt;
  res.plan.grasp_schedule.assign(res.plan.waypoints.cols(), grasp_index);
  std::fill(res.plan.grasp_schedule.begin(), res.plan.grasp_schedule.begin() + res.carry_begin, -1);
  res.plan.num_starts = res.carry.num_starts;
  res.plan.num_goals = res.carry.num_goals;
  res.plan.pairs_tried = res.carry.pairs_tried;
  res.plan.cost = res.carry.cost;
  res.plan.goal_pose_position_error = res.carry.goal_pose_position_error;
  res.plan.goal_pose_rotation_error = res.carry.goal_pose_rotation_error;
  return finish(PlanStatus::kSuccess, "");
}

}  // namespace automoma::tasks
