automoma_add_test(NAME scenegen_test SOURCES kitchen_generator_test.cc
  LIBS automoma_scenegen automoma_scene LABELS scenegen)
automoma_add_test(NAME scenegen_reach_test SOURCES kitchen_reach_test.cc
  LIBS automoma_scenegen automoma_ik automoma_vkc automoma_kinematics automoma_objects LABELS scenegen)
if(TARGET automoma)
  automoma_add_test(NAME scenegen_cli_test SOURCES scene_cli_test.cc
    LIBS automoma_scenegen automoma_scene LABELS scenegen client)
  add_dependencies(scenegen_cli_test automoma)
endif()
