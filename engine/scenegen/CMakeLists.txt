# Procedural kitchens: seeded scene generator (levels 1-6) + validity checks.
add_library(automoma_scenegen STATIC kitchen_generator.cc kitchen_layout_internal.cc kitchen_recipes_internal.cc
  kitchen_check.cc)
target_link_libraries(automoma_scenegen PUBLIC automoma_common automoma_scene automoma_objects automoma_kinematics automoma_vkc automoma_ik)
