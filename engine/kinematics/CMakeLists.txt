# Kinematics: URDF loading, the compiled Model, forward kinematics and
# Jacobians, robot assembly (virtual planar base, locked joints, weights).
set(automoma_kinematics_sources
  kinematic_tree.cc
  xml_scan_internal.cc
  urdf_loader.cc
  srdf.cc
)
foreach(src IN ITEMS model.cc robot.cc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    list(APPEND automoma_kinematics_sources ${src})
  endif()
endforeach()
add_library(automoma_kinematics STATIC ${automoma_kinematics_sources})
target_link_libraries(automoma_kinematics
  PUBLIC automoma_common automoma_files automoma_yaml
  PRIVATE urdfdom::urdfdom_model yaml-cpp Threads::Threads)
