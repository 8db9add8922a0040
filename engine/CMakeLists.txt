# The planning engine: kinematics, VKC, collision, ESDF, IK, trajopt,
# validation, tasks, dataset. No gRPC types anywhere below this folder.
# Each module folder defines its own library target `automoma_<module>`;
# `automoma_engine` is the union that the server and tools link.

add_library(automoma_common INTERFACE)
target_include_directories(automoma_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(automoma_common INTERFACE absl::status absl::statusor absl::strings absl::str_format Eigen3::Eigen)

add_library(automoma_engine INTERFACE)
target_link_libraries(automoma_engine INTERFACE automoma_common)

# Modules, in dependency order. A module folder is picked up when it has a CMakeLists.txt.
foreach(module IN ITEMS common kinematics objects vkc geometry sdf scene scenegen collision ik trajopt validate tasks dataset)
  if(NOT module IN_LIST AUTOMOMA_SKIP_MODULES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
    if(TARGET automoma_${module} AND NOT module STREQUAL "common")
      target_link_libraries(automoma_engine INTERFACE automoma_${module})
    endif()
  endif()
endforeach()
