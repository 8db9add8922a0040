# Virtual kinematic chain (DESIGN.md §2): tree inversion, VKC assembly, chain
# constraint. `automoma_vkc_tree` is the tree-level part (no compiled Model);
# `automoma_vkc` adds the VKC and its constraint on top of automoma_kinematics.

add_library(automoma_vkc_tree STATIC
  tree_inversion.cc
  tree_util_internal.cc)
target_link_libraries(automoma_vkc_tree PUBLIC automoma_common)

add_library(automoma_vkc STATIC
  vkc.cc
  vkc_task.cc
  chain_constraint.cc)
target_link_libraries(automoma_vkc PUBLIC automoma_vkc_tree automoma_kinematics automoma_objects automoma_common)
