# The service: the core (caches, batching, dispatch; no gRPC or proto types),
# then the gRPC handlers, metrics and process around it. Links the engine.
add_library(automoma_server_core STATIC
  asset_loading.cc asset_policy.cc auth_policy.cc batch_key.cc config.cc context_bytes.cc
  ik_dispatch.cc memory_budget.cc motion_dispatch.cc plan_dispatch.cc server_core.cc)
target_include_directories(automoma_server_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(automoma_server_core PUBLIC
  automoma_version automoma_kinematics automoma_objects automoma_vkc automoma_scene automoma_ik automoma_validate
  automoma_tasks automoma_dataset automoma_dataset_tasks yaml-cpp absl::strings absl::status absl::statusor)

add_library(automoma_server_lib STATIC
  auth_credentials.cc logging.cc metrics.cc metrics_interceptor.cc planner_service.cc server.cc wire_conversion.cc)
target_link_libraries(automoma_server_lib PUBLIC
  automoma_server_core automoma_proto gRPC::grpc++ gRPC::grpc++_reflection prometheus-cpp::core prometheus-cpp::pull)

add_executable(automoma-server main.cc)
target_link_libraries(automoma-server PRIVATE automoma_server_lib)
