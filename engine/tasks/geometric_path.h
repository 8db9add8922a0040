#pragma once
// Geometric paths in joint space over the exact checker: the seeds that
// trajopt falls back to when its own fail (cuRobo's graph seeds play the
// same part), and the last-resort plan when trajopt cannot smooth them.
//
// Planner (PlanGeometricPath).
//  - Checks first: start and goal by validate::ValidateState (an invalid
//    one is ok = false, "start invalid: <the validator's message>"); then
//    the straight segment start → goal by ValidateSegment: when it is valid
//    the path is [start, goal] and no planner runs.
//  - Else OMPL 1.5's RRT-Connect on a RealVectorStateSpace of the n DoFs.
//    Bounds: the model's joint limits (widened to contain start and goal,
//    which the validator accepts up to limit_tolerance). Continuous DoFs
//    (JointType::kContinuous, e.g. a mobile base's yaw): [s − π, s + π]
//    around the start s, so a path never turns further than half a turn,
//    and the goal's value is unwrapped to s + wrap(g − s) ∈ [s − π, s + π]
//    (the same angle). An infinite limit of any other DoF (an unbounded
//    virtual base x / y): for the planar base x, y (the first two DoFs of a
//    VKC with ≥ 2 base DoFs) the scene box ctx.scene_bounds_W seen from the
//    robot root frame when the context has one, otherwise (and for any
//    other DoF) min/max(start, goal) ∓ kUnboundedMargin (2 m or rad); finite
//    limits are kept as they are.
//  - State validity = ValidateState (limits, world, floor with its excused
//    links, self under the mask: the validation context). Motion validity =
//    ValidateSegment at options.validation.motion_resolution (the check
//    ValidateTrajectory applies between consecutive waypoints), and no
//    continuous DoF turning by π or more in one edge (so the straight edge
//    in raw values is also the short way the validator unwraps to). So
//    every edge RRT-Connect and the simplifier commit passed the validator's
//    own segment check: the returned polyline, taken as waypoints, passes
//    ValidateTrajectory's collision checks (not its rate checks: there is
//    no timing).
//  - Simplification (options.simplify): og::PathSimplifier's shortcutPath
//    and reduceVertices alternated to a fixed point (neither changes the
//    path, at most 20 rounds), then smoothBSpline (3 steps): each accepts a
//    change only when the new edges pass the motion check above; the end
//    vertices are never moved.
//  - The result: path.col(0) = start and path.col(K) = goal, bit for bit
//    (continuous DoFs of the goal: the unwrapped value above, equal to the
//    goal when |g − s| ≤ π).
//  - Budget: RRT-Connect stops when options.time_budget_s has passed or
//    `stop` fires (an ob::PlannerTerminationCondition polling both each
//    iteration; no thread); a stop that has already fired answers at once.
//    Simplification gets a fresh budget of the same length (and `stop`),
//    checked between its steps; when it runs out the path simplified so
//    far is returned (still valid).
//  - Randomness: OMPL's global RNG seeding (ompl::RNG::setSeed) only works
//    before the first RNG of the process exists, so nothing here relies on
//    it. Instead every RNG that draws for this call is given a local seed
//    (RNG::setLocalSeed) from options.seed: the state sampler (through the
//    space's sampler allocator, one stream per allocated sampler),
//    RRT-Connect's own rng and the simplifier's. Determinism actually got:
//    for one seed, the same path bit for bit on every run and in any thread
//    (calls are independent), PROVIDED RRT-Connect and the simplifier reach
//    their ends within the budget (a time-out truncates them where the
//    clock says). The nearest-neighbour structure (GNAT) picks its pivots
//    with an unseeded RNG, which changes its speed, not its answers (exact
//    nearest neighbours; only exact distance ties could differ).
//  - Threads: each call owns its SimpleSetup, planner, simplifier and FK
//    scratch; calls may run concurrently on one (immutable) context. OMPL's
//    console level is global: the first call lowers OMPL's chatter to
//    warnings (if it was more verbose) once.
//
// Resampling (ResamplePath). A polyline P = [p_0 … p_K] (n × (K+1)) to
// exactly T columns in weighted arc length s = Σ ‖w ⊙ (p_{k+1} − p_k)‖.
// T ≥ K+1: every vertex is kept and the T − K − 1 extra columns are spread
// over the segments, each going to the segment whose spacing L_k/(m_k+1)
// is then the largest (m_k: columns already inside segment k), at equal
// fractions of it: the same curve (so it stays exactly valid), spacing as
// uniform as keeping the vertices allows. T < K+1: T columns at uniform arc
// length s_j = S·j/(T−1) (first and last exact); the polyline through them
// cuts the skipped corners (not the same curve, not certified valid).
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

/// Distance (m or rad) beyond start/goal that bounds a DoF with an infinite
/// limit when no scene box applies (header comment).
inline constexpr double kUnboundedMargin = 2.0;

struct GeometricPathOptions {
  double time_budget_s =
      1.0;             // solve wall clock (> 0, finite); simplification gets ≤ the same again
  double range = 0.0;  // RRT-Connect's step (state-space distance, ≥ 0); 0 = OMPL's default
  bool simplify = true;
  uint64_t seed = 0;
  /// The checks of a state and a motion: limits and limit_tolerance,
  /// check_collision, motion_resolution (> 0). The drift and rate options
  /// do not apply (no chain, no timing).
  validate::ValidationOptions validation;
};

struct GeometricPath {
  bool ok = false;
  std::string message;      // why not ok ("start invalid", "no path within 1 s", ...)
  Eigen::MatrixXd path;     // n × (K+1): path.col(0) = start, path.col(K) = goal
  double solve_s = 0.0;     // RRT-Connect
  double simplify_s = 0.0;  // simplification
};

/// The path of the header comment from start to goal (size n of
/// context.vkc->model) in `context`'s world. Errors: InvalidArgument for a
/// context without a VKC, sizes, non-finite values or bad options; an
/// invalid start or goal, no path within the budget or a stop are
/// ok = false with the reason in `message`.
absl::StatusOr<GeometricPath> PlanGeometricPath(const validate::ValidationContext& context,
                                                const Eigen::VectorXd& start,
                                                const Eigen::VectorXd& goal,
                                                const GeometricPathOptions& options,
                                                const StopCondition& stop = {});

/// T ≥ 2 columns along `path` (header comment); weights w (size n, > 0;
/// empty = 1). InvalidArgument for an empty path, non-finite entries, bad
/// weights, T < 2 or T > limits::kMaxTrajectorySamples.
absl::StatusOr<Eigen::MatrixXd> ResamplePath(const Eigen::MatrixXd& path, int T,
                                             const Eigen::VectorXd& weights = {});

/// `path` with points inserted so that no DoF moves more than max_step (> 0)
/// between consecutive columns: segment k is cut into
/// m_k = ⌈max_i |Δ_i| / max_step⌉ equal pieces (the vertices are kept).
/// Bad input (max_step not positive and finite, non-finite entries, or a
/// result of more than limits::kMaxTrajectorySamples columns) gives an
/// EMPTY n × 0 matrix, which no consumer takes for a path.
Eigen::MatrixXd DensifyPath(const Eigen::MatrixXd& path, double max_step);

}  // namespace automoma::tasks
