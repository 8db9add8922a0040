# Libraries and definitions for bench_geometric_path (included by bench/CMakeLists.txt).
set(BENCH_LIBS_bench_geometric_path automoma_tasks)
if(NOT TARGET automoma_bench_geometric_path_support)
  add_library(automoma_bench_geometric_path_support INTERFACE)
  target_compile_definitions(automoma_bench_geometric_path_support INTERFACE
                             AUTOMOMA_SHARED_ASSETS_DIR="${AUTOMOMA_SHARED_ASSETS_DIR}")
endif()
list(APPEND BENCH_LIBS_bench_geometric_path automoma_bench_geometric_path_support)
