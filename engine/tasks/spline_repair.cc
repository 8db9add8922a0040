#include "engine/tasks/spline_repair.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "absl/strings/str_format.h"
#include "engine/common/limits.h"
#include "engine/common/status_macros.h"

namespace automoma::tasks {
namespace {

void ClampIntoLimits(const Model& model, Eigen::MatrixXd& S) {
  for (int i = 0; i < S.rows() && i < model.num_dofs; ++i)
    S.row(i) = S.row(i).cwiseMax(model.lower[i]).cwiseMin(model.upper[i]);
}

// A limit vector entry (empty vector or +∞: no limit).
double LimitAt(const Eigen::VectorXd& v, int i) {
  return v.size() == 0 ? std::numeric_limits<double>::infinity() : v[i];
}

}  // namespace

Eigen::MatrixXd InsertMidpoints(const Eigen::MatrixXd& knots) {
  const Eigen::Index K = knots.cols();
  if (K < 2) return knots;
  Eigen::MatrixXd out(knots.rows(), 2 * K - 1);
  for (Eigen::Index k = 0; k < K; ++k) {
    out.col(2 * k) = knots.col(k);
    if (k + 1 < K) out.col(2 * k + 1) = 0.5 * (knots.col(k) + knots.col(k + 1));
  }
  return out;
}

absl::StatusOr<trajopt::TimedTrajectory> TimeStraightSegments(
    const Eigen::MatrixXd& knots, const Eigen::VectorXd& velocity_limits,
    const Eigen::VectorXd& acceleration_limits, const Eigen::VectorXd& jerk_limits,
    double sample_dt, double margin) {
  const int n = static_cast<int>(knots.rows());
  if (knots.cols() < 1 || n < 1)
    return absl::InvalidArgumentError("TimeStraightSegments: no knots");
  if (!knots.allFinite())
    return absl::InvalidArgumentError("TimeStraightSegments: non-finite knots");
  if (!(sample_dt > 0.0) || !std::isfinite(sample_dt))
    return absl::InvalidArgumentError("TimeStraightSegments: sample_dt must be > 0");
  if (!(margin > 0.0 && margin <= 1.0))
    return absl::InvalidArgumentError("TimeStraightSegments: margin must be in (0, 1]");
  for (const Eigen::VectorXd* v : {&velocity_limits, &acceleration_limits, &jerk_limits}) {
    if (v->size() != 0 && v->size() != n)
      return absl::InvalidArgumentError("TimeStraightSegments: a limit vector's size is not n");
    if (v->size() != 0 && !(v->array() > 0.0).all())
      return absl::InvalidArgumentError("TimeStraightSegments: limits must be > 0");
  }
  // Quintic smoothstep maxima (header comment).
  constexpr double kMaxVelocity = 15.0 / 8.0;
  const double kMaxAcceleration = 10.0 / std::sqrt(3.0);
  constexpr double kMaxJerk = 60.0;
  std::vector<int> steps;  // samples per segment (0: repeated knot)
  int64_t total = 1;
  for (Eigen::Index j = 0; j + 1 < knots.cols(); ++j) {
    const Eigen::VectorXd delta = knots.col(j + 1) - knots.col(j);
    if (delta.cwiseAbs().maxCoeff() <= 1e-12) {
      steps.push_back(0);
      continue;
    }
    double D = 0.0;
    for (int i = 0; i < n; ++i) {
      const double d = std::abs(delta[i]);
      if (d == 0.0) continue;
      const double v = LimitAt(velocity_limits, i), a = LimitAt(acceleration_limits, i),
                   jk = LimitAt(jerk_limits, i);
      if (std::isfinite(v)) D = std::max(D, kMaxVelocity * d / (margin * v));
      if (std::isfinite(a)) D = std::max(D, std::sqrt(kMaxAcceleration * d / (margin * a)));
      if (std::isfinite(jk)) D = std::max(D, std::cbrt(kMaxJerk * d / (margin * jk)));
    }
    const double k = std::max(1.0, std::ceil(D / sample_dt - 1e-9));
    if (!(total + k <= static_cast<double>(limits::kMaxTrajectorySamples))) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "TimeStraightSegments: more than %d samples (kMaxTrajectorySamples) at %g s",
          limits::kMaxTrajectorySamples, sample_dt));
    }
    steps.push_back(static_cast<int>(k));
    total += static_cast<int64_t>(k);
  }
  trajopt::TimedTrajectory out;
  out.samples.resize(n, total);
  out.samples.col(0) = knots.col(0);
  Eigen::Index c = 1;
  for (Eigen::Index j = 0; j + 1 < knots.cols(); ++j) {
    const int K = steps[j];
    const Eigen::VectorXd delta = knots.col(j + 1) - knots.col(j);
    for (int k = 1; k <= K; ++k) {
      const double u = static_cast<double>(k) / K;
      const double s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
      // The last sample is the knot itself, exactly.
      out.samples.col(c++) =
          k == K ? Eigen::VectorXd(knots.col(j + 1)) : Eigen::VectorXd(knots.col(j) + s * delta);
    }
  }
  out.sample_dt = sample_dt;
  out.waypoints = out.samples;
  out.dt = sample_dt;
  out.duration = static_cast<double>(total - 1) * sample_dt;
  // Ratios of the profile at its chosen durations (≤ margin by construction).
  for (Eigen::Index j = 0; j + 1 < knots.cols(); ++j) {
    if (steps[j] == 0) continue;
    const double D = steps[j] * sample_dt;
    const Eigen::VectorXd delta = knots.col(j + 1) - knots.col(j);
    for (int i = 0; i < n; ++i) {
      const double d = std::abs(delta[i]);
      const double v = LimitAt(velocity_limits, i), a = LimitAt(acceleration_limits, i),
                   jk = LimitAt(jerk_limits, i);
      if (std::isfinite(v))
        out.max_velocity_ratio = std::max(out.max_velocity_ratio, kMaxVelocity * d / D / v);
      if (std::isfinite(a)) {
        out.max_acceleration_ratio =
            std::max(out.max_acceleration_ratio, kMaxAcceleration * d / (D * D) / a);
      }
      if (std::isfinite(jk))
        out.max_jerk_ratio = std::max(out.max_jerk_ratio, kMaxJerk * d / (D * D * D) / jk);
    }
  }
  return out;
}

validate::ValidationReport ValidatePolyline(const validate::ValidationContext& context,
                                            const Eigen::MatrixXd& knots,
                                            const validate::ValidationOptions& validation,
                                            const StopCondition& stop) {
  Data data(context.vkc->model);
  if (knots.cols() == 1) return validate::ValidateState(context, knots.col(0), data, validation);
  validate::ValidationReport r;
  r.valid = true;
  r.num_waypoints = static_cast<int>(knots.cols());
  for (Eigen::Index t = 0; t + 1 < knots.cols(); ++t) {
    if (const StopReason why = stop.Check(); why != StopReason::kNone) {
      r.valid = false;
      r.stop_reason = why;
      r.waypoint = static_cast<int>(t);
      r.message = "stopped";
      return r;
    }
    validate::ValidationReport s =
        validate::ValidateSegment(context, knots.col(t), knots.col(t + 1), data, validation);
    r.poses_checked += s.poses_checked;
    if (!s.valid) {
      s.waypoint = static_cast<int>(t) + std::max(s.waypoint, 0);
      s.num_waypoints = r.num_waypoints;
      s.poses_checked = r.poses_checked;
      return s;
    }
    r.world_collision_checked = s.world_collision_checked;
    r.self_collision_checked = s.self_collision_checked;
  }
  return r;
}

absl::StatusOr<RepairedTrajectory> TimeScaleAndValidate(
    const validate::ValidationContext& context, const VkcDofVectors& dof,
    const Eigen::MatrixXd& waypoints, double dt, const SplineRepairOptions& options,
    const validate::ValidationOptions& validation, const StopCondition& stop) {
  if (context.vkc == nullptr)
    return absl::InvalidArgumentError("TimeScaleAndValidate: no VKC in the context");
  const Model& model = context.vkc->model;
  if (waypoints.rows() != model.num_dofs || waypoints.cols() < 2) {
    return absl::InvalidArgumentError(
        absl::StrFormat("TimeScaleAndValidate: waypoints must be %d × (≥ 2), not %d × %d",
                        model.num_dofs, waypoints.rows(), waypoints.cols()));
  }
  if (!(options.sample_dt > 0.0) || options.max_repairs < 0) {
    return absl::InvalidArgumentError(
        "TimeScaleAndValidate: sample_dt must be > 0 and max_repairs ≥ 0");
  }
  trajopt::TimeScalingOptions ts;
  ts.sample_dt = options.sample_dt;
  ts.margin = options.margin;
  RepairedTrajectory out;
  auto scale_and_check = [&](const Eigen::MatrixXd& knots, double h) -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(
        out.timed, trajopt::TimeScaleAndResample(knots, h, dof.velocity_limits,
                                                 dof.acceleration_limits, dof.jerk_limits, ts));
    ClampIntoLimits(model, out.timed.samples);
    out.report = validate::ValidateTrajectory(context, out.timed.samples, out.timed.sample_dt,
                                              validation, stop);
    ++out.validations;
    out.valid = out.report.valid;
    return absl::OkStatus();
  };
  AUTOMOMA_RETURN_IF_ERROR(scale_and_check(waypoints, dt));
  out.unrepaired = out.report;
  if (out.valid || out.report.stop_reason != StopReason::kNone) return out;

  out.polyline_checked = true;
  const validate::ValidationReport polyline =
      ValidatePolyline(context, waypoints, validation, stop);
  out.polyline_valid = polyline.valid;
  if (!polyline.valid) return out;  // nothing to repair toward: the knots' chords collide

  Eigen::MatrixXd knots = waypoints;
  double h = dt;
  for (int k = 1; k <= options.max_repairs; ++k) {
    knots = InsertMidpoints(knots);
    h *= 0.5;
    out.repairs = k;
    AUTOMOMA_RETURN_IF_ERROR(scale_and_check(knots, h));
    if (out.valid || out.report.stop_reason != StopReason::kNone) return out;
  }
  if (!options.straight_fallback) return out;
  AUTOMOMA_ASSIGN_OR_RETURN(
      trajopt::TimedTrajectory straight,
      TimeStraightSegments(waypoints, dof.velocity_limits, dof.acceleration_limits, dof.jerk_limits,
                           options.sample_dt, options.margin));
  out.timed = std::move(straight);
  ClampIntoLimits(model, out.timed.samples);
  out.timed.waypoints = out.timed.samples;
  out.straight_segments = true;
  out.report = validate::ValidateTrajectory(context, out.timed.samples, out.timed.sample_dt,
                                            validation, stop);
  ++out.validations;
  out.valid = out.report.valid;
  return out;
}

}  // namespace automoma::tasks
