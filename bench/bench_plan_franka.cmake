# Libraries and definitions for bench_plan_franka (included by bench/CMakeLists.txt).
# The OMPL peer links automoma_ompl (cmake/Dependencies.cmake: Debian's
# libompl-dev, required).
if(NOT TARGET automoma_bench_plan_franka_support)
  add_library(automoma_bench_plan_franka_support INTERFACE)
  target_compile_definitions(automoma_bench_plan_franka_support INTERFACE
                             AUTOMOMA_SHARED_ASSETS_DIR="${AUTOMOMA_SHARED_ASSETS_DIR}")
  target_link_libraries(automoma_bench_plan_franka_support INTERFACE automoma_trajopt automoma_tasks automoma_vkc
                        automoma_collision automoma_sdf automoma_kinematics)
  # OMPL is a required engine dependency (automoma_ompl, cmake/Dependencies.cmake).
  target_compile_definitions(automoma_bench_plan_franka_support INTERFACE AUTOMOMA_HAVE_OMPL=1)
  target_link_libraries(automoma_bench_plan_franka_support INTERFACE automoma_ompl)
endif()
set(BENCH_LIBS_bench_plan_franka automoma_bench_plan_franka_support)
