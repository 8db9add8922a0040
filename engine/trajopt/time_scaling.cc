#include "engine/trajopt/time_scaling.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "engine/common/limits.h"

namespace automoma::trajopt {
namespace {

// Moments M (size T) of the clamped cubic spline through y (T values, stride
// `stride`) with uniform spacing h. scratch: 2T doubles.
void SplineMoments(const double* y, int stride, int T, double h, double* M, double* scratch) {
  // Tridiagonal: sub a_i = 1 (i ≥ 1), diag b, super c_i = 1 (i ≤ T−2), rhs d.
  double* c = scratch;      // modified super-diagonal
  double* d = scratch + T;  // modified rhs
  auto Y = [&](int i) { return y[static_cast<size_t>(i) * stride]; };
  const double k = 6.0 / (h * h);
  for (int i = 0; i < T; ++i) {
    double b, rhs;
    if (i == 0) {
      b = 2.0;
      rhs = k * (Y(1) - Y(0));
    } else if (i == T - 1) {
      b = 2.0;
      rhs = -k * (Y(T - 1) - Y(T - 2));
    } else {
      b = 4.0;
      rhs = k * (Y(i + 1) - 2.0 * Y(i) + Y(i - 1));
    }
    const double sup = i < T - 1 ? 1.0 : 0.0;
    if (i == 0) {
      c[i] = sup / b;
      d[i] = rhs / b;
    } else {
      const double denom = b - c[i - 1];  // sub-diagonal is 1
      c[i] = sup / denom;
      d[i] = (rhs - d[i - 1]) / denom;
    }
  }
  M[T - 1] = d[T - 1];
  for (int i = T - 2; i >= 0; --i) M[i] = d[i] - c[i] * M[i + 1];
}

double SplineVelocity(double yi, double yj, double Mi, double Mj, double h, double tau) {
  return -Mi * (h - tau) * (h - tau) / (2.0 * h) + Mj * tau * tau / (2.0 * h) + (yj - yi) / h -
         (Mj - Mi) * h / 6.0;
}

double SplineValue(double yi, double yj, double Mi, double Mj, double h, double tau) {
  const double u = h - tau;
  return Mi * u * u * u / (6.0 * h) + Mj * tau * tau * tau / (6.0 * h) +
         (yi - Mi * h * h / 6.0) * u / h + (yj - Mj * h * h / 6.0) * tau / h;
}

// Maxima of |s'|, |s''|, |s'''| of one DoF's spline at spacing h (moments M).
void SplineMaxima(const double* y, int stride, int T, double h, const double* M, double* vmax,
                  double* amax, double* jmax) {
  auto Y = [&](int i) { return y[static_cast<size_t>(i) * stride]; };
  double v = 0.0, a = 0.0, j = 0.0;
  for (int i = 0; i < T; ++i) a = std::max(a, std::abs(M[i]));
  for (int i = 0; i + 1 < T; ++i) {
    const double yi = Y(i), yj = Y(i + 1), Mi = M[i], Mj = M[i + 1];
    j = std::max(j, std::abs(Mj - Mi) / h);
    v = std::max(v, std::abs(SplineVelocity(yi, yj, Mi, Mj, h, 0.0)));
    v = std::max(v, std::abs(SplineVelocity(yi, yj, Mi, Mj, h, h)));
    if (Mi != Mj) {
      const double tau = Mi * h / (Mi - Mj);
      if (tau > 0.0 && tau < h) v = std::max(v, std::abs(SplineVelocity(yi, yj, Mi, Mj, h, tau)));
    }
  }
  *vmax = v;
  *amax = a;
  *jmax = j;
}

absl::Status CheckLimits(const Eigen::VectorXd& limits, int n, const char* what) {
  if (limits.size() == 0) return absl::OkStatus();
  if (limits.size() != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s limits have size %d, expected %d (one per DoF)", what, limits.size(), n));
  }
  for (int i = 0; i < n; ++i) {
    if (!(limits[i] > 0.0)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s limit of DoF %d is %g, must be > 0", what, i, limits[i]));
    }
  }
  return absl::OkStatus();
}

double Limit(const Eigen::VectorXd& limits, int i) {
  return limits.size() == 0 ? std::numeric_limits<double>::infinity() : limits[i];
}

}  // namespace

absl::StatusOr<TimedTrajectory> TimeScaleAndResample(const Eigen::MatrixXd& waypoints, double dt,
                                                     const Eigen::VectorXd& velocity_limits,
                                                     const Eigen::VectorXd& acceleration_limits,
                                                     const Eigen::VectorXd& jerk_limits,
                                                     const TimeScalingOptions& options) {
  const int n = static_cast<int>(waypoints.rows());
  const int T = static_cast<int>(waypoints.cols());
  if (T < 2)
    return absl::InvalidArgumentError(
        absl::StrFormat("time scaling needs >= 2 waypoints, got %d", T));
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("time scaling: dt = %g, must be finite and > 0", dt));
  }
  if (!(options.margin > 0.0 && options.margin <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("time scaling: margin = %g, must be in (0, 1]", options.margin));
  }
  if (!waypoints.allFinite())
    return absl::InvalidArgumentError("time scaling: non-finite waypoints");
  if (absl::Status s = CheckLimits(velocity_limits, n, "velocity"); !s.ok()) return s;
  if (absl::Status s = CheckLimits(acceleration_limits, n, "acceleration"); !s.ok()) return s;
  if (absl::Status s = CheckLimits(jerk_limits, n, "jerk"); !s.ok()) return s;

  const double m = options.margin;
  const bool spline = options.interpolation == Interpolation::kCubicSpline;
  std::vector<double> M(T), scratch(2 * T);
  Eigen::VectorXd V(n), A(n), J(n);  // maxima at h = 1
  for (int i = 0; i < n; ++i) {
    const double* y = waypoints.data() + i;  // column-major: stride n
    if (spline) {
      SplineMoments(y, n, T, 1.0, M.data(), scratch.data());
      SplineMaxima(y, n, T, 1.0, M.data(), &V[i], &A[i], &J[i]);
    } else {
      double v = 0.0, a = 0.0;
      for (int t = 0; t + 1 < T; ++t)
        v = std::max(v, std::abs(waypoints(i, t + 1) - waypoints(i, t)));
      for (int t = 1; t + 1 < T; ++t) {
        a = std::max(a,
                     std::abs(waypoints(i, t + 1) - 2.0 * waypoints(i, t) + waypoints(i, t - 1)));
      }
      V[i] = v;
      A[i] = a;
      J[i] = 0.0;
    }
  }
  double h_min = 0.0;
  for (int i = 0; i < n; ++i) {
    h_min = std::max(h_min, V[i] / (m * Limit(velocity_limits, i)));
    h_min = std::max(h_min, std::sqrt(A[i] / (m * Limit(acceleration_limits, i))));
    if (spline) h_min = std::max(h_min, std::cbrt(J[i] / (m * Limit(jerk_limits, i))));
  }
  double h = options.allow_speedup ? h_min : std::max(h_min, dt);
  if (!(h > 0.0)) h = dt;  // a motionless trajectory keeps its timing

  TimedTrajectory out;
  out.waypoints = waypoints;
  if (options.sample_dt > 0.0) {
    const double duration = (T - 1) * h;
    // Counted in double first: a tiny sample_dt (or a huge duration) must be
    // refused here, before the n × (K+1) allocation, not overflow a long.
    const double wanted = std::ceil(duration / options.sample_dt - 1e-9);
    if (!(wanted + 1 <= static_cast<double>(limits::kMaxTrajectorySamples))) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "time scaling: a %.6g s trajectory at sample_dt = %.6g s needs %.6g samples, above the "
          "limit of %d samples per trajectory (kMaxTrajectorySamples); use a larger "
          "interpolation_dt",
          duration, options.sample_dt, wanted + 1, limits::kMaxTrajectorySamples));
    }
    const long K = std::max<long>(1, static_cast<long>(wanted));
    h = static_cast<double>(K) * options.sample_dt / (T - 1);
    out.sample_dt = options.sample_dt;
    out.samples.resize(n, K + 1);
    for (int i = 0; i < n; ++i) {
      const double* y = waypoints.data() + i;
      if (spline) SplineMoments(y, n, T, h, M.data(), scratch.data());
      for (long k = 0; k <= K; ++k) {
        const double t = std::min(static_cast<double>(k) * options.sample_dt, (T - 1) * h);
        const int seg = std::min(static_cast<int>(t / h), T - 2);
        const double tau = t - seg * h;
        const double yi = waypoints(i, seg), yj = waypoints(i, seg + 1);
        out.samples(i, k) =
            spline ? SplineValue(yi, yj, M[seg], M[seg + 1], h, tau) : yi + (yj - yi) * tau / h;
      }
      // Both ends exactly (the spline formula at τ = 0 can be 1 ulp off):
      // consecutive segments must meet bit for bit.
      out.samples(i, 0) = waypoints(i, 0);
      out.samples(i, K) = waypoints(i, T - 1);
    }
  }
  out.dt = h;
  out.duration = (T - 1) * h;
  for (int i = 0; i < n; ++i) {
    out.max_velocity_ratio =
        std::max(out.max_velocity_ratio, V[i] / (h * Limit(velocity_limits, i)));
    out.max_acceleration_ratio =
        std::max(out.max_acceleration_ratio, A[i] / (h * h * Limit(acceleration_limits, i)));
    if (spline)
      out.max_jerk_ratio = std::max(out.max_jerk_ratio, J[i] / (h * h * h * Limit(jerk_limits, i)));
  }
  return out;
}

InterpolatedState Interpolate(const Eigen::MatrixXd& waypoints, double h, double t,
                              Interpolation interpolation) {
  const int n = static_cast<int>(waypoints.rows());
  const int T = static_cast<int>(waypoints.cols());
  InterpolatedState s{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  if (T == 0) return s;
  if (T == 1) {
    s.position = waypoints.col(0);
    return s;
  }
  t = std::clamp(t, 0.0, (T - 1) * h);
  const int seg = std::min(static_cast<int>(t / h), T - 2);
  const double tau = t - seg * h;
  std::vector<double> M(T), scratch(2 * T);
  for (int i = 0; i < n; ++i) {
    const double yi = waypoints(i, seg), yj = waypoints(i, seg + 1);
    if (interpolation == Interpolation::kCubicSpline) {
      SplineMoments(waypoints.data() + i, n, T, h, M.data(), scratch.data());
      s.position[i] = SplineValue(yi, yj, M[seg], M[seg + 1], h, tau);
      s.velocity[i] = SplineVelocity(yi, yj, M[seg], M[seg + 1], h, tau);
      s.acceleration[i] = M[seg] * (h - tau) / h + M[seg + 1] * tau / h;
    } else {
      s.position[i] = yi + (yj - yi) * tau / h;
      s.velocity[i] = (yj - yi) / h;
    }
  }
  return s;
}

}  // namespace automoma::trajopt
