#include "engine/ik/ik_solver_internal.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "absl/strings/str_cat.h"
#include "engine/common/random.h"
#include "engine/vkc/so3.h"

namespace automoma::ik_internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

bool Finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// In-place Cholesky of the row-major n×n SPD matrix M (lower triangle used)
// and solve M z = b (b overwritten); inv_diag (size n) is scratch. False when
// M is not positive definite. Reciprocals of the pivots keep divisions off
// the dependent chain.
bool CholeskySolve(double* M, int n, double* b, double* inv_diag) {
  for (int j = 0; j < n; ++j) {
    double* Mj = M + j * n;
    double d = Mj[j];
    for (int k = 0; k < j; ++k) d -= Mj[k] * Mj[k];
    if (!(d > 0.0)) return false;
    const double inv = 1.0 / std::sqrt(d);
    inv_diag[j] = inv;
    for (int i = j + 1; i < n; ++i) {
      double* Mi = M + i * n;
      double s = Mi[j];
      for (int k = 0; k < j; ++k) s -= Mi[k] * Mj[k];
      Mi[j] = s * inv;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = b
    const double* Mi = M + i * n;
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= Mi[k] * b[k];
    b[i] = s * inv_diag[i];
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ z = y
    double s = b[i];
    for (int k = i + 1; k < n; ++k) s -= M[k * n + i] * b[k];
    b[i] = s * inv_diag[i];
  }
  return true;
}

// e = Log(R) and J_r⁻¹(e) (so3.h) from one quaternion conversion and one
// atan2: with q = (w, v), θ = 2 atan2(|v|, w), cos θ = w² − |v|²,
// sin θ = 2 w |v| (w ≥ 0), so no further trigonometry is needed.
void LogAndRightJacobianInverse(const Eigen::Matrix3d& R, Eigen::Vector3d& e,
                                Eigen::Matrix3d* Jinv) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double vn = v.norm();
  const double w = q.w();
  double theta;
  if (vn < 1e-8) {
    e = (2.0 / w) * v;
    theta = e.norm();
  } else {
    theta = 2.0 * std::atan2(vn, w);
    e = (theta / vn) * v;
  }
  if (Jinv == nullptr) return;
  const double theta2 = theta * theta;
  double c;
  if (theta < 1e-3) {
    c = 1.0 / 12.0 + theta2 / 720.0 + theta2 * theta2 / 30240.0;
  } else {
    // (1 + cos θ) / (2θ sin θ) = 2w² / (2θ · 2 w |v|) = w / (2θ |v|).
    c = 1.0 / theta2 - w / (2.0 * theta * vn);
  }
  const Eigen::Matrix3d S = so3::Hat(e);
  *Jinv = Eigen::Matrix3d::Identity() + 0.5 * S + c * S * S;
}

}  // namespace

Context MakeContext(const Model& model, const Vkc* vkc, const IkOptions& options) {
  Context ctx;
  const int n = model.num_dofs;
  ctx.model = &model;
  ctx.vkc = vkc;
  ctx.options = &options;
  ctx.weights =
      options.joint_weights.size() == n ? options.joint_weights : Eigen::VectorXd::Ones(n);
  ctx.damping = ctx.weights.cwiseAbs2();
  ctx.continuous.resize(n);
  for (int d = 0; d < n; ++d) ctx.continuous[d] = model.dof_type[d] == JointType::kContinuous;
  ctx.retract = options.retract_config.size() == n && options.retract_gain > 0.0;
  if (ctx.retract) ctx.retract_config = options.retract_config;
  for (const auto& term : options.costs) {
    ctx.costs.push_back(term.get());
    ctx.cost_rows.push_back(term->num_residuals(model));
    ctx.num_cost_rows += ctx.cost_rows.back();
  }
  ctx.sample_lower.resize(n);
  ctx.sample_upper.resize(n);
  const double range = options.unbounded_sampling_range;
  for (int d = 0; d < n; ++d) {
    double lo = model.lower[d], hi = model.upper[d];
    if (ctx.continuous[d]) {
      lo = std::isfinite(lo) ? std::max(lo, -kPi) : -kPi;
      hi = std::isfinite(hi) ? std::min(hi, kPi) : kPi;
    } else {
      if (!std::isfinite(lo)) lo = std::isfinite(hi) ? std::min(hi, 0.0) - range : -range;
      if (!std::isfinite(hi)) hi = std::max(lo, 0.0) + range;
    }
    ctx.sample_lower[d] = lo;
    ctx.sample_upper[d] = std::max(lo, hi);
  }
  return ctx;
}

absl::StatusOr<CompiledGoal> CompileGoal(const Context& ctx, const IkGoal& goal) {
  const Model& model = *ctx.model;
  const int n = model.num_dofs;
  CompiledGoal out;
  if (ctx.vkc == nullptr && goal.poses.empty())
    return absl::InvalidArgumentError("goal has no pose target");
  int row = 0;
  for (size_t t = 0; t < goal.poses.size(); ++t) {
    const PoseTarget& target = goal.poses[t];
    const std::string where = absl::StrCat("pose target ", t, ": ");
    if (target.link < 0 || target.link >= model.num_links) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, "link index ", target.link, " is out of range [0, ", model.num_links, ")"));
    }
    if (!Finite(target.X_LT) || !Finite(target.X_WT)) {
      return absl::InvalidArgumentError(absl::StrCat(where, "non-finite pose"));
    }
    CompiledPose p;
    p.link = target.link;
    p.p_LT = target.X_LT.translation();
    p.R_LT = target.X_LT.linear();
    p.p_WT = target.X_WT.translation();
    p.R_WT = target.X_WT.linear();
    if ((p.R_WT.transpose() * p.R_WT - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
        (p.R_LT.transpose() * p.R_LT - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) {
      return absl::InvalidArgumentError(absl::StrCat(where, "rotation is not orthonormal"));
    }
    p.num_position_rows = 0;
    for (int i = 0; i < 3; ++i) {
      if (target.mask[i]) p.position_axes[p.num_position_rows++] = i;
    }
    const int rot_flags = target.mask[3] + target.mask[4] + target.mask[5];
    if (rot_flags == 3) {
      p.rotation = RotationRows::kFull;
    } else if (rot_flags == 2) {
      p.rotation = RotationRows::kAxis;
      for (int i = 0; i < 3; ++i) {
        if (!target.mask[3 + i]) p.free_axis = i;
      }
    } else if (rot_flags == 0) {
      p.rotation = RotationRows::kNone;
    } else {
      return absl::InvalidArgumentError(absl::StrCat(
          where, "mask constrains exactly one rotation axis; constrain 0, 2 (one free axis) or 3"));
    }
    if (p.num_rows() == 0)
      return absl::InvalidArgumentError(absl::StrCat(where, "mask constrains nothing"));
    p.row = row;
    row += p.num_rows();
    out.poses.push_back(p);
  }
  if (ctx.vkc != nullptr && ctx.vkc->num_residuals() > 0) {
    out.chain_row = row;
    out.chain_rows = ctx.vkc->num_residuals();
    row += out.chain_rows;
  }
  out.cost_row = row;
  row += ctx.num_cost_rows;
  out.num_rows = row;
  if (row == 0)
    return absl::InvalidArgumentError("goal has no residual rows (no target, free chain, no cost)");

  out.lower = model.lower;
  out.upper = model.upper;
  out.fixed.assign(n, 0);
  for (const auto& [dof, value] : goal.fixed_dofs) {
    if (dof < 0 || dof >= n) {
      return absl::InvalidArgumentError(
          absl::StrCat("fixed DoF index ", dof, " is out of range [0, ", n, ")"));
    }
    if (out.fixed[dof])
      return absl::InvalidArgumentError(
          absl::StrCat("fixed DoF '", model.dof_names[dof], "' given twice"));
    if (!std::isfinite(value) || value < model.lower[dof] - 1e-9 ||
        value > model.upper[dof] + 1e-9) {
      return absl::InvalidArgumentError(
          absl::StrCat("fixed DoF '", model.dof_names[dof], "': value ", value,
                       " is outside its limits [", model.lower[dof], ", ", model.upper[dof], "]"));
    }
    out.fixed[dof] = 1;
    out.lower[dof] = out.upper[dof] = value;
  }
  if (goal.seeds.size() > 0) {
    if (goal.seeds.rows() != n) {
      return absl::InvalidArgumentError(
          absl::StrCat("seeds have ", goal.seeds.rows(), " rows; the model has ", n, " DoFs"));
    }
    if (!goal.seeds.allFinite()) return absl::InvalidArgumentError("seeds are not finite");
    out.seeds = goal.seeds;
  }
  return out;
}

Workspace::Workspace(const Context& ctx, int max_rows) {
  const Model& model = *ctx.model;
  const int n = model.num_dofs;
  if (ctx.vkc != nullptr) {
    chain = std::make_unique<ChainWorkspace>(*ctx.vkc);
    data = &chain->data;
  } else {
    own_data = std::make_unique<Data>(model);
    data = own_data.get();
  }
  J6.setZero(6, n);
  r.setZero(max_rows);
  r_trial.setZero(max_rows);
  Js.setZero(max_rows);
  J.setZero(max_rows, n);
  g.setZero(n);
  x_trial.setZero(n);
  step.setZero(n);
  pull.setZero(n);
  M.assign(static_cast<size_t>(n) * n, 0.0);
  M2.assign(static_cast<size_t>(n) * n, 0.0);
  b.assign(n, 0.0);
  b2.assign(n, 0.0);
  inv_diag.assign(n, 0.0);
  active.reserve(n);
  for (const IkCostTerm* term : ctx.costs) cost_ws.push_back(term->NewWorkspace(model));
}

void MakeSeed(const Context& ctx, const CompiledGoal& goal, int goal_index, int seed_index,
              Eigen::Ref<Eigen::VectorXd> x) {
  const IkOptions& o = *ctx.options;
  const int n = ctx.model->num_dofs;
  const int k = static_cast<int>(goal.seeds.cols());
  Rng rng(o.random_seed, static_cast<uint64_t>(goal_index), static_cast<uint64_t>(seed_index));
  if (seed_index < k) {
    x = goal.seeds.col(seed_index);
  } else if (seed_index < k + k * o.perturbations_per_seed) {
    x = goal.seeds.col((seed_index - k) % k);
    for (int d = 0; d < n; ++d) x[d] += o.seed_perturbation / ctx.weights[d] * rng.Normal();
  } else {
    for (int d = 0; d < n; ++d) x[d] = rng.Uniform(ctx.sample_lower[d], ctx.sample_upper[d]);
  }
  for (int d = 0; d < n; ++d) x[d] = std::clamp(x[d], goal.lower[d], goal.upper[d]);
}

void WrapContinuous(const Context& ctx, Eigen::Ref<Eigen::VectorXd> x) {
  for (int d = 0; d < x.size(); ++d) {
    if (ctx.continuous[d]) x[d] = WrapAngle(x[d]);
  }
}

Errors Evaluate(const Context& ctx, const CompiledGoal& goal, Workspace& ws,
                const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> r,
                bool want_jacobian, bool run_fk) {
  const Model& model = *ctx.model;
  const double ow = ctx.options->orientation_weight;
  Data& data = *ws.data;
  if (run_fk && ctx.vkc != nullptr) {
    ForwardKinematics(model, data, x, ctx.vkc->X_W_robot_root);
  } else if (run_fk) {
    ForwardKinematics(model, data, x);
  }
  Errors e;
  for (const CompiledPose& p : goal.poses) {
    const Eigen::Isometry3d& X_WL = data.X_WL[p.link];
    const Eigen::Matrix3d R_WT = X_WL.linear() * p.R_LT;
    const Eigen::Vector3d p_WT = X_WL * p.p_LT;
    const Eigen::Vector3d e_p = p.R_WT.transpose() * (p_WT - p.p_WT);
    double pos2 = 0.0;
    for (int i = 0; i < p.num_position_rows; ++i) {
      const double v = e_p[p.position_axes[i]];
      r[p.row + i] = v;
      pos2 += v * v;
    }
    e.position = std::max(e.position, std::sqrt(pos2));
    const int rrow = p.row + p.num_position_rows;
    Eigen::Vector3d e_r = Eigen::Vector3d::Zero();
    Eigen::Matrix3d Jr_inv;
    if (p.rotation == RotationRows::kFull) {
      LogAndRightJacobianInverse(p.R_WT.transpose() * R_WT, e_r, want_jacobian ? &Jr_inv : nullptr);
      e.rotation = std::max(e.rotation, e_r.norm());
      r.segment<3>(rrow) = ow * e_r;
    } else if (p.rotation == RotationRows::kAxis) {
      e_r = p.R_WT.transpose() * R_WT.col(p.free_axis);
      e_r[p.free_axis] -= 1.0;
      e.rotation = std::max(e.rotation, 2.0 * std::asin(std::min(1.0, 0.5 * e_r.norm())));
      r.segment<3>(rrow) = ow * e_r;
    }
    if (!want_jacobian) continue;
    PointJacobian(model, data, p.link, p.p_LT, ws.J6);
    const Eigen::Matrix3d Rt = p.R_WT.transpose();
    for (int i = 0; i < p.num_position_rows; ++i) {
      ws.J.row(p.row + i).noalias() = Rt.row(p.position_axes[i]) * ws.J6.topRows<3>();
    }
    if (p.rotation == RotationRows::kFull) {
      const Eigen::Matrix3d A = ow * Jr_inv * R_WT.transpose();
      ws.J.middleRows<3>(rrow).noalias() = A * ws.J6.bottomRows<3>();
    } else if (p.rotation == RotationRows::kAxis) {
      const Eigen::Matrix3d A = -ow * Rt * so3::Hat(R_WT.col(p.free_axis));
      ws.J.middleRows<3>(rrow).noalias() = A * ws.J6.bottomRows<3>();
    }
  }
  if (goal.chain_row >= 0) {
    const int m = goal.chain_rows;
    auto rc = r.segment(goal.chain_row, m);
    if (want_jacobian) {
      ChainResidualAfterFk(*ctx.vkc, *ws.chain, rc, ws.J.middleRows(goal.chain_row, m));
    } else {
      ChainResidualAfterFk(*ctx.vkc, *ws.chain, rc);
    }
    if (m == 6) {
      e.position = std::max(e.position, rc.head<3>().norm());
      e.rotation = std::max(e.rotation, rc.tail<3>().norm());
      rc.tail<3>() *= ow;
      if (want_jacobian) ws.J.middleRows<3>(goal.chain_row + 3) *= ow;
    } else if (m == 3) {
      e.position = std::max(e.position, std::abs(rc[0]));
      e.rotation = std::max(e.rotation, rc.tail<2>().norm());
      rc.tail<2>() *= ow;
      if (want_jacobian) ws.J.middleRows<2>(goal.chain_row + 1) *= ow;
    }
  }
  int row = goal.cost_row;
  for (size_t k = 0; k < ctx.costs.size(); ++k) {
    const int m = ctx.cost_rows[k];
    if (m == 0) continue;
    auto rk = r.segment(row, m);
    if (want_jacobian) {
      Eigen::Ref<Eigen::MatrixXd> Jk = ws.J.middleRows(row, m);
      ctx.costs[k]->Evaluate(model, data, x, ws.cost_ws[k].get(), rk, &Jk);
    } else {
      ctx.costs[k]->Evaluate(model, data, x, ws.cost_ws[k].get(), rk, nullptr);
    }
    e.cost += 0.5 * rk.squaredNorm();
    if (!(rk.cwiseAbs().maxCoeff() <= ctx.costs[k]->tolerance())) e.costs_ok = false;
    row += m;
  }
  e.finite = std::isfinite(e.position) && std::isfinite(e.rotation) && std::isfinite(e.cost);
  return e;
}

namespace {

// The DoFs of the step: the free ones, minus (kActiveSet) bounded ones whose
// gradient g = Jᵀr pushes them outward. Fills ws.active.
inline void SelectActiveDofs(const Context& ctx, const CompiledGoal& goal, Workspace& ws,
                             const Eigen::Ref<const Eigen::VectorXd>& x) {
  const IkOptions& o = *ctx.options;
  ws.active.clear();
  for (int d = 0; d < ctx.model->num_dofs; ++d) {
    if (goal.fixed[d]) continue;
    if (o.limit_mode == JointLimitMode::kActiveSet) {
      if (x[d] <= goal.lower[d] && ws.g[d] > 0.0) continue;
      if (x[d] >= goal.upper[d] && ws.g[d] < 0.0) continue;
    }
    ws.active.push_back(d);
  }
}

// The reduced JᵀJ over the active DoFs (lower triangle, row-major) into
// ws.M2, the undamped copy; returns max_i (JᵀJ)_ii / D_ii, the damping scale.
template <typename JacobianRows>
inline double ReducedNormalMatrix(const JacobianRows& J, const Eigen::VectorXd& D, Workspace& ws) {
  const int na = static_cast<int>(ws.active.size());
  double scale = 0.0;
  for (int a = 0; a < na; ++a) {
    const int i = ws.active[a];
    for (int c = 0; c <= a; ++c) ws.M2[a * na + c] = J.col(i).dot(J.col(ws.active[c]));
    scale = std::max(scale, ws.M2[a * na + a] / D[i]);
  }
  return scale;
}

// The null-space pull toward the retract configuration, added to
// ws.x_trial: (JᵀJ + εD)⁻¹ εD δ₀ with δ₀ = −retract_gain · (x − x_retract).
inline void AddRetractPull(const Context& ctx, Workspace& ws,
                           const Eigen::Ref<const Eigen::VectorXd>& x, double scale) {
  const IkOptions& o = *ctx.options;
  const Eigen::VectorXd& D = ctx.damping;
  const int na = static_cast<int>(ws.active.size());
  const double eps = 1e-6 * std::max(scale, 1e-12);
  for (int a = 0; a < na; ++a) {
    const int i = ws.active[a];
    for (int c = 0; c <= a; ++c) ws.M[a * na + c] = ws.M2[a * na + c];
    ws.M[a * na + a] += eps * D[i];
    double diff = x[i] - ctx.retract_config[i];
    if (ctx.continuous[i]) diff = WrapAngle(diff);
    ws.b2[a] = eps * D[i] * (-o.retract_gain * diff);
  }
  if (CholeskySolve(ws.M.data(), na, ws.b2.data(), ws.inv_diag.data())) {
    for (int a = 0; a < na; ++a) ws.x_trial[ws.active[a]] += ws.b2[a];
  }
}

}  // namespace

SeedResult SolveSeed(const Context& ctx, const CompiledGoal& goal, Workspace& ws,
                     Eigen::Ref<Eigen::VectorXd> x, StopPoller& stop) {
  const IkOptions& o = *ctx.options;
  const int n = ctx.model->num_dofs;
  const int m = goal.num_rows;
  const double tol_p = o.tolerance.position, tol_r = o.tolerance.rotation;
  const double conv_p = tol_p * o.convergence_fraction, conv_r = tol_r * o.convergence_fraction;
  auto r = ws.r.head(m);
  auto rt = ws.r_trial.head(m);
  auto J = ws.J.topRows(m);
  auto Js = ws.Js.head(m);
  const Eigen::VectorXd& D = ctx.damping;

  SeedResult result;
  result.errors = Evaluate(ctx, goal, ws, x, r, true);
  double F = 0.5 * r.squaredNorm();
  double best_F = F;
  int stall = 0;
  double lambda = -1.0;
  double nu = 2.0;
  bool pull_ok = ctx.retract;
  auto converged = [&](const Errors& e) {
    return e.finite && e.costs_ok && e.position <= conv_p && e.rotation <= conv_r;
  };

  int it = 0;
  for (; it < o.max_iterations; ++it) {
    if (converged(result.errors)) {
      result.exit = SeedExit::kConverged;
      break;
    }
    if (!result.errors.finite) {
      result.exit = SeedExit::kStalled;
      break;
    }
    if (stop.ShouldStop()) {
      result.exit = SeedExit::kStopped;
      break;
    }
    ws.g.noalias() = J.transpose() * r;
    SelectActiveDofs(ctx, goal, ws, x);
    const int na = static_cast<int>(ws.active.size());
    if (na == 0) {
      result.exit = SeedExit::kStalled;
      break;
    }
    const double scale = ReducedNormalMatrix(J, D, ws);
    if (lambda < 0.0) lambda = std::max(o.initial_damping * scale, 1e-12);
    for (int a = 0; a < na; ++a) {
      for (int c = 0; c <= a; ++c) ws.M[a * na + c] = ws.M2[a * na + c];
      ws.M[a * na + a] += lambda * D[ws.active[a]];
      ws.b[a] = -ws.g[ws.active[a]];
    }
    if (!CholeskySolve(ws.M.data(), na, ws.b.data(), ws.inv_diag.data())) {
      lambda *= nu;
      nu *= 2.0;
      continue;
    }
    ws.x_trial = x;
    for (int a = 0; a < na; ++a) ws.x_trial[ws.active[a]] += ws.b[a];
    if (pull_ok) AddRetractPull(ctx, ws, x, scale);
    for (int d = 0; d < n; ++d)
      ws.x_trial[d] = std::clamp(ws.x_trial[d], goal.lower[d], goal.upper[d]);
    ws.step = ws.x_trial - x;
    if (ws.step.cwiseAbs().maxCoeff() < 1e-14) {
      result.exit = SeedExit::kStalled;
      break;
    }
    Js.noalias() = J * ws.step;
    const double predicted = -r.dot(Js) - 0.5 * Js.squaredNorm();
    const Errors e_trial = Evaluate(ctx, goal, ws, ws.x_trial, rt, false);
    const double F_trial = 0.5 * rt.squaredNorm();
    const double actual = F - F_trial;
    const double rho = predicted > 0.0 ? actual / predicted : (actual > 0.0 ? 1.0 : -1.0);
    if (e_trial.finite && actual > 0.0 && rho > 1e-4) {
      x = ws.x_trial;
      F = F_trial;
      // J at the new x (FK already there); rewrites r with the same values.
      result.errors = Evaluate(ctx, goal, ws, x, r, true, /*run_fk=*/false);
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      pull_ok = ctx.retract;
    } else {
      lambda *= nu;
      nu *= 2.0;
      pull_ok = false;
    }
    if (F < best_F * (1.0 - o.stall_decrease)) {
      best_F = F;
      stall = 0;
    } else if (++stall >= o.stall_iterations) {
      result.exit = SeedExit::kStalled;
      ++it;
      break;
    }
    if (lambda > 1e12 * std::max(scale, 1e-12)) {
      result.exit = SeedExit::kStalled;
      ++it;
      break;
    }
  }
  result.iterations = it;
  const Errors& e = result.errors;
  result.success =
      e.finite && e.costs_ok && e.position <= tol_p && e.rotation <= tol_r && x.allFinite();
  if (result.exit == SeedExit::kMaxIterations && converged(e)) result.exit = SeedExit::kConverged;
  return result;
}

}  // namespace automoma::ik_internal
