# IK tests. The independent reference FK is orocos KDL through
# tests/kinematics/kdl_reference (urdfdom → KDL, no engine code).
if(TARGET automoma_ik)
  if(TARGET automoma_kdl_reference)
    set(ik_kdl automoma_kdl_reference)
  else()
    add_library(automoma_ik_kdl_reference STATIC ${PROJECT_SOURCE_DIR}/tests/kinematics/kdl_reference.cc)
    target_include_directories(automoma_ik_kdl_reference PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(automoma_ik_kdl_reference PUBLIC urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
    set(ik_kdl automoma_ik_kdl_reference)
  endif()
  foreach(name IN ITEMS ik_franka ik_vkc ik_solver ik_cluster ik_lifter7)
    automoma_add_test(NAME ${name}_test SOURCES ${name}_test.cc
      LIBS automoma_ik automoma_objects automoma_kinematics ${ik_kdl} LABELS ik)
  endforeach()
  # Collision-aware IK (engine/tasks/collision_ik.h): FCL reference checks.
  automoma_add_test(NAME ik_collision_test SOURCES ik_collision_test.cc
    LIBS automoma_tasks automoma_collision automoma_sdf automoma_kinematics LABELS ik)
endif()
