# C++ client library (automoma_client) and the `automoma` CLI.
add_library(automoma_client STATIC client.cc http_get.cc)
target_include_directories(automoma_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(automoma_client PUBLIC automoma_proto gRPC::grpc++ absl::status absl::statusor absl::strings)

add_executable(automoma cli/main.cc)
target_link_libraries(automoma PRIVATE automoma_client)
