# The automoma CLI as a real process.
automoma_add_test(NAME cli_test SOURCES cli_test.cc ../service/server_process.cc
  LIBS automoma_kinematics automoma_objects automoma_vkc nlohmann_json::nlohmann_json
  LABELS client)
add_dependencies(cli_test automoma automoma-server)

# The typed client API and the CLI's server commands against the real server.
automoma_add_test(NAME client_typed_test SOURCES client_typed_test.cc ../service/server_process.cc
  LIBS automoma_client automoma_kinematics automoma_objects automoma_vkc nlohmann_json::nlohmann_json
  LABELS client)
add_dependencies(client_typed_test automoma automoma-server)
