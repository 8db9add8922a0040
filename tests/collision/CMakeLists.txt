# Collision tests (engine/collision/).
foreach(name IN ITEMS sphere_model self_collision sphere_cost exact_checker esdf_fcl_agreement)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    automoma_add_test(NAME collision_${name}_test SOURCES ${name}_test.cc
      LIBS automoma_collision automoma_kinematics automoma_geometry automoma_sdf automoma_vkc automoma_objects
      LABELS collision)
  endif()
endforeach()
