#pragma once
// What a planner returns is what was validated: time scaling of optimized
// waypoints, the exact check of the samples actually sent, and the repair
// of a spline that leaves the waypoints' validity.
//
// The problem. Trajopt's waypoints X = [x_0 … x_{T−1}] are checked as a
// polyline (its collision terms, and the validator's CheckMotion, test the
// straight segments). What is returned is the clamped cubic spline through
// them (time_scaling.h), resampled at sample_dt; between knots the spline
// bulges off the chords by O(h²·curvature), and near an obstacle that
// bulge can collide where every chord is free (bench_plan_franka: 3 of 92
// valid trajectories).
//
// Repair (TimeScaleAndValidate). 1. Time scale X at dt, resample at
// sample_dt, clamp the samples into the joint limits, validate the samples
// (validate::ValidateTrajectory at sample_dt). Valid: done. 2. Otherwise,
// when the knot polyline itself is valid (validate::ValidateSegment on
// every x_t → x_{t+1}), densify the knots: insert the midpoint of every
// segment (T → 2T − 1, the spacing dt → dt/2 so the least duration stays
// (T−1)·dt), time scale and validate again, up to max_repairs times. The
// denser spline interpolates points ON the chords, so its deviation from
// the polyline shrinks with the spacing (a cubic spline of a polyline
// deviates by O(h · corner angle), decaying geometrically away from each
// corner). 3. Last resort (straight_fallback): TimeStraightSegments on the
// original knots — rest at every knot, the samples exactly on the chords,
// so a valid polyline gives valid samples (limits by construction).
//
// Straight-segment timing (TimeStraightSegments). Per segment p_j → p_{j+1},
// Δ = p_{j+1} − p_j, the quintic rest-to-rest profile
//   q(τ) = p_j + σ(τ/D) Δ,  σ(u) = 10u³ − 15u⁴ + 6u⁵,
//   max σ' = 15/8,  max |σ''| = 10/√3,  max |σ'''| = 60,
// with the shortest duration D meeting every finite limit with the margin m,
//   D = max_i max(15/8 |Δ_i| / (m v_i), √(10/√3 |Δ_i| / (m a_i)), ∛(60 |Δ_i| / (m j_i))),
// rounded up to a whole number of sample_dt, sampled at sample_dt (every
// knot is a sample). Velocity and acceleration vanish at every knot, so
// the samples' finite differences (window averages of q' and q'') obey the
// limits across knots too. The result's waypoints are its samples
// (dt = sample_dt): the timing between knots is not uniform.
//
// Cost: a time scaling O(n·T) and a resampling O(n·K); each validation
// O(K · FCL pairs) plus CheckMotion between samples; the polyline check
// O(T) segments. At most 2 + max_repairs validations.

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "engine/common/stop.h"
#include "engine/trajopt/time_scaling.h"
#include "engine/validate/validator.h"
#include "engine/vkc/vkc.h"

namespace automoma::tasks {

struct SplineRepairOptions {
  double sample_dt = 0.02;  // s, > 0
  int max_repairs = 3;      // densifications (≥ 0)
  bool straight_fallback = true;
  double margin = 0.95;  // of the limits, (0, 1] (time scaling and straight segments)
};

struct RepairedTrajectory {
  bool valid = false;
  trajopt::TimedTrajectory timed;  // the returned trajectory (samples at sample_dt)
  int repairs = 0;                 // densifications before it validated (or tried)
  bool straight_segments = false;  // timed is TimeStraightSegments' (the last resort)
  /// The knot polyline was checked (the first spline failed) and is valid.
  bool polyline_checked = false, polyline_valid = false;
  validate::ValidationReport report;      // of timed.samples
  validate::ValidationReport unrepaired;  // of the first spline's samples
  int validations = 0;                    // ValidateTrajectory calls
};

/// The repair of the header comment. `context` validates, `dof` gives the
/// velocity/acceleration/jerk limits (size n), the position clamp uses
/// context.vkc->model's limits. Errors: InvalidArgument (sizes, options)
/// and TimeScaleAndResample's. A fired `stop` ends with valid = false and
/// report.stop_reason set.
absl::StatusOr<RepairedTrajectory> TimeScaleAndValidate(
    const validate::ValidationContext& context, const VkcDofVectors& dof,
    const Eigen::MatrixXd& waypoints, double dt, const SplineRepairOptions& options,
    const validate::ValidationOptions& validation, const StopCondition& stop = {});

/// The rest-at-every-knot timing of the header comment for `knots` (n × K,
/// K ≥ 1; repeated knots are skipped). Errors: InvalidArgument (sizes,
/// non-finite values, sample_dt ≤ 0, margin outside (0, 1]), and more than
/// limits::kMaxTrajectorySamples samples.
absl::StatusOr<trajopt::TimedTrajectory> TimeStraightSegments(
    const Eigen::MatrixXd& knots, const Eigen::VectorXd& velocity_limits,
    const Eigen::VectorXd& acceleration_limits, const Eigen::VectorXd& jerk_limits,
    double sample_dt, double margin = 0.95);

/// `knots` with the midpoint of every segment inserted (n × (2K − 1)).
Eigen::MatrixXd InsertMidpoints(const Eigen::MatrixXd& knots);

/// validate::ValidateSegment on every segment of the polyline (the first
/// failure, or valid). A single column: ValidateState.
validate::ValidationReport ValidatePolyline(const validate::ValidationContext& context,
                                            const Eigen::MatrixXd& knots,
                                            const validate::ValidationOptions& validation,
                                            const StopCondition& stop = {});

}  // namespace automoma::tasks
