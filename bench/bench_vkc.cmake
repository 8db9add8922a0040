# Libraries and definitions for bench_vkc (included by bench/CMakeLists.txt).
if(NOT TARGET automoma_bench_vkc_support)
  add_library(automoma_bench_vkc_support INTERFACE)
  target_compile_definitions(automoma_bench_vkc_support INTERFACE AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(automoma_bench_vkc_support INTERFACE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(automoma_bench_vkc_support INTERFACE automoma_vkc automoma_objects automoma_kinematics
                        ${orocos_kdl_LIBRARIES})
endif()
set(BENCH_LIBS_bench_vkc automoma_bench_vkc_support)
