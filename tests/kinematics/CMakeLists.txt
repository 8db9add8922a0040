# Kinematics tests. The KDL reference (kdl_reference.*) converts URDF to KDL
# through urdfdom directly, independent of engine/kinematics.
add_library(automoma_kdl_reference STATIC kdl_reference.cc)
target_include_directories(automoma_kdl_reference PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(automoma_kdl_reference PUBLIC urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})

foreach(name IN ITEMS fk_kdl model urdf_loader robot xml_limits)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    automoma_add_test(NAME kinematics_${name}_test SOURCES ${name}_test.cc
      LIBS automoma_kinematics automoma_kdl_reference yaml-cpp LABELS kinematics)
  endif()
endforeach()
# model_test counts heap allocations of the hot path (malloc from static objects too).
if(TARGET kinematics_model_test)
  target_link_options(kinematics_model_test PRIVATE -Wl,--wrap=malloc)
endif()
