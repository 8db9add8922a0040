# Libraries for bench_service (included by bench/CMakeLists.txt): the client
# library and the test helper that runs the real server binary.
if(NOT TARGET automoma_bench_service_support)
  add_library(automoma_bench_service_support STATIC ${PROJECT_SOURCE_DIR}/tests/service/server_process.cc)
  target_include_directories(automoma_bench_service_support PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(automoma_bench_service_support PUBLIC
    AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AUTOMOMA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(TARGET automoma_client)
    target_link_libraries(automoma_bench_service_support PUBLIC automoma_client automoma_kinematics GTest::gtest)
  endif()
endif()
set(BENCH_LIBS_bench_service automoma_bench_service_support)
