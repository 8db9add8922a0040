# Validation tests (engine/validate/). References: rigid shifts with known
# drift, FK of the original object link, plain finite differences, FCL
# distances and point-in-box tests set up independently of the validator.
automoma_add_test(NAME validate_validator_test SOURCES validator_test.cc
  LIBS automoma_validate automoma_trajopt automoma_vkc automoma_objects automoma_scene automoma_kinematics
  LABELS validate)
automoma_add_test(NAME validate_validate_state_test SOURCES validate_state_test.cc
  LIBS automoma_validate automoma_ik automoma_vkc automoma_kinematics LABELS validate)
