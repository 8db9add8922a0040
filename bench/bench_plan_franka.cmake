# Libraries and definitions for bench_plan_franka (included by bench/CMakeLists.txt).
# The OMPL peer needs Debian's libompl-dev (find_package(ompl) in
# cmake/Dependencies.cmake, which defines OMPL_FOUND / OMPL_INCLUDE_DIRS /
# OMPL_LIBRARIES and no imported target). Without it the bench still builds
# and only prints that OMPL is missing.
if(NOT TARGET automoma_bench_plan_franka_support)
  add_library(automoma_bench_plan_franka_support INTERFACE)
  target_compile_definitions(automoma_bench_plan_franka_support INTERFACE
                             AUTOMOMA_SHARED_ASSETS_DIR="${AUTOMOMA_SHARED_ASSETS_DIR}")
  target_link_libraries(automoma_bench_plan_franka_support INTERFACE automoma_trajopt automoma_tasks automoma_vkc
                        automoma_collision automoma_sdf automoma_kinematics)
  if(OMPL_FOUND)
    target_compile_definitions(automoma_bench_plan_franka_support INTERFACE AUTOMOMA_HAVE_OMPL=1)
    target_include_directories(automoma_bench_plan_franka_support SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
    # Debian 12's omplConfig.cmake lists the boost_{serialization,filesystem,
    # system} .so development links, which libompl-dev does not pull in;
    # libompl.so itself records its (installed) boost runtime libraries, and
    # the bench uses no boost library directly, so link only what exists.
    foreach(lib IN LISTS OMPL_LIBRARIES)
      if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
        target_link_libraries(automoma_bench_plan_franka_support INTERFACE ${lib})
      endif()
    endforeach()
  endif()
endif()
set(BENCH_LIBS_bench_plan_franka automoma_bench_plan_franka_support)
