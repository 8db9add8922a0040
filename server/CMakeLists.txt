# The service: gRPC handlers, config, metrics, logging. Links the engine.
add_library(automoma_server_lib STATIC
  asset_policy.cc config.cc logging.cc metrics.cc metrics_interceptor.cc planner_service.cc server.cc server_core.cc wire_conversion.cc)
target_include_directories(automoma_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(automoma_server_lib PUBLIC
  automoma_proto automoma_version automoma_kinematics automoma_objects automoma_vkc automoma_scene automoma_ik automoma_validate automoma_tasks automoma_dataset gRPC::grpc++ gRPC::grpc++_reflection
  prometheus-cpp::core prometheus-cpp::pull yaml-cpp absl::strings absl::status absl::statusor)

add_executable(automoma-server main.cc)
target_link_libraries(automoma-server PRIVATE automoma_server_lib)
target_link_libraries(automoma_server_lib PUBLIC automoma_dataset_tasks)
