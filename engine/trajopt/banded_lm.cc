#include "engine/trajopt/banded_lm.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace automoma::trajopt {

std::string_view SolveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "CONVERGED";
    case SolveStatus::kMaxIterations:
      return "MAX_ITERATIONS";
    case SolveStatus::kStalled:
      return "STALLED";
    case SolveStatus::kCancelled:
      return "CANCELLED";
    case SolveStatus::kTimedOut:
      return "TIMED_OUT";
    case SolveStatus::kNumericalFailure:
      return "NUMERICAL_FAILURE";
  }
  return "UNKNOWN";
}

void BandedLmWorkspace::Resize(int num_blocks, int block_size, int bandwidth) {
  const int dim = num_blocks * block_size;
  for (BlockBandedMatrix* m : {&H, &H_trial, &A}) {
    if (m->num_blocks() != num_blocks || m->block_size() != block_size ||
        m->bandwidth() != bandwidth) {
      m->Resize(num_blocks, block_size, bandwidth);
    }
  }
  for (Eigen::VectorXd* v : {&g, &g_trial, &step, &z_trial, &Hstep}) {
    if (v->size() != dim) v->resize(dim);
  }
  held.resize(dim);
}

void LbfgsWorkspace::Resize(int dim, int memory) {
  if (S.rows() != dim || S.cols() != memory) {
    S.resize(dim, memory);
    Y.resize(dim, memory);
  }
  if (rho.size() != memory) {
    rho.resize(memory);
    alpha.resize(memory);
  }
  for (Eigen::VectorXd* v : {&g, &g_trial, &d, &z_trial}) {
    if (v->size() != dim) v->resize(dim);
  }
  held.resize(dim);
}

namespace {

// Checked once per iteration (an iteration costs far more than the check).
bool ShouldStop(const StopCondition& stop, SolveStatus* status) {
  switch (stop.Check()) {
    case StopReason::kNone:
      return false;
    case StopReason::kCancelled:
      *status = SolveStatus::kCancelled;
      return true;
    case StopReason::kTimedOut:
      *status = SolveStatus::kTimedOut;
      return true;
  }
  return false;
}

void Project(const double* lo, const double* hi, double* z, int dim) {
  for (int i = 0; i < dim; ++i) z[i] = std::clamp(z[i], lo[i], hi[i]);
}

// Marks held DoFs; returns the largest free |g_i|.
double ActiveSet(const double* z, const double* g, const double* lo, const double* hi, int dim,
                 unsigned char* held) {
  double gmax = 0.0;
  for (int i = 0; i < dim; ++i) {
    held[i] = lo[i] >= hi[i] || (z[i] <= lo[i] && g[i] > 0.0) || (z[i] >= hi[i] && g[i] < 0.0);
    if (!held[i]) gmax = std::max(gmax, std::abs(g[i]));
  }
  return gmax;
}

double MaxAbs(const double* v, int dim) {
  double m = 0.0;
  for (int i = 0; i < dim; ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

}  // namespace

SolveSummary SolveBandedLm(BandedLeastSquares& problem, double* z, const double* lo,
                           const double* hi, const LmOptions& options, const StopCondition& stop,
                           BandedLmWorkspace& ws) {
  const int N = problem.num_blocks(), n = problem.block_size(), B = problem.bandwidth();
  const int dim = N * n;
  ws.Resize(N, n, B);
  SolveSummary summary;
  Project(lo, hi, z, dim);
  double F = problem.Evaluate(z, ws.g.data(), &ws.H);
  ++summary.evaluations;
  ++summary.derivative_evaluations;
  summary.initial_cost = summary.final_cost = F;
  if (!std::isfinite(F)) {
    summary.status = SolveStatus::kNumericalFailure;
    return summary;
  }
  if (dim == 0) {
    summary.status = SolveStatus::kConverged;
    return summary;
  }
  double lambda = options.initial_damping;
  double nu = 2.0;
  summary.status = SolveStatus::kMaxIterations;
  while (summary.iterations < options.max_iterations) {
    if (ShouldStop(stop, &summary.status)) break;
    const double gmax = ActiveSet(z, ws.g.data(), lo, hi, dim, ws.held.data());
    if (gmax <= options.gradient_tolerance) {
      summary.status = SolveStatus::kConverged;
      break;
    }
    ++summary.iterations;
    // Damped, active-set-reduced system.
    ws.A = ws.H;
    for (int v = 0; v < dim; ++v) {
      if (ws.held[v]) {
        ws.A.HoldVariable(v);
        ws.step[v] = 0.0;
      } else {
        double* d = ws.A.block(v / n, 0) + (v % n) * (n + 1);
        *d += lambda * std::max(ws.H.block(v / n, 0)[(v % n) * (n + 1)], options.min_diagonal);
        ws.step[v] = -ws.g[v];
      }
    }
    if (!BandedCholeskyFactor(ws.A)) {
      lambda *= nu;
      nu *= 2.0;
      if (lambda > options.max_damping) {
        summary.status = SolveStatus::kStalled;
        break;
      }
      continue;
    }
    BandedCholeskySolve(ws.A, ws.step.data());
    for (int v = 0; v < dim; ++v) {
      ws.z_trial[v] = std::clamp(z[v] + ws.step[v], lo[v], hi[v]);
      ws.step[v] = ws.z_trial[v] - z[v];
    }
    if (MaxAbs(ws.step.data(), dim) <= options.step_tolerance * (1.0 + MaxAbs(z, dim))) {
      summary.status = SolveStatus::kConverged;
      break;
    }
    ws.H.Multiply(ws.step.data(), ws.Hstep.data());
    const double predicted = -(ws.g.dot(ws.step) + 0.5 * ws.step.dot(ws.Hstep));
    const double F_trial = problem.Evaluate(ws.z_trial.data(), ws.g_trial.data(), &ws.H_trial);
    ++summary.evaluations;
    ++summary.derivative_evaluations;
    if (std::isfinite(F_trial) && F_trial < F) {
      const double rho = predicted > 0.0 ? std::min((F - F_trial) / predicted, 1.0) : 0.5;
      const double relative = (F - F_trial) / std::max(F, std::numeric_limits<double>::min());
      std::copy(ws.z_trial.data(), ws.z_trial.data() + dim, z);
      ws.g.swap(ws.g_trial);
      std::swap(ws.H, ws.H_trial);
      F = F_trial;
      const double t = 2.0 * rho - 1.0;
      lambda *= std::max(1.0 / 3.0, 1.0 - t * t * t);
      nu = 2.0;
      if (relative < options.function_tolerance) {
        summary.status = SolveStatus::kConverged;
        break;
      }
    } else {
      lambda *= nu;
      nu *= 2.0;
      if (lambda > options.max_damping) {
        summary.status = SolveStatus::kStalled;
        break;
      }
    }
  }
  summary.final_cost = F;
  return summary;
}

SolveSummary SolveProjectedLbfgs(BandedLeastSquares& problem, double* z, const double* lo,
                                 const double* hi, const LbfgsOptions& options,
                                 const StopCondition& stop, LbfgsWorkspace& ws) {
  const int dim = problem.num_blocks() * problem.block_size();
  const int M = std::max(1, options.memory);
  ws.Resize(dim, M);
  SolveSummary summary;
  Project(lo, hi, z, dim);
  Eigen::Map<Eigen::VectorXd> zv(z, dim);
  double F = problem.Evaluate(z, ws.g.data(), nullptr);
  ++summary.evaluations;
  ++summary.derivative_evaluations;
  summary.initial_cost = summary.final_cost = F;
  if (!std::isfinite(F)) {
    summary.status = SolveStatus::kNumericalFailure;
    return summary;
  }
  if (dim == 0) {
    summary.status = SolveStatus::kConverged;
    return summary;
  }
  int stored = 0, newest = -1;
  summary.status = SolveStatus::kMaxIterations;
  while (summary.iterations < options.max_iterations) {
    if (ShouldStop(stop, &summary.status)) break;
    const double gmax = ActiveSet(z, ws.g.data(), lo, hi, dim, ws.held.data());
    if (gmax <= options.gradient_tolerance) {
      summary.status = SolveStatus::kConverged;
      break;
    }
    ++summary.iterations;
    // Two-loop recursion on the free DoFs.
    for (int v = 0; v < dim; ++v) ws.d[v] = ws.held[v] ? 0.0 : ws.g[v];
    for (int k = 0; k < stored; ++k) {
      const int i = (newest - k + M) % M;
      ws.alpha[i] = ws.rho[i] * ws.S.col(i).dot(ws.d);
      ws.d.noalias() -= ws.alpha[i] * ws.Y.col(i);
    }
    double gamma;
    if (stored > 0) {
      gamma = ws.S.col(newest).dot(ws.Y.col(newest)) / ws.Y.col(newest).squaredNorm();
    } else {
      gamma = 1.0 / std::max(ws.d.norm(), 1e-300);
    }
    ws.d *= gamma;
    for (int k = stored - 1; k >= 0; --k) {
      const int i = (newest - k + M) % M;
      const double beta = ws.rho[i] * ws.Y.col(i).dot(ws.d);
      ws.d.noalias() += (ws.alpha[i] - beta) * ws.S.col(i);
    }
    for (int v = 0; v < dim; ++v) ws.d[v] = ws.held[v] ? 0.0 : -ws.d[v];
    if (ws.g.dot(ws.d) >= 0.0) {  // not a descent direction: restart with steepest descent
      stored = 0;
      double norm = 0.0;
      for (int v = 0; v < dim; ++v) norm += ws.held[v] ? 0.0 : ws.g[v] * ws.g[v];
      norm = std::sqrt(norm);
      for (int v = 0; v < dim; ++v) ws.d[v] = ws.held[v] ? 0.0 : -ws.g[v] / norm;
    }
    // Projected backtracking (Armijo) line search.
    double alpha = 1.0, F_trial = F;
    bool accepted = false;
    for (int ls = 0; ls < options.max_line_search; ++ls) {
      for (int v = 0; v < dim; ++v)
        ws.z_trial[v] = std::clamp(z[v] + alpha * ws.d[v], lo[v], hi[v]);
      F_trial = problem.Evaluate(ws.z_trial.data(), ws.g_trial.data(), nullptr);
      ++summary.evaluations;
      ++summary.derivative_evaluations;
      double decrease = 0.0;
      for (int v = 0; v < dim; ++v) decrease += ws.g[v] * (ws.z_trial[v] - z[v]);
      if (std::isfinite(F_trial) && F_trial <= F + options.armijo * decrease && F_trial < F) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) {
      summary.status = SolveStatus::kStalled;
      break;
    }
    // Curvature pair.
    const double sy = (ws.z_trial - zv).dot(ws.g_trial - ws.g);
    const double yy = (ws.g_trial - ws.g).squaredNorm();
    const double step_max = (ws.z_trial - zv).cwiseAbs().maxCoeff();
    if (sy > 1e-12 * yy && yy > 0.0) {
      const int slot = (newest + 1) % M;
      ws.S.col(slot) = ws.z_trial - zv;
      ws.Y.col(slot) = ws.g_trial - ws.g;
      ws.rho[slot] = 1.0 / sy;
      newest = slot;
      stored = std::min(stored + 1, M);
    }
    const double relative = (F - F_trial) / std::max(F, std::numeric_limits<double>::min());
    zv = ws.z_trial;
    ws.g.swap(ws.g_trial);
    F = F_trial;
    if (relative < options.function_tolerance ||
        step_max <= options.step_tolerance * (1.0 + zv.cwiseAbs().maxCoeff())) {
      summary.status = SolveStatus::kConverged;
      break;
    }
  }
  summary.final_cost = F;
  return summary;
}

}  // namespace automoma::trajopt
