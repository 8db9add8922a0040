#pragma once
// Geometric paths in joint space over the exact checker: the seeds that
// trajopt falls back to when its own fail (cuRobo's graph seeds play the
// same part), and the last-resort plan when trajopt cannot smooth them.
//
// Planner (PlanGeometricPath). OMPL's RRT-Connect on a RealVectorStateSpace
// bounded by the model's joint limits (continuous DoFs: the state space is
// bounded to [start − π, start + π] so a path never turns further than half
// a turn); state validity = the validation context's exact checks at one
// configuration (world, floor with its excused links, self under the mask:
// validate::ValidationContext); motion validity = the same checks along the
// straight segment at the validation's motion_resolution (CheckMotion, the
// check ValidateTrajectory applies between samples), so every returned edge
// is exactly valid. Then simplification to OMPL's fixed point
// (shortcutting, vertex reduction, B-spline smoothing, each step kept only
// when the path stays valid under the same checker).
// Randomness: OMPL's RNG seeded from `seed` per call (deterministic for a
// seed and a single thread). Budget: options.time_budget_s and `stop`.
//
// Resampling (ResamplePath). A polyline P = [p_0 … p_K] (n × (K+1)) to
// exactly T columns spaced uniformly in weighted arc length
// s = Σ ‖w ⊙ (p_{k+1} − p_k)‖, vertices kept where T allows (every vertex
// is on the result when T ≥ K+1: the T − K − 1 extra columns are spread
// over the segments in proportion to their length), so the resampled
// polyline is the same curve and stays exactly valid.
//
// Densify (DensifyPath). Inserts points on each segment so no DoF step
// exceeds max_step (rad or m): the same curve.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "engine/common/stop.h"
#include "engine/validate/validator.h"

namespace automoma::tasks {

struct GeometricPathOptions {
  double time_budget_s = 1.0;  // solve wall clock (> 0); simplification gets ≤ the same again
  double range = 0.0;          // RRT-Connect's step (rad); 0 = OMPL's default
  bool simplify = true;
  uint64_t seed = 0;
};

struct GeometricPath {
  bool ok = false;
  std::string message;      // why not ok ("start invalid", "no path within 1 s", ...)
  Eigen::MatrixXd path;     // n × (K+1): path.col(0) = start, path.col(K) = goal
  double solve_s = 0.0;     // RRT-Connect
  double simplify_s = 0.0;  // simplification
};

/// The path of the header comment from start to goal (size n of
/// context.vkc->model) in `context`'s world. Errors: InvalidArgument for
/// sizes, non-finite values or bad options; "no path" is ok = false.
absl::StatusOr<GeometricPath> PlanGeometricPath(const validate::ValidationContext& context,
                                                const Eigen::VectorXd& start,
                                                const Eigen::VectorXd& goal,
                                                const GeometricPathOptions& options,
                                                const StopCondition& stop = {});

/// T ≥ 2 columns along `path` (header comment); weights w (size n, > 0;
/// empty = 1). InvalidArgument for sizes or T < 2.
absl::StatusOr<Eigen::MatrixXd> ResamplePath(const Eigen::MatrixXd& path, int T,
                                             const Eigen::VectorXd& weights = {});

/// `path` with points inserted so that no DoF moves more than max_step (> 0)
/// between consecutive columns.
Eigen::MatrixXd DensifyPath(const Eigen::MatrixXd& path, double max_step);

}  // namespace automoma::tasks
