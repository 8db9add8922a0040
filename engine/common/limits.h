#pragma once
// Named limits on the sizes a request can drive (issue #14). A value from the
// wire or a job file multiplies into an allocation or a loop count somewhere
// below (duration / dt samples, box volume / h³ voxels, travel / resolution
// substeps); each such size is checked against one of these BEFORE anything
// is allocated or walked, and the error names the limit. They are far above
// what any real trajectory or scene needs, and far below what would take a
// server down (memory, or minutes of CPU that ignore the deadline).

#include <cstdint>

namespace automoma::limits {

/// Samples of one resampled trajectory (trajopt::TimeScaleAndResample): 1M
/// samples is 5.5 h at the default 0.02 s, and about 100 MB for 12 DoF.
inline constexpr std::int64_t kMaxTrajectorySamples = 1'000'000;

/// Smallest interpolation_dt a request may ask for (s): 0.1 ms is finer than
/// any controller rate; a 100 s motion then has 1M samples, the limit above.
inline constexpr double kMinInterpolationDt = 1e-4;

/// Optimizer waypoints of one Plan item (PlanOptions::num_waypoints, and
/// the columns of a warm-start initial_trajectory).
inline constexpr int kMaxPlanWaypoints = 1024;

/// IK seeds of one Plan item or dataset job (PlanOptions::ik_seeds; the
/// wire's options.num_seeds, a job's ik.seeds).
inline constexpr int kMaxPlanIkSeeds = 100'000;

/// Trajopt seeds per start/goal pair of one Plan or PlanMotion item
/// (PlanOptions::trajopt_seeds; the wire's options.trajopt_seeds): each seed
/// is a full optimisation, O(iterations · T · n³).
inline constexpr int kMaxTrajoptSeeds = 1024;

/// Geometric (RRT-Connect) planning time of one PlanMotion item (s; the
/// wire's options.geometric_time_budget_s): an hour is far beyond any
/// problem the planner solves, and bounds a call sent without a deadline.
inline constexpr double kMaxGeometricTimeBudgetS = 3600.0;

/// Trajectories one dataset unit asks for (a job's trajectories_per_unit):
/// the unit's seed list is sized by it before anything is planned.
inline constexpr int kMaxTrajectoriesPerUnit = 100'000;

/// Voxels of one ESDF build (sdf::BuildEsdf, a scene's LoadScene): 100M
/// voxels is about 0.9 GB while building (occupancy + two float fields), a
/// 10 m × 10 m × 1 m room at 1 cm.
inline constexpr std::int64_t kMaxEsdfVoxels = 100'000'000;

/// Checked poses of one validated segment (validate::ValidateTrajectory's
/// motion check): no robot point may move more than motion_resolution
/// between them, so 10000 is 100 m of travel at 1 cm between two waypoints.
/// A segment that would need more is not a motion, it is invalid input.
inline constexpr int kMaxMotionSubsteps = 10'000;

/// How far (m) a waypoint's planar base may stand outside the validated
/// scene's bounds, and (m or rad) any DoF beyond its own position limits,
/// before the waypoint is invalid input whatever check_limits says: a pose
/// 10⁶ m away is garbage, not a trajectory to sweep through.
inline constexpr double kMaxOutsideBounds = 1.0;
inline constexpr double kMaxOutsideLimits = 10.0;

}  // namespace automoma::limits
