# Service tests: the real server binary over real sockets.
automoma_add_test(NAME server_integration_test
  SOURCES server_integration_test.cc server_process.cc
  LIBS automoma_client automoma_version
  LABELS service)
add_dependencies(server_integration_test automoma-server)
