# Collision: robot/object sphere models (cuRobo YAML, covering-sphere
# fallback fit), self-collision tables (adjacency, SRDF, always-colliding),
# sphere collision costs against the ESDF and between spheres (static, swept,
# residual form) with configuration gradients, and exact FCL checks.
add_library(automoma_collision STATIC
  covering_spheres.cc
  sphere_model.cc
  self_collision.cc
  sphere_cost.cc
  exact_checker.cc
)
target_link_libraries(automoma_collision
  PUBLIC automoma_common automoma_kinematics automoma_geometry automoma_sdf fcl
  PRIVATE ccd yaml-cpp Threads::Threads)
