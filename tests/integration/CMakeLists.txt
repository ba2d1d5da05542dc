# Integration tests: a real graspd on a free loopback port, driven from outside.

# Python stubs from the same .proto files, with Debian's protoc and grpc_python_plugin. The
# health proto is generated under grpc_health/ (its PyPI module name): under grpc/ it would be
# shadowed by the grpcio package itself.
find_program(GRASPD_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(_py "${CMAKE_CURRENT_BINARY_DIR}/python_stubs")
set(_py_src "${CMAKE_CURRENT_BINARY_DIR}/python_proto_src")
configure_file("${PROJECT_SOURCE_DIR}/proto/grpc/health/v1/health.proto"
               "${_py_src}/grpc_health/v1/health.proto" COPYONLY)
set(_py_outputs "${_py}/graspd/v1/types_pb2.py" "${_py}/graspd/v1/grasp_service_pb2.py"
                "${_py}/graspd/v1/grasp_service_pb2_grpc.py" "${_py}/grpc_health/v1/health_pb2.py"
                "${_py}/grpc_health/v1/health_pb2_grpc.py")
add_custom_command(
  OUTPUT ${_py_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_py}"
  COMMAND protobuf::protoc -I "${PROJECT_SOURCE_DIR}/proto" --python_out "${_py}"
          --grpc_out "${_py}" --plugin=protoc-gen-grpc=${GRASPD_GRPC_PYTHON_PLUGIN}
          graspd/v1/types.proto graspd/v1/grasp_service.proto
  COMMAND protobuf::protoc -I "${_py_src}" --python_out "${_py}" --grpc_out "${_py}"
          --plugin=protoc-gen-grpc=${GRASPD_GRPC_PYTHON_PLUGIN} grpc_health/v1/health.proto
  DEPENDS "${PROJECT_SOURCE_DIR}/proto/graspd/v1/types.proto"
          "${PROJECT_SOURCE_DIR}/proto/graspd/v1/grasp_service.proto"
          "${_py_src}/grpc_health/v1/health.proto"
  COMMENT "Python stubs for the independent client")
add_custom_target(graspd_python_stubs ALL DEPENDS ${_py_outputs})

add_test(NAME integration.python_client
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
                 $<TARGET_FILE:graspd> ${CMAKE_BINARY_DIR}/plugins ${_py})
set_tests_properties(integration.python_client PROPERTIES LABELS "integration" TIMEOUT 300)

# The C++ integration suite: every RPC, a table of bad requests, limits, security, lifecycle.
graspd_test(integration_service_test SOURCES service_test.cpp DEPS graspd_client graspd_proto
            LABELS integration)
target_compile_definitions(integration_service_test PRIVATE GRASPD_BINARY="$<TARGET_FILE:graspd>"
                           TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/plugin/plugins_good")
add_dependencies(integration_service_test graspd test_good_style test_good_controller
                 test_throws_in_plan test_throws_in_create)
