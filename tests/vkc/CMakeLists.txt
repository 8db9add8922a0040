# VKC tests (engine/vkc/). References: an independent tree walk (TreeFk in
# vkc_test_util.h), closed-form / Levenberg–Marquardt IK on the robot's own
# model, central finite differences.
automoma_add_test(NAME vkc_tree_inversion_test SOURCES tree_inversion_test.cc
  LIBS automoma_vkc_tree LABELS vkc)
automoma_add_test(NAME vkc_build_test SOURCES vkc_test.cc
  LIBS automoma_vkc automoma_kinematics automoma_objects LABELS vkc)
automoma_add_test(NAME vkc_chain_constraint_test SOURCES chain_constraint_test.cc
  LIBS automoma_vkc automoma_kinematics LABELS vkc)
automoma_add_test(NAME vkc_task_test SOURCES vkc_task_test.cc
  LIBS automoma_vkc automoma_kinematics automoma_objects LABELS vkc)
