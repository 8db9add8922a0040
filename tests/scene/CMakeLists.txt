automoma_add_test(NAME scene_test SOURCES scene_test.cc LIBS automoma_scene automoma_kinematics octomap octomath)
