# Every dependency comes from a Debian 12 package (see scripts/install_deps.sh).
find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom CONFIG REQUIRED)
find_package(fcl CONFIG REQUIRED)
find_package(octomap CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)

if(AUTOMOMA_BUILD_SERVICE)
  find_package(Protobuf REQUIRED)
  find_package(gRPC CONFIG REQUIRED)
  find_package(prometheus-cpp CONFIG REQUIRED)
  find_program(GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
  find_file(GRPC_HEALTH_PROTO grpc/health/v1/health.proto PATHS /usr/share/grpc-proto /usr/share/grpc/proto /usr/include NO_DEFAULT_PATH)
endif()
if(AUTOMOMA_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(orocos_kdl CONFIG REQUIRED)
endif()
if(AUTOMOMA_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  if(NOT orocos_kdl_FOUND)
    find_package(orocos_kdl CONFIG REQUIRED)
  endif()
endif()
# OMPL 1.5 (Debian's libompl-dev): RRT-Connect for the engine's geometric
# paths (engine/tasks/geometric_path.h) and bench_plan_franka's peer.
# omplConfig.cmake defines OMPL_INCLUDE_DIR(S) / OMPL_LIBRARIES and no
# imported target, so automoma_ompl wraps them. Debian 12's omplConfig lists
# the boost_{serialization,filesystem,system} .so development links, which
# libompl-dev does not pull in (and boost_system has none at all); libompl.so
# records its own boost runtime libraries (DT_NEEDED) and no AutoMoMa code
# uses a boost library directly, so only the listed libraries that exist are
# linked. OMPL's headers include boost headers (libboost-dev, a dependency of
# libompl-dev).
find_package(ompl REQUIRED)
if(NOT TARGET automoma_ompl)
  add_library(automoma_ompl INTERFACE)
  target_include_directories(automoma_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIR})
  foreach(lib IN LISTS OMPL_LIBRARIES)
    if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
      target_link_libraries(automoma_ompl INTERFACE ${lib})
    endif()
  endforeach()
endif()
# HDF5 C++ API (Debian's serial build) for dataset files.
find_package(HDF5 REQUIRED COMPONENTS C CXX)
