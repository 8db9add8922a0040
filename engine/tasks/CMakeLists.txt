# Task planning on the VKC (DESIGN.md §3): collision residual terms
# for trajopt, collision-aware IK (collision_ik.h),
# the start/goal IK → clustering → trajopt → validation
# pipeline (PlanTasks), fixed-base planning, free-hand motion (approach and
# grasp), grasp switching, geometric paths (geometric_path.h: OMPL's
# RRT-Connect over the exact validator), robot-only motion (robot_motion.h)
# and the repair of time-scaled splines (spline_repair.h).
add_library(automoma_tasks STATIC
  collision_ik.cc
  collision_terms.cc
  free_hand_motion.cc
  geometric_path.cc
  grasp_switch.cc
  object_pose_goal.cc
  planner.cc
  robot_motion.cc
  spline_repair.cc)
target_link_libraries(automoma_tasks
  PUBLIC automoma_trajopt automoma_ik automoma_validate automoma_scene automoma_collision automoma_sdf
         automoma_vkc automoma_kinematics automoma_objects automoma_common
  PRIVATE automoma_ompl Threads::Threads)
