# Libraries and definitions for bench_ik (included by bench/CMakeLists.txt).
# The KDL reference (tests/kinematics/kdl_reference.cc, read-only) converts
# URDF to KDL through urdfdom, independently of engine/kinematics.
if(NOT TARGET automoma_bench_ik_support)
  add_library(automoma_bench_ik_support INTERFACE)
  target_compile_definitions(automoma_bench_ik_support INTERFACE
    AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AUTOMOMA_SHARED_ASSETS_DIR="${AUTOMOMA_SHARED_ASSETS_DIR}")
  if(TARGET automoma_kdl_reference)
    set(automoma_bench_ik_kdl automoma_kdl_reference)
  else()
    add_library(automoma_bench_ik_kdl_reference STATIC ${PROJECT_SOURCE_DIR}/tests/kinematics/kdl_reference.cc)
    target_include_directories(automoma_bench_ik_kdl_reference PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(automoma_bench_ik_kdl_reference PUBLIC urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
    set(automoma_bench_ik_kdl automoma_bench_ik_kdl_reference)
  endif()
  target_include_directories(automoma_bench_ik_support INTERFACE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(automoma_bench_ik_support INTERFACE automoma_tasks automoma_ik automoma_objects automoma_vkc
                        automoma_kinematics ${automoma_bench_ik_kdl} ${orocos_kdl_LIBRARIES})
endif()
set(BENCH_LIBS_bench_ik automoma_bench_ik_support)
