# Libraries for bench_motion (included by bench/CMakeLists.txt): the client
# library and the helper that runs the real server binary (bench_service's
# support target), and the OMPL peer with the shared assets folder
# (bench_plan_franka's). Both files define their targets once.
include(${CMAKE_CURRENT_LIST_DIR}/bench_service.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/bench_plan_franka.cmake)
set(BENCH_LIBS_bench_motion automoma_bench_service_support automoma_bench_plan_franka_support
    automoma_scene automoma_collision automoma_kinematics nlohmann_json::nlohmann_json)
