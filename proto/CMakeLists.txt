# Wire contract → C++ stubs (library automoma_proto). Generated once into the
# build tree and regenerated only when a .proto file changes.

set(proto_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${proto_out})
get_filename_component(health_root ${GRPC_HEALTH_PROTO} DIRECTORY)
get_filename_component(health_root ${health_root}/../../.. ABSOLUTE)

set(proto_srcs)
# automoma_proto_compile(<import root> <relative .proto path>)
function(automoma_proto_compile root rel)
  get_filename_component(stem ${rel} NAME_WE)
  get_filename_component(dir ${rel} DIRECTORY)
  set(base ${proto_out}/${dir}/${stem})
  add_custom_command(
    OUTPUT ${base}.pb.cc ${base}.pb.h ${base}.grpc.pb.cc ${base}.grpc.pb.h
    COMMAND protobuf::protoc
      --proto_path=${root} --cpp_out=${proto_out} --grpc_out=${proto_out}
      --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN} ${root}/${rel}
    DEPENDS ${root}/${rel}
    COMMENT "protoc ${rel}")
  set(proto_srcs ${proto_srcs} ${base}.pb.cc ${base}.grpc.pb.cc PARENT_SCOPE)
endfunction()

automoma_proto_compile(${CMAKE_CURRENT_SOURCE_DIR} automoma/v1/planner.proto)
automoma_proto_compile(${health_root} grpc/health/v1/health.proto)

add_library(automoma_proto STATIC ${proto_srcs})
target_include_directories(automoma_proto SYSTEM PUBLIC ${proto_out})
target_link_libraries(automoma_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# Generated code is not ours to warn about.
target_compile_options(automoma_proto PRIVATE -w)
