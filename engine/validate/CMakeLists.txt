# Validation (paper §IV-D): the independent verdict on a VKC
# trajectory — chain drift, limits, exact FCL world/self collision at and
# between waypoints — and scenes as collision worlds.
add_library(automoma_validate STATIC
  validator.cc
  collision_world.cc)
target_link_libraries(automoma_validate
  PUBLIC automoma_collision automoma_scene automoma_vkc automoma_kinematics automoma_common)
