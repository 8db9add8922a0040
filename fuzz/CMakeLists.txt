# libFuzzer harnesses (AUTOMOMA_FUZZ=ON, clang): one executable per input
# format, in <build>/fuzz/. scripts/run_fuzzers.sh configures build-fuzz/,
# builds them and runs each on a copy of tests/fuzz/corpus/.

# automoma_add_fuzzer(<name> <libs...>): fuzz/<name>.cc linked with libFuzzer.
function(automoma_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cc ${F_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE AUTOMOMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE automoma_common ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND AUTOMOMA_FUZZERS ${name})
  set(AUTOMOMA_FUZZERS ${AUTOMOMA_FUZZERS} PARENT_SCOPE)
endfunction()

set(AUTOMOMA_FUZZERS)
automoma_add_fuzzer(fuzz_urdf LIBS automoma_kinematics)
automoma_add_fuzzer(fuzz_robot_yaml LIBS automoma_kinematics)
automoma_add_fuzzer(fuzz_object_yaml LIBS automoma_objects)
automoma_add_fuzzer(fuzz_scene_yaml LIBS automoma_scene)
automoma_add_fuzzer(fuzz_job_yaml LIBS automoma_dataset)
automoma_add_fuzzer(fuzz_mesh LIBS automoma_geometry)
if(AUTOMOMA_BUILD_SERVICE)
  # wire_conversion.cc alone (not automoma_server_lib, which would pull in
  # every engine module and gRPC server code the conversions do not call).
  automoma_add_fuzzer(fuzz_wire SOURCES ${PROJECT_SOURCE_DIR}/server/wire_conversion.cc
    LIBS automoma_proto automoma_ik automoma_validate automoma_vkc automoma_objects automoma_kinematics)
endif()

# `cmake --build build-fuzz --target fuzzers` builds only the harnesses and what they link.
add_custom_target(fuzzers DEPENDS ${AUTOMOMA_FUZZERS})
