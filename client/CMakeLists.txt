# C++ client library (automoma_client) and the `automoma` CLI. The CLI also
# runs engine commands in-process (inspect, fk), so it links the engine.
add_library(automoma_client STATIC client.cc http_get.cc)
target_include_directories(automoma_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(automoma_client PUBLIC automoma_proto gRPC::grpc++ absl::status absl::statusor absl::strings Eigen3::Eigen)

add_library(automoma_cli_commands STATIC cli/local_commands.cc)
target_link_libraries(automoma_cli_commands PUBLIC automoma_kinematics automoma_objects automoma_vkc nlohmann_json::nlohmann_json)

add_library(automoma_cli_remote STATIC cli/remote_commands.cc)
target_link_libraries(automoma_cli_remote PUBLIC automoma_client automoma_cli_commands nlohmann_json::nlohmann_json)

add_library(automoma_cli_generate STATIC cli/generate_command.cc)
target_link_libraries(automoma_cli_generate PUBLIC automoma_dataset automoma_client automoma_dataset_tasks)

add_executable(automoma cli/main.cc)
target_link_libraries(automoma PRIVATE automoma_cli_generate)
target_link_libraries(automoma PRIVATE automoma_client automoma_cli_commands automoma_cli_remote)

# `automoma scene generate`: procedural kitchens (engine/scenegen), in-process.
add_library(automoma_cli_scene STATIC cli/scene_commands.cc)
target_link_libraries(automoma_cli_scene PUBLIC automoma_scenegen)
target_compile_definitions(automoma_cli_scene PRIVATE AUTOMOMA_DEFAULT_OBJECTS_DIR="${PROJECT_SOURCE_DIR}/configs/objects")
target_link_libraries(automoma PRIVATE automoma_cli_scene)
