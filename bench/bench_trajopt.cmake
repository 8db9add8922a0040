# Libraries and definitions for bench_trajopt (included by bench/CMakeLists.txt).
if(NOT TARGET automoma_bench_trajopt_support)
  add_library(automoma_bench_trajopt_support INTERFACE)
  target_compile_definitions(automoma_bench_trajopt_support INTERFACE AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(automoma_bench_trajopt_support INTERFACE automoma_trajopt automoma_vkc automoma_objects
                        automoma_kinematics)
endif()
set(BENCH_LIBS_bench_trajopt automoma_bench_trajopt_support)
