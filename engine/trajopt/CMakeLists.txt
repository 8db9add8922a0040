# Trajectory optimization (DESIGN.md §3): residual terms over
# consecutive waypoints, banded Levenberg–Marquardt and projected L-BFGS,
# batched multi-seed OptimizeTrajectories, time scaling and resampling.
add_library(automoma_trajopt STATIC
  banded_cholesky.cc
  banded_lm.cc
  residual_term.cc
  time_scaling.cc
  trajectory_problem_internal.cc
  trajopt.cc)
target_link_libraries(automoma_trajopt
  PUBLIC automoma_vkc automoma_kinematics automoma_common
  PRIVATE Threads::Threads)
