# Test suite: `ctest --test-dir build` (see README). Each engine module has a
# folder here mirroring engine/<module>/, picked up when it has a CMakeLists.txt.

include(GoogleTest)

add_library(automoma_test_common INTERFACE)
target_include_directories(automoma_test_common INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(automoma_test_common INTERFACE
  AUTOMOMA_SHARED_ASSETS_DIR="${AUTOMOMA_SHARED_ASSETS_DIR}"
  AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AUTOMOMA_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(automoma_test_common INTERFACE GTest::gtest GTest::gmock GTest::gtest_main automoma_common)

# automoma_add_test(NAME foo_test SOURCES a.cc b.cc LIBS lib1 lib2 [LABELS l])
function(automoma_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_link_libraries(${T_NAME} PRIVATE automoma_test_common ${T_LIBS})
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

foreach(module IN ITEMS common kinematics objects vkc geometry sdf scene scenegen collision ik trajopt validate tasks dataset service client)
  if(NOT module IN_LIST AUTOMOMA_SKIP_MODULES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    if((module STREQUAL "service" OR module STREQUAL "client") AND NOT AUTOMOMA_BUILD_SERVICE)
      continue()
    endif()
    add_subdirectory(${module})
  endif()
endforeach()

# Formatting (.clang-format) is part of the suite, so CI checks it.
add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(format_check PROPERTIES LABELS "format")
