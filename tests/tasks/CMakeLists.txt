# Task planning tests (engine/tasks/). References: central finite
# differences, sphere_cost.h's scalar costs, FCL on the real meshes, FK of
# the original object through the VKC's object links.
automoma_add_test(NAME tasks_collision_terms_test SOURCES collision_terms_test.cc
  LIBS automoma_tasks automoma_objects LABELS tasks)
automoma_add_test(NAME tasks_planner_test SOURCES planner_test.cc
  LIBS automoma_tasks automoma_objects automoma_scene LABELS tasks)
automoma_add_test(NAME tasks_grasp_switch_test SOURCES grasp_switch_test.cc
  LIBS automoma_tasks automoma_objects automoma_scene LABELS tasks)
automoma_add_test(NAME tasks_free_hand_motion_test SOURCES free_hand_motion_test.cc
  LIBS automoma_tasks automoma_objects automoma_scene LABELS tasks)
automoma_add_test(NAME tasks_object_pose_goal_test SOURCES object_pose_goal_test.cc
  LIBS automoma_tasks automoma_objects automoma_scene LABELS tasks)
automoma_add_test(NAME tasks_home_pose_contacts_test SOURCES home_pose_contacts_test.cc
  LIBS automoma_tasks LABELS tasks)
automoma_add_test(NAME tasks_geometric_path_test SOURCES geometric_path_test.cc
  LIBS automoma_tasks LABELS tasks)
automoma_add_test(NAME tasks_robot_motion_test SOURCES robot_motion_test.cc
  LIBS automoma_tasks automoma_scene LABELS tasks)
