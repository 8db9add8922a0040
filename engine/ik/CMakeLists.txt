# Batched inverse kinematics (DESIGN.md §3 steps 1–2): pose and VKC goals,
# bounded Levenberg–Marquardt over many seeds, uniqueness and k-means++
# clustering, pluggable extra cost terms (collision plugs in via ik_cost.h).
add_library(automoma_ik STATIC
  ik.cc
  ik_cluster.cc
  ik_cost.cc
  ik_solver_internal.cc)
target_link_libraries(automoma_ik
  PUBLIC automoma_kinematics automoma_vkc automoma_common
  PRIVATE Threads::Threads)
