# Benchmarks (Google Benchmark or CLIs that print a table). Results and the
# commands that produced them live in bench/RESULTS.md. Each bench_<name>.cc
# here builds build/bin/bench_<name>; its libraries are listed in BENCH_LIBS_<name>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake OPTIONAL RESULT_VARIABLE has_libs)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE benchmark::benchmark automoma_engine ${BENCH_LIBS_${name}})
endforeach()
