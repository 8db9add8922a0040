# Libraries and definitions for bench_kinematics (included by bench/CMakeLists.txt).
if(NOT TARGET automoma_bench_kinematics_support)
  add_library(automoma_bench_kinematics_support INTERFACE)
  target_compile_definitions(automoma_bench_kinematics_support INTERFACE
    AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AUTOMOMA_SHARED_ASSETS_DIR="${AUTOMOMA_SHARED_ASSETS_DIR}")
  target_include_directories(automoma_bench_kinematics_support INTERFACE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(automoma_bench_kinematics_support INTERFACE automoma_kinematics ${orocos_kdl_LIBRARIES})
endif()
set(BENCH_LIBS_bench_kinematics automoma_bench_kinematics_support)
