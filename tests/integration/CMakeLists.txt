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
                           TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/plugin/plugins_good"
                           PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(integration_service_test graspd test_good_style test_good_controller
                 test_throws_in_plan test_throws_in_create graspd_all_plugins)

# The service's parts without a server: EvaluateGrasps' trial settings and its bounded event
# queue, the PNG/JPEG header read before decoding.
graspd_test(integration_service_parts_test SOURCES service_parts_test.cpp DEPS graspd_service
            LABELS integration)

# Metrics: the registry and its text format (unit level), and the endpoint of a real graspd
# scraped after known RPCs, parsed by Debian's python3-prometheus-client.
graspd_test(integration_metrics_registry_test SOURCES metrics_registry_test.cpp
            DEPS graspd_service LABELS integration)
add_test(NAME integration.metrics_endpoint
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/metrics_endpoint_test.py
                 $<TARGET_FILE:graspd> ${CMAKE_BINARY_DIR}/plugins ${_py})
set_tests_properties(integration.metrics_endpoint PROPERTIES LABELS "integration" TIMEOUT 300)

# Deployment: the runtime install runs on its own, and the container files say what they must.
add_test(NAME integration.runtime_install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
add_test(NAME integration.deployment_files
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deployment_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(integration.runtime_install integration.deployment_files
                     PROPERTIES LABELS "integration" TIMEOUT 300)

# Campaigns against real graspd processes: killed (client, server; explicit and local server)
# and resumed to the uninterrupted result set; three servers, one killed mid-campaign.
foreach(_campaign_test campaign_resume_test campaign_scale_test)
  graspd_test(integration_${_campaign_test} SOURCES ${_campaign_test}.cpp DEPS graspd_client
              LABELS integration)
  target_compile_definitions(integration_${_campaign_test} PRIVATE
                             GRASPD_BINARY="$<TARGET_FILE:graspd>"
                             GRASPCTL="$<TARGET_FILE:graspctl>")
  add_dependencies(integration_${_campaign_test} graspd graspctl)
endforeach()

# The Servo stream: simulated cameras end held, bad frames get statuses, bad setups the right code.
# zlib writes the PNG that declares a huge image in a few hundred kilobytes.
find_package(ZLIB REQUIRED)
graspd_test(integration_servo_test SOURCES servo_test.cpp DEPS graspd_client graspd_proto Eigen3::Eigen
            ZLIB::ZLIB LABELS integration)
target_compile_definitions(integration_servo_test PRIVATE GRASPD_BINARY="$<TARGET_FILE:graspd>"
                           PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
                           FAILING_CONTROLLER="$<TARGET_FILE:test_failing_controller>")
add_dependencies(integration_servo_test graspd graspd_all_plugins test_failing_controller)
# graspctl servo DIR on a stream recorded with server/vision's writer.
graspd_test(integration_servo_client_test SOURCES servo_client_test.cpp
            DEPS graspd_client graspd_vision Eigen3::Eigen LABELS integration)
target_compile_definitions(integration_servo_client_test PRIVATE
                           GRASPD_BINARY="$<TARGET_FILE:graspd>" GRASPCTL="$<TARGET_FILE:graspctl>"
                           PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
                           FAILING_CONTROLLER="$<TARGET_FILE:test_failing_controller>")
add_dependencies(integration_servo_client_test graspd graspctl graspd_all_plugins
                 test_failing_controller)
