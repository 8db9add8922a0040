cmake_minimum_required(VERSION 3.25)
project(automoma VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compile

# AutoMoMa planning service: whole-body trajectories for mobile manipulators.
# Layout: proto/ (wire) -> server/ (gRPC) -> engine/ (planning library, no gRPC)
#         client/ (C++ client + CLI), tests/, bench/, configs/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AUTOMOMA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(AUTOMOMA_TSAN "Build with ThreadSanitizer (scripts/run_sanitizers.sh, build-tsan/)" OFF)
option(AUTOMOMA_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; scripts/run_fuzzers.sh, build-fuzz/)" OFF)
option(AUTOMOMA_BUILD_SERVICE "Build proto/, server/ and client/ (needs gRPC)" ON)
option(AUTOMOMA_BUILD_TESTS "Build tests/" ON)
option(AUTOMOMA_BUILD_BENCH "Build bench/" ON)
set(AUTOMOMA_SKIP_MODULES "" CACHE STRING "Engine modules (and their tests) to leave out, e.g. \"collision;ik\" (development only)")

# ccache, when installed, makes rebuilds in fresh clones and worktrees cheap.
find_program(AUTOMOMA_CCACHE ccache)
if(AUTOMOMA_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${AUTOMOMA_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${AUTOMOMA_CCACHE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)
if(AUTOMOMA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AUTOMOMA_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(AUTOMOMA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AUTOMOMA_FUZZ needs clang (CXX=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Everything is instrumented for coverage and checked; the harnesses add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# Shared test assets (third-party descriptions, read-only, optional).
set(AUTOMOMA_SHARED_ASSETS_DIR "${CMAKE_SOURCE_DIR}/../shared/assets" CACHE PATH
    "Folder with third-party test assets; tests skip when it is absent")

add_subdirectory(engine)
if(AUTOMOMA_BUILD_SERVICE)
  add_subdirectory(proto)
  add_subdirectory(server)
  add_subdirectory(client)
endif()
if(AUTOMOMA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(AUTOMOMA_TSAN)
    include(cmake/TsanTests.cmake)
  endif()
endif()
if(AUTOMOMA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AUTOMOMA_FUZZ)
  add_subdirectory(fuzz)
endif()
