// TimeScaleAndResample (engine/trajopt/time_scaling.h) against its contract,
// checked from the output alone: the samples start and end exactly at the
// first and last waypoints and pass through every waypoint whose time falls
// on the sample grid; the grid is uniform with K·sample_dt = (T−1)·h; the
// finite differences of the samples (independent of the spline's moments)
// stay within margin × the velocity, acceleration and jerk limits, and come
// close to them where a limit binds (the scaling is the smallest feasible
// one); the optimizer's spacing is kept unless allow_speedup; the errors.

#include "engine/trajopt/time_scaling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "engine/common/limits.h"
#include "tests/common/status_matchers.h"

namespace automoma::trajopt {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

// n × T waypoints: a smooth random walk (each DoF a sum of a ramp and
// sines), so that velocity, acceleration and jerk all vary along the path.
Eigen::MatrixXd Waypoints(int n, int T, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd X(n, T);
  for (int i = 0; i < n; ++i) {
    const double a = u(rng), b = u(rng), c = u(rng), w = 2.0 + u(rng);
    for (int t = 0; t < T; ++t) {
      const double s = static_cast<double>(t) / (T - 1);
      X(i, t) = a * s + b * std::sin(w * s * 3.0) + 0.3 * c * std::cos(5.0 * s);
    }
  }
  return X;
}

// Per DoF, max over the samples of |k-th finite difference| / sample_dt^k
// (k = 1: velocity, 2: acceleration, 3: jerk).
Eigen::VectorXd MaxFiniteDifference(const Eigen::MatrixXd& S, double sdt, int order) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(S.rows());
  Eigen::MatrixXd D = S;
  for (int k = 0; k < order; ++k) D = (D.rightCols(D.cols() - 1) - D.leftCols(D.cols() - 1)).eval();
  if (D.cols() == 0) return out;
  out = D.cwiseAbs().rowwise().maxCoeff() / std::pow(sdt, order);
  return out;
}

struct Limits {
  Eigen::VectorXd v, a, j;
};
Limits MakeLimits() {
  Limits l;
  l.v = Eigen::Vector3d(1.0, 0.5, 2.0);
  l.a = Eigen::Vector3d(2.0, 1.0, 3.0);
  l.j = Eigen::Vector3d(10.0, 5.0, 20.0);
  return l;
}

// The sample grid and the end/waypoint hits, common to both interpolations.
void ExpectGridAndWaypoints(const TimedTrajectory& r, const Eigen::MatrixXd& X, double sample_dt) {
  const int T = static_cast<int>(X.cols());
  ASSERT_GE(r.samples.cols(), 2);
  ASSERT_EQ(r.samples.rows(), X.rows());
  EXPECT_EQ(r.sample_dt, sample_dt);
  const long K = r.samples.cols() - 1;
  EXPECT_NEAR(r.duration, (T - 1) * r.dt, 1e-12 * r.duration);
  EXPECT_NEAR(K * sample_dt, r.duration, 1e-9 * r.duration)
      << "the duration is a whole number of samples";
  EXPECT_EQ(r.waypoints, X) << "the waypoints come back unchanged";
  // First and last samples: exactly the end waypoints.
  for (int i = 0; i < X.rows(); ++i) {
    EXPECT_EQ(r.samples(i, 0), X(i, 0)) << "DoF " << i;
    EXPECT_EQ(r.samples(i, K), X(i, T - 1)) << "DoF " << i;
  }
  // Waypoint t sits at time t·h = t·K/(T−1) samples: on the grid when
  // (T−1) divides t·K; there the sample is the waypoint.
  int hits = 0;
  for (int t = 0; t < T; ++t) {
    if ((t * K) % (T - 1) != 0) continue;
    ++hits;
    const long k = t * K / (T - 1);
    EXPECT_LT((r.samples.col(k) - X.col(t)).cwiseAbs().maxCoeff(), 1e-9)
        << "waypoint " << t << " at sample " << k;
  }
  EXPECT_GE(hits, 2);
}

TEST(TimeScaleAndResample, SplineSamplesMeetEveryLimitByFiniteDifferences) {
  const Eigen::MatrixXd X = Waypoints(3, 12, 1);
  const Limits l = MakeLimits();
  TimeScalingOptions o;  // spline, margin 0.95, sample_dt 0.02
  ASSERT_OK_AND_ASSIGN(const TimedTrajectory r, TimeScaleAndResample(X, 0.01, l.v, l.a, l.j, o));
  ExpectGridAndWaypoints(r, X, o.sample_dt);
  const double slack = 1.0 + 1e-6;
  const Eigen::VectorXd v = MaxFiniteDifference(r.samples, o.sample_dt, 1);
  const Eigen::VectorXd a = MaxFiniteDifference(r.samples, o.sample_dt, 2);
  const Eigen::VectorXd j = MaxFiniteDifference(r.samples, o.sample_dt, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(v[i], o.margin * l.v[i] * slack) << "DoF " << i;
    EXPECT_LE(a[i], o.margin * l.a[i] * slack) << "DoF " << i;
    EXPECT_LE(j[i], o.margin * l.j[i] * slack) << "DoF " << i;
  }
  EXPECT_LE(r.max_velocity_ratio, o.margin * slack);
  EXPECT_LE(r.max_acceleration_ratio, o.margin * slack);
  EXPECT_LE(r.max_jerk_ratio, o.margin * slack);
  EXPECT_GT(r.dt, 0.01) << "the limits, not the optimizer's dt, set the timing here";
}

// Fine samples: the finite differences approach the derivatives, so the
// binding limit is met to within a few percent (the spacing is the smallest
// feasible one, up to rounding to the grid), not just respected.
TEST(TimeScaleAndResample, TheBindingLimitIsReachedWithFineSamples) {
  const Eigen::MatrixXd X = Waypoints(3, 12, 2);
  const double inf = std::numeric_limits<double>::infinity();
  TimeScalingOptions o;
  o.sample_dt = 1e-3;
  for (const int which : {0, 1, 2}) {  // only velocity / acceleration / jerk limited
    SCOPED_TRACE(which);
    Limits l = MakeLimits();
    if (which != 0) l.v = Eigen::Vector3d::Constant(inf);
    if (which != 1) l.a = Eigen::Vector3d::Constant(inf);
    if (which != 2) l.j = Eigen::Vector3d::Constant(inf);
    ASSERT_OK_AND_ASSIGN(const TimedTrajectory r, TimeScaleAndResample(X, 1e-3, l.v, l.a, l.j, o));
    ExpectGridAndWaypoints(r, X, o.sample_dt);
    const Eigen::VectorXd& limit = which == 0 ? l.v : which == 1 ? l.a : l.j;
    const Eigen::VectorXd fd = MaxFiniteDifference(r.samples, o.sample_dt, which + 1);
    const double ratio = (fd.array() / limit.array()).maxCoeff();
    EXPECT_LE(ratio, o.margin * (1.0 + 1e-6));
    EXPECT_GE(ratio, o.margin * 0.97) << "the scaling is not the tightest";
  }
}

TEST(TimeScaleAndResample, LinearSamplesMeetTheVelocityLimitAndTheWaypointAccelerations) {
  const Eigen::MatrixXd X = Waypoints(3, 9, 3);
  const Limits l = MakeLimits();
  TimeScalingOptions o;
  o.interpolation = Interpolation::kLinear;
  ASSERT_OK_AND_ASSIGN(const TimedTrajectory r, TimeScaleAndResample(X, 0.01, l.v, l.a, l.j, o));
  ExpectGridAndWaypoints(r, X, o.sample_dt);
  const Eigen::VectorXd v = MaxFiniteDifference(r.samples, o.sample_dt, 1);
  for (int i = 0; i < 3; ++i) EXPECT_LE(v[i], o.margin * l.v[i] * (1.0 + 1e-6)) << "DoF " << i;
  // Linear: only the waypoints' finite-difference acceleration is limited.
  const Eigen::VectorXd a = MaxFiniteDifference(X, r.dt, 2);
  for (int i = 0; i < 3; ++i) EXPECT_LE(a[i], o.margin * l.a[i] * (1.0 + 1e-6)) << "DoF " << i;
  // Every sample lies on its waypoint segment.
  const long K = r.samples.cols() - 1;
  const int T = static_cast<int>(X.cols());
  for (long k = 0; k <= K; ++k) {
    const double t = k * o.sample_dt / r.dt;  // in waypoint units
    const int seg = std::min(static_cast<int>(t), T - 2);
    const double s = t - seg;
    const Eigen::VectorXd expected = X.col(seg) + s * (X.col(seg + 1) - X.col(seg));
    ASSERT_LT((r.samples.col(k) - expected).cwiseAbs().maxCoeff(), 1e-9) << "sample " << k;
  }
  EXPECT_EQ(r.max_jerk_ratio, 0.0);
}

TEST(TimeScaleAndResample, KeepsTheOptimizersSpacingUnlessSpeedupIsAllowed) {
  const Eigen::MatrixXd X = Waypoints(3, 10, 4);
  const Limits l = MakeLimits();
  TimeScalingOptions o;
  o.sample_dt = 0.0;           // no resampling: h itself
  const double slow_dt = 5.0;  // far slower than the limits need
  ASSERT_OK_AND_ASSIGN(const TimedTrajectory kept,
                       TimeScaleAndResample(X, slow_dt, l.v, l.a, l.j, o));
  EXPECT_EQ(kept.dt, slow_dt);
  EXPECT_EQ(kept.duration, 9 * slow_dt);
  EXPECT_EQ(kept.samples.size(), 0) << "sample_dt <= 0: no resampling";
  EXPECT_LT(kept.max_velocity_ratio, o.margin);
  o.allow_speedup = true;
  ASSERT_OK_AND_ASSIGN(const TimedTrajectory fast,
                       TimeScaleAndResample(X, slow_dt, l.v, l.a, l.j, o));
  EXPECT_LT(fast.dt, slow_dt);
  // The smallest feasible spacing: the largest ratio is the margin.
  const double top =
      std::max({fast.max_velocity_ratio, fast.max_acceleration_ratio, fast.max_jerk_ratio});
  EXPECT_NEAR(top, o.margin, 1e-9);
  // No limits at all: nothing to scale for, the spacing is dt.
  ASSERT_OK_AND_ASSIGN(
      const TimedTrajectory unlimited,
      TimeScaleAndResample(X, 0.3, Eigen::VectorXd(), Eigen::VectorXd(), Eigen::VectorXd(), o));
  EXPECT_EQ(unlimited.dt, 0.3);
  EXPECT_EQ(unlimited.max_velocity_ratio, 0.0);
}

TEST(TimeScaleAndResample, AMotionlessTrajectoryKeepsItsTimingAndStaysPut) {
  const Eigen::MatrixXd X = Eigen::MatrixXd::Constant(2, 5, 0.25);
  TimeScalingOptions o;
  o.allow_speedup = true;
  const Eigen::Vector2d one(1, 1);
  ASSERT_OK_AND_ASSIGN(const TimedTrajectory r, TimeScaleAndResample(X, 0.1, one, one, one, o));
  EXPECT_DOUBLE_EQ(r.duration, 0.4);
  ExpectGridAndWaypoints(r, X, o.sample_dt);
  EXPECT_EQ(r.samples.cols(), 21);
  EXPECT_LT((r.samples.array() - 0.25).abs().maxCoeff(), 1e-15);
}

TEST(TimeScaleAndResample, ErrorsNameTheProblem) {
  const Eigen::MatrixXd X = Waypoints(3, 6, 5);
  const Limits l = MakeLimits();
  const TimeScalingOptions o;
  const auto kInvalid = absl::StatusCode::kInvalidArgument;
  EXPECT_THAT(TimeScaleAndResample(X.leftCols(1), 0.1, l.v, l.a, l.j, o).status(),
              StatusIs(kInvalid, HasSubstr(">= 2 waypoints")));
  EXPECT_THAT(TimeScaleAndResample(X, 0.0, l.v, l.a, l.j, o).status(),
              StatusIs(kInvalid, HasSubstr("dt")));
  EXPECT_THAT(
      TimeScaleAndResample(X, std::numeric_limits<double>::infinity(), l.v, l.a, l.j, o).status(),
      StatusIs(kInvalid, HasSubstr("dt")));
  EXPECT_THAT(TimeScaleAndResample(X, 0.1, Eigen::Vector2d(1, 1), l.a, l.j, o).status(),
              StatusIs(kInvalid, HasSubstr("velocity limits have size 2, expected 3")));
  EXPECT_THAT(TimeScaleAndResample(X, 0.1, l.v, Eigen::Vector3d(1, 0, 1), l.j, o).status(),
              StatusIs(kInvalid, HasSubstr("acceleration limit of DoF 1")));
  EXPECT_THAT(TimeScaleAndResample(X, 0.1, l.v, l.a, Eigen::Vector3d(1, 1, -2), o).status(),
              StatusIs(kInvalid, HasSubstr("jerk limit of DoF 2")));
  TimeScalingOptions bad = o;
  bad.margin = 1.5;
  EXPECT_THAT(TimeScaleAndResample(X, 0.1, l.v, l.a, l.j, bad).status(),
              StatusIs(kInvalid, HasSubstr("margin")));
  Eigen::MatrixXd nan = X;
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(TimeScaleAndResample(nan, 0.1, l.v, l.a, l.j, o).status(),
              StatusIs(kInvalid, HasSubstr("non-finite")));
}

// Issue #14: the sample count (duration / sample_dt) is checked before the
// n × (K+1) allocation; 1e-12 s used to abort with std::bad_alloc and 1e-9
// to 1e-6 s asked for gigabytes.
TEST(TimeScaleAndResample, ATinySampleSpacingIsRefusedBeforeAllocating) {
  const Eigen::MatrixXd X = Waypoints(3, 6, 5);
  const Limits l = MakeLimits();
  for (const double sample_dt : {1e-300, 1e-12, 1e-9, 1e-6}) {
    TimeScalingOptions o;
    o.sample_dt = sample_dt;
    EXPECT_THAT(TimeScaleAndResample(X, 0.1, l.v, l.a, l.j, o).status(),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("kMaxTrajectorySamples")))
        << sample_dt;
  }
  // The limit itself is reachable: the same trajectory at a spacing that
  // just fits, and the default spacing, both resample.
  TimeScalingOptions fits;
  ASSERT_OK_AND_ASSIGN(const TimedTrajectory ref,
                       TimeScaleAndResample(X, 0.1, l.v, l.a, l.j, fits));
  fits.sample_dt = ref.duration / (limits::kMaxTrajectorySamples - 10);
  ASSERT_OK_AND_ASSIGN(const TimedTrajectory fine,
                       TimeScaleAndResample(X, 0.1, l.v, l.a, l.j, fits));
  EXPECT_LE(fine.samples.cols(), limits::kMaxTrajectorySamples);
  EXPECT_GT(fine.samples.cols(), limits::kMaxTrajectorySamples / 2);
}

}  // namespace
}  // namespace automoma::trajopt
