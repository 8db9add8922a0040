# Libraries and definitions for bench_plan (included by bench/CMakeLists.txt).
set(BENCH_LIBS_bench_plan automoma_tasks automoma_objects automoma_scene)
if(NOT TARGET automoma_bench_plan_support)
  add_library(automoma_bench_plan_support INTERFACE)
  target_compile_definitions(automoma_bench_plan_support INTERFACE AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
list(APPEND BENCH_LIBS_bench_plan automoma_bench_plan_support)
