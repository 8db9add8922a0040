# Libraries and definitions for bench_validate (included by bench/CMakeLists.txt).
if(NOT TARGET automoma_bench_validate_support)
  add_library(automoma_bench_validate_support INTERFACE)
  target_compile_definitions(automoma_bench_validate_support INTERFACE AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(automoma_bench_validate_support INTERFACE automoma_validate automoma_trajopt automoma_vkc
                        automoma_objects automoma_kinematics)
endif()
set(BENCH_LIBS_bench_validate automoma_bench_validate_support)
