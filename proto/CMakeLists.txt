# The wire contract: C++ messages and gRPC stubs generated from proto/graspd/v1/*.proto.

set(_proto_dir "${CMAKE_CURRENT_SOURCE_DIR}")
set(_gen_dir "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${_gen_dir}")
set(_protos graspd/v1/types.proto graspd/v1/grasp_service.proto graspd/v1/servo_service.proto grpc/health/v1/health.proto)
set(_sources)
foreach(proto ${_protos})
  string(REGEX REPLACE "\\.proto$" "" stem "${proto}")
  set(outputs "${_gen_dir}/${stem}.pb.cc" "${_gen_dir}/${stem}.pb.h"
              "${_gen_dir}/${stem}.grpc.pb.cc" "${_gen_dir}/${stem}.grpc.pb.h")
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc -I "${_proto_dir}" --cpp_out "${_gen_dir}" --grpc_out "${_gen_dir}"
            --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin> "${proto}"
    DEPENDS "${_proto_dir}/${proto}" protobuf::protoc gRPC::grpc_cpp_plugin
    WORKING_DIRECTORY "${_proto_dir}"
    COMMENT "protoc ${proto}")
  list(APPEND _sources "${_gen_dir}/${stem}.pb.cc" "${_gen_dir}/${stem}.grpc.pb.cc")
endforeach()

# Generated code is not ours to warn about: no graspd_warnings, SYSTEM include directory.
add_library(graspd_proto STATIC ${_sources})
target_include_directories(graspd_proto SYSTEM PUBLIC "${_gen_dir}")
target_link_libraries(graspd_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set(GRASPD_PROTO_DIR "${_proto_dir}" CACHE INTERNAL "where the .proto files are")
