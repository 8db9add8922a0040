#pragma once
// Time scaling and resampling of an optimized trajectory.
//
// Input: waypoints X = [x_0 … x_{T−1}] (n × T, one column per waypoint,
// units of the DoFs: rad or m) at uniform spacing dt (s), and per-DoF limits
// v_max (rad/s or m/s), a_max (/s²), j_max (/s³); +∞ = no limit.
//
// Interpolation (our choice, documented here):
//  - kCubicSpline (default): per DoF, the C² cubic spline through the
//    waypoints with uniform knot spacing h and CLAMPED ends (zero velocity
//    at t = 0 and t = (T−1)h: the robot starts and ends at rest). On
//    segment [t_i, t_i + h], with moments M_i = s''(t_i):
//      s'(t_i + τ)  = −M_i (h−τ)²/(2h) + M_{i+1} τ²/(2h) + (x_{i+1}−x_i)/h
//                     − (M_{i+1} − M_i) h/6,
//      s''          linear from M_i to M_{i+1},  s''' = (M_{i+1} − M_i)/h.
//    Moments from the tridiagonal system (Thomas algorithm, O(T) per DoF).
//  - kLinear: piecewise linear; velocity = the finite difference
//    (x_{i+1} − x_i)/h, acceleration is impulsive at the knots, so only the
//    finite-difference acceleration at the WAYPOINTS, (x_{i+1} − 2x_i +
//    x_{i−1})/h², is limited, and jerk is not. Resampled finite
//    differences can exceed a_max between waypoints; prefer the spline.
// Chain closure holds at the waypoints only; between them the interpolant
// leaves the constraint manifold by O(h²·curvature) — the validator checks
// it (DESIGN.md §3 step 4).
//
// Uniform time scaling. For uniform knots the spline's SHAPE does not
// depend on h; its derivatives scale as v ∝ 1/h, a ∝ 1/h², j ∝ 1/h³. With
// V_i, A_i, J_i the exact maxima of |s'|, |s''|, |s'''| of DoF i at h = 1
// (velocity: at segment ends or at the vertex where s'' = 0; acceleration:
// at the knots; jerk: piecewise constant), the smallest feasible spacing is
//   h_min = max_i max(V_i/(m·v_max,i), √(A_i/(m·a_max,i)), ∛(J_i/(m·j_max,i)))
// with m = TimeScalingOptions::margin ∈ (0, 1]. The scaled spacing is
// h = max(h_min, dt) (or h_min when allow_speedup), then, when resampling,
// rounded UP so that the duration (T−1)h is a whole number K of
// sample_dt: h = K·sample_dt/(T−1). Samples are s(k·sample_dt), k = 0..K,
// exactly hitting every waypoint time that falls on the grid and the last
// waypoint. Finite differences of the samples are averages of s', s'' over
// windows, so they obey the same limits.
//
// Cost O(n·T) for scaling, O(n·K) for resampling.

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace automoma::trajopt {

enum class Interpolation { kCubicSpline, kLinear };

struct TimeScalingOptions {
  Interpolation interpolation = Interpolation::kCubicSpline;
  /// Limits are met with this factor to spare (0 < margin ≤ 1).
  double margin = 0.95;
  /// Allow a smaller spacing than the optimizer's dt (faster motion) when the
  /// limits permit; false keeps at least the optimizer's timing.
  bool allow_speedup = false;
  /// Output sample spacing (s); ≤ 0 = no resampling.
  double sample_dt = 0.02;
};

struct TimedTrajectory {
  Eigen::MatrixXd waypoints;  // n × T, unchanged values
  double dt = 0.0;            // scaled waypoint spacing h (s)
  double duration = 0.0;      // (T−1)·h (s)
  Eigen::MatrixXd samples;    // n × (K+1), empty without resampling
  double sample_dt = 0.0;     // s
  /// Largest |derivative| / limit over DoFs and time of the interpolant at
  /// the scaled spacing (≤ margin by construction; 0 where limits are ∞).
  double max_velocity_ratio = 0.0;
  double max_acceleration_ratio = 0.0;
  double max_jerk_ratio = 0.0;  // spline only
};

/// Scales and resamples (see the header comment). Errors (InvalidArgument):
/// fewer than 2 waypoints, dt ≤ 0 or non-finite, a limit vector whose size
/// is not n (an empty one = no limits), a non-positive limit, margin outside
/// (0, 1], non-finite waypoints, and a resampling that would hold more
/// than limits::kMaxTrajectorySamples samples (checked before allocating).
absl::StatusOr<TimedTrajectory> TimeScaleAndResample(const Eigen::MatrixXd& waypoints, double dt,
                                                     const Eigen::VectorXd& velocity_limits,
                                                     const Eigen::VectorXd& acceleration_limits,
                                                     const Eigen::VectorXd& jerk_limits,
                                                     const TimeScalingOptions& options);

/// The interpolant's value, velocity and acceleration of every DoF at time t
/// ∈ [0, (T−1)h] (clamped), for waypoints at spacing h. Allocates the
/// spline moments each call: for tests and validators, not hot loops.
struct InterpolatedState {
  Eigen::VectorXd position, velocity, acceleration;
};
InterpolatedState Interpolate(const Eigen::MatrixXd& waypoints, double h, double t,
                              Interpolation interpolation);

}  // namespace automoma::trajopt
